# Tests of the replay component: the pipeline, the estimates column table, the golden replay, and
# `replay` / `evaluate` through the built CLI.
jaia_aie_add_gtest(jaia_aie_replay_tests
  SOURCES pipeline_test.cpp estimate_cells_test.cpp navigation_track_test.cpp
          navigation_samples_test.cpp writer_test.cpp yaw_command_test.cpp speed_command_test.cpp
          channel_aie_test.cpp navigation_simulator_test.cpp fix_variance_test.cpp withhold_test.cpp
          forward_pass_test.cpp surge_sign_test.cpp surge_choice_test.cpp
          heading_offset_warning_test.cpp evaluate_warnings_test.cpp
  LIBS jaia_aie_replay jaia_aie_synthetic_log jaia_aie_sim
  LABELS replay
  DEFINITIONS JAIA_AIE_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
# The golden replay, an executable of its own so that the optimised build checks the numbers of
# the optimised libraries (OPTIMISED_SET) without compiling the other replay tests again.
jaia_aie_add_gtest(jaia_aie_golden_tests OPTIMISED_SET
  SOURCES golden_test.cpp
  LIBS jaia_aie_replay jaia_aie_synthetic_log
  LABELS replay
  DEFINITIONS JAIA_AIE_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")

include(${PROJECT_SOURCE_DIR}/test/support/cli_test.cmake)
set(replay_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(log_data ${PROJECT_SOURCE_DIR}/test/log/data)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)

jaia_aie_cli_test(replay_cli_evaluate_without_truth replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${log_data}/time_backwards.csv"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=time_backwards\\.csv: no ground-truth columns")
# evaluate --withhold needs no truth: the shipped log's hidden fixes are scored (the table's
# lines), a bad pattern and --withhold-blocks alone are usage errors with their reason.
jaia_aie_cli_test(replay_cli_evaluate_withhold replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${PROJECT_SOURCE_DIR}/data/lake_turns.csv|--withhold|-q"
  -DEXPECT_CODE=0 "-DEXPECT_STDOUT=withheld GPS fixes: [0-9]+ \\(10 s of every 60 s\\).*raw interpolation [0-9.]+.*mean NIS: cog")
jaia_aie_cli_test(replay_cli_evaluate_withhold_bad_blocks replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${PROJECT_SOURCE_DIR}/data/lake_turns.csv|--withhold|--withhold-blocks|60,30|-q"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=--withhold: expected 0 < BLOCK_S < PERIOD_S")
jaia_aie_cli_test(replay_cli_evaluate_blocks_without_withhold replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${PROJECT_SOURCE_DIR}/data/lake_turns.csv|--withhold-blocks|5,30|-q"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=--withhold-blocks: needs --withhold")
jaia_aie_cli_test(replay_cli_evaluate_withhold_compare replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${PROJECT_SOURCE_DIR}/data/lake_turns.csv|--withhold|--compare-measurements|-q"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=--compare-measurements: not with --withhold")
jaia_aie_cli_test(replay_cli_evaluate_bad_log replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${replay_data}/bad_truth.csv"
  -DEXPECT_CODE=1 "-DEXPECT_STDERR=bad_truth\\.csv:3:16: column .true_lon_deg.: expected a finite number")
jaia_aie_cli_test(replay_cli_usage replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay" -DEXPECT_CODE=2)

# A good replay from a file and the same from standard input: identical estimates.
jaia_aie_cli_test(replay_cli_file replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|${replay_data}/golden_log.csv|-o|${cli_out}/file|--quiet"
  -DEXPECT_CODE=0 -DCLEAN=${cli_out}/file
  "-DEXPECT_FILES=${cli_out}/file/estimates.csv|${cli_out}/file/summary.json|${cli_out}/file/track.geojson")
set_tests_properties(replay_cli_file PROPERTIES FIXTURES_SETUP replay_file)
jaia_aie_cli_test(replay_cli_stdin replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|-|-o|${cli_out}/stdin|--quiet"
  -DSTDIN=${replay_data}/golden_log.csv -DEXPECT_CODE=0 -DCLEAN=${cli_out}/stdin
  "-DSAME_FILES=${cli_out}/file/estimates.csv|${cli_out}/stdin/estimates.csv")
set_tests_properties(replay_cli_stdin PROPERTIES FIXTURES_REQUIRED replay_file)
jaia_aie_cli_test(replay_cli_stdout replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|${replay_data}/golden_log.csv|--stdout|-o|${cli_out}/stdout|-q"
  -DEXPECT_CODE=0 -DCLEAN=${cli_out}/stdout "-DEXPECT_STDOUT=^k,t_s,log_time_s,dS_meas_m,dtheta_meas_rad,"
  "-DEXPECT_FILES=${cli_out}/stdout/summary.json|${cli_out}/stdout/track.geojson")
jaia_aie_cli_test(replay_cli_evaluate_json replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${replay_data}/golden_log.csv|--json|--compare-measurements|-q"
  -DEXPECT_CODE=0 "-DEXPECT_STDOUT=\"gps_difference\": {.*\"rmse\".*\"sog\": {")
jaia_aie_cli_test(replay_cli_evaluate_table replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${replay_data}/golden_log.csv|-q"
  -DEXPECT_CODE=0 "-DEXPECT_STDOUT=position \\[m\\]")

# --every-sample: navigation_samples.csv joins the set, and the closing line names it.
jaia_aie_cli_test(replay_cli_every_sample replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|${replay_data}/golden_log.csv|-o|${cli_out}/every|--every-sample"
  -DEXPECT_CODE=0 -DCLEAN=${cli_out}/every
  "-DEXPECT_FILES=${cli_out}/every/estimates.csv|${cli_out}/every/summary.json|${cli_out}/every/track.geojson|${cli_out}/every/navigation_samples.csv"
  "-DEXPECT_STDOUT=track.geojson, navigation_samples.csv\\)")

# A fault bit that fires: one warning with its count on stderr; the closing line on stdout.
jaia_aie_cli_test(replay_cli_fault_warning replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|${replay_data}/golden_log.csv|-c|${replay_data}/runaway_config.json|-o|${cli_out}/runaway"
  -DEXPECT_CODE=0 -DCLEAN=${cli_out}/runaway
  "-DEXPECT_STDERR=jaia-aie: warning: aie surge: input_runaway on [0-9]+ of 110 steps"
  "-DEXPECT_STDOUT=^jaia-aie: replay outputs in [^\n]*runaway \\(estimates.csv, summary.json, track.geojson\\)")
# evaluate warns as replay does (the pass's warnings), in both modes, -q aside.
jaia_aie_cli_test(replay_cli_evaluate_fault_warning replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${replay_data}/golden_log.csv|-c|${replay_data}/runaway_config.json"
  -DEXPECT_CODE=0 "-DEXPECT_STDERR=jaia-aie: warning: aie surge: input_runaway on [0-9]+ of 110 steps")
jaia_aie_cli_test(replay_cli_evaluate_withhold_fault_warning replay
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|evaluate|${replay_data}/golden_log.csv|--withhold|--withhold-blocks|2,10|-c|${replay_data}/runaway_config.json"
  -DEXPECT_CODE=0 "-DEXPECT_STDERR=jaia-aie: warning: aie surge: input_runaway on [0-9]+ of 110 steps")

# Property test (issue 11): every output of random valid logs parses and is finite.
jaia_aie_add_gtest(jaia_aie_replay_property_tests
  SOURCES replay_property_test.cpp
  LIBS jaia_aie_replay jaia_aie_synthetic_log
  LABELS replay AT_O0)
