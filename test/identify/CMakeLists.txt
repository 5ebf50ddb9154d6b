# Tests of the identify component.
jaia_aie_add_gtest(identify_tests
  SOURCES statistics_test.cpp experiment_test.cpp log_test.cpp data_files_test.cpp
  LIBS jaia_aie_identify
  LABELS identify)
