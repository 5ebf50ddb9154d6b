add_library(jaia_aie_config STATIC config.cpp config_json.cpp config_csv.cpp reader_parameters.cpp
            config_parameters.cpp navigation_parameters.cpp channel_parameters.cpp model_parameters.cpp)
target_link_libraries(jaia_aie_config PUBLIC jaia_aie_common jaia_aie::jaia_aie nlohmann_json::nlohmann_json)
jaia_aie_set_warnings(jaia_aie_config)
