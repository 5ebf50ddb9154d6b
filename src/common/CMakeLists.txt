add_library(jaia_aie_common STATIC errors.cpp interrupt.cpp atomic_file.cpp checksum.cpp signals.cpp
                                   temporary_file.cpp number_format.cpp json_text.cpp
                                   json_binding.cpp csv.cpp geodesy.cpp)
target_include_directories(jaia_aie_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jaia_aie_common PUBLIC jaia_aie::jaia_aie nlohmann_json::nlohmann_json)
target_link_libraries(jaia_aie_common PRIVATE GeographicLib::GeographicLib)
# xxHash's header (Debian: libxxhash-dev), used header-only (XXH_INLINE_ALL in checksum.cpp).
find_path(JAIA_AIE_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
target_include_directories(jaia_aie_common SYSTEM PRIVATE ${JAIA_AIE_XXHASH_INCLUDE_DIR})
jaia_aie_set_warnings(jaia_aie_common)
