# Tests of the config component (defaults, overrides, messages of rejected files) and of the
# JSON binder it shares with the simulator's scenario file (common/json_binding).
jaia_aie_add_gtest(config_tests
  SOURCES config_test.cpp json_binding_test.cpp robust_input_test.cpp parameters_test.cpp
    sections_test.cpp
  LIBS jaia_aie_config
  LABELS config AT_O0)

# docs/configuration.md's generated tables equal the parameters' declarations (a difference
# fails with a diff and the command that regenerates them).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME config_table_docs
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/config_table.py
            $<TARGET_FILE:jaia-aie> ${PROJECT_SOURCE_DIR}/docs/configuration.md)
  set_tests_properties(config_table_docs PROPERTIES LABELS config TIMEOUT 30)
endif()
