add_executable(jaia-aie main.cpp cmd_replay.cpp cmd_model.cpp cmd_simulate.cpp cmd_evaluate.cpp
                        cmd_identify.cpp cmd_tune.cpp cmd_report.cpp cmd_info.cpp cmd_convert.cpp)
target_include_directories(jaia-aie PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# `jaia-aie --version`: the project's version, whose one home is project(VERSION). Defined for
# the whole target, so that main.cpp stays in the unity translation unit below.
target_compile_definitions(jaia-aie PRIVATE JAIA_AIE_VERSION="${PROJECT_VERSION}")
# `jaia-aie report` runs the Python package jaia_aie_report (docs/report.md): from the source
# tree, or from the copy installed below (found from the program's own directory, whatever the
# prefix); with the interpreter of build/report-venv (scripts/demo.sh makes it) unless
# JAIA_AIE_PYTHON names one.
set(JAIA_AIE_REPORT_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/jaia-aie/python)
target_compile_definitions(
  jaia-aie PRIVATE JAIA_AIE_REPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}/python"
                   JAIA_AIE_REPORT_INSTALL_DIR="${JAIA_AIE_REPORT_INSTALL_DIR}"
                   JAIA_AIE_REPORT_VENV="${PROJECT_SOURCE_DIR}/build/report-venv")
target_link_libraries(jaia-aie PRIVATE jaia_aie_common jaia_aie_config jaia_aie_replay jaia_aie_sim
                                       jaia_aie_identify jaia_aie_tune CLI11::CLI11)
jaia_aie_set_warnings(jaia-aie)
# The commands include the same CLI11, JSON and library headers: one translation unit (batch size
# 0: all files; CMake's default of 8 had made it two, 28 s of compiler CPU against 24 s as one).
set_target_properties(jaia-aie PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD}
                                          UNITY_BUILD_BATCH_SIZE 0)
install(TARGETS jaia-aie RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/jaia_aie_report DESTINATION ${JAIA_AIE_REPORT_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.py")

# The HDF5 fixture generator (docs/hdf5.md): a simulated log in goby_log_tool's HDF5 layout.
add_executable(jaia-aie-h5-fixture h5_fixture.cpp)
target_link_libraries(jaia-aie-h5-fixture PRIVATE jaia_aie_log CLI11::CLI11)
jaia_aie_set_warnings(jaia-aie-h5-fixture)
