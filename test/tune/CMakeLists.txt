# Tests of the tuner: the objectives (channels and navigation filter) against independent Gaussian
# likelihoods, recovery of known noise on synthetic data, the too-short log, and independence
# from the truth columns. OPTIMISED_SET: their long searches run in full only without the
# sanitizers (JAIA_AIE_UNDER_SANITIZERS shortens them), and the real BlueBoat runs are tuned
# here (when ../shared/realdata is next to the checkout; skipped otherwise).
jaia_aie_add_gtest(jaia_aie_tune_tests OPTIMISED_SET
  SOURCES objective_test.cpp tuner_test.cpp nav_tune_test.cpp heading_offset_test.cpp
          real_logs_test.cpp
  LIBS jaia_aie_tune jaia_aie_synthetic_log
  LABELS tune LONG
  DEFINITIONS JAIA_AIE_REALDATA_DIR="${PROJECT_SOURCE_DIR}/../shared/realdata")

include(${PROJECT_SOURCE_DIR}/test/support/cli_test.cmake)
jaia_aie_cli_test(tune_cli_too_short tune
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|tune|${PROJECT_SOURCE_DIR}/data/straight_run.csv|-o|${CMAKE_CURRENT_BINARY_DIR}/short.json|-q"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=straight_run\\.csv: only [0-9]+ grid steps with a surge measurement; tune needs at least 60")
jaia_aie_cli_test(tune_cli_nav_too_few_fixes tune
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|tune|${PROJECT_SOURCE_DIR}/test/replay/data/golden_log.csv|--channels|nav|-o|${CMAKE_CURRENT_BINARY_DIR}/nav.json|-q"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=golden_log\\.csv: only [0-9]+ GPS fixes; tuning the navigation filter needs at least 300")
