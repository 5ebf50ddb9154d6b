add_executable(jaia-aie main.cpp cmd_replay.cpp cmd_model.cpp cmd_simulate.cpp cmd_evaluate.cpp
                        cmd_identify.cpp cmd_tune.cpp cmd_convert.cpp)
target_include_directories(jaia-aie PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# `jaia-aie --version`: the project's version, whose one home is project(VERSION). Defined for
# the whole target, so that main.cpp stays in the unity translation unit below.
target_compile_definitions(jaia-aie PRIVATE JAIA_AIE_VERSION="${PROJECT_VERSION}")
target_link_libraries(jaia-aie PRIVATE jaia_aie_common jaia_aie_config jaia_aie_replay jaia_aie_sim
                                       jaia_aie_identify jaia_aie_tune CLI11::CLI11)
jaia_aie_set_warnings(jaia-aie)
# The commands include the same CLI11, JSON and library headers: one translation unit.
set_target_properties(jaia-aie PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD})
install(TARGETS jaia-aie RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The HDF5 fixture generator (docs/hdf5.md): a simulated log in goby_log_tool's HDF5 layout.
add_executable(jaia-aie-h5-fixture h5_fixture.cpp)
target_link_libraries(jaia-aie-h5-fixture PRIVATE jaia_aie_log CLI11::CLI11)
jaia_aie_set_warnings(jaia-aie-h5-fixture)
