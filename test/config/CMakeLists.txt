# Tests of the config component (defaults, overrides, messages of rejected files) and of the
# JSON binder it shares with the simulator's scenario file (common/json_binding).
jaia_aie_add_gtest(config_tests
  SOURCES config_test.cpp json_binding_test.cpp robust_input_test.cpp
  LIBS jaia_aie_config
  LABELS config SANITIZE_AT_O0)
