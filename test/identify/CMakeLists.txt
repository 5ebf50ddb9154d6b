# Tests of the identify component.
jaia_aie_add_gtest(identify_tests
  SOURCES statistics_test.cpp fit_engine_test.cpp experiment_test.cpp experiment_io_test.cpp log_test.cpp
          data_files_test.cpp
  LIBS jaia_aie_identify
  LABELS identify)

# The command line: a run per mode, the -o model.json round trip through `model -c`, and bad
# input exiting with status 1 and a FILE:LINE:COL message.
set(IDENTIFY_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(IDENTIFY_OUT ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME identify_cli_step
  COMMAND $<TARGET_FILE:jaia-aie> identify step ${IDENTIFY_DATA}/step_speed.csv
          --validate ${IDENTIFY_DATA}/step_speed_validation.csv)
set_tests_properties(identify_cli_step PROPERTIES LABELS identify
  PASS_REGULAR_EXPRESSION "model: a = 0\\.6[0-9]+ 1/s.*|validation on .*step_speed_validation.csv: fit 9[0-9]")
add_test(NAME identify_cli_step_json
  COMMAND $<TARGET_FILE:jaia-aie> identify step ${IDENTIFY_DATA}/four_points.csv --t0 0 --json)
set_tests_properties(identify_cli_step_json PROPERTIES LABELS identify
  PASS_REGULAR_EXPRESSION "\"rank_deficient\": false")
add_test(NAME identify_cli_ramp_model_round_trip
  COMMAND sh -c "\"$0\" identify ramp \"$1\" --physical -o \"$2\" >/dev/null && \"$0\" model -c \"$2\" >/dev/null && grep -q '\"I\"' \"$2\""
          $<TARGET_FILE:jaia-aie> ${IDENTIFY_DATA}/ramp_heading.csv ${IDENTIFY_OUT}/identify_ramp_model.json)
set_tests_properties(identify_cli_ramp_model_round_trip PROPERTIES LABELS identify)
add_test(NAME identify_cli_log_model_round_trip
  COMMAND sh -c "\"$0\" identify log \"$1\" --channel surge --json -o \"$2\" | grep -q '\"mode\": \"log\"' && \"$0\" model -c \"$2\" >/dev/null && \"$0\" replay -q -c \"$2\" -o \"$3\" \"$1\" && test -s \"$3/summary.json\""
          $<TARGET_FILE:jaia-aie> ${IDENTIFY_DATA}/surge_log.csv ${IDENTIFY_OUT}/identify_log_model.json
          ${IDENTIFY_OUT}/identify_log_replay)
set_tests_properties(identify_cli_log_model_round_trip PROPERTIES LABELS identify)
function(identify_cli_error name expected)
  add_test(NAME identify_cli_error_${name}
    COMMAND sh -c "\"$0\" identify step \"$1\" 2>&1 >/dev/null | grep -qF \"$1$2\"; found=$?; \"$0\" identify step \"$1\" >/dev/null 2>&1; status=$?; test $found -eq 0 && test $status -eq 1"
            $<TARGET_FILE:jaia-aie> ${IDENTIFY_DATA}/${name}.csv "${expected}")
  set_tests_properties(identify_cli_error_${name} PROPERTIES LABELS identify)
endfunction()
identify_cli_error(bad_time ":5:1: time must increase strictly")
identify_cli_error(bad_number ":4:3: column 'speed_mps': expected a finite number")
identify_cli_error(flat ":6:3: flat response")
identify_cli_error(too_few ":4: too few points")

# Issue 11: no silent garbage. Each runs the command, requires the exit status, a message on
# stderr, and (for -o) that no model file was written.
function(identify_cli_refusal name status message)
  set(out ${IDENTIFY_OUT}/identify_refused_${name}.json)
  add_test(NAME identify_cli_refuses_${name}
    COMMAND sh -c "rm -f \"$1\"; \"$0\" identify $3 -o \"$1\" 2>\"$1.err\" >/dev/null; code=$?; grep -qF -- \"$2\" \"$1.err\" || { cat \"$1.err\"; exit 1; }; test ! -e \"$1\" && test $code -eq ${status}"
            $<TARGET_FILE:jaia-aie> ${out} "${message}" ${ARGN})
  set_tests_properties(identify_cli_refuses_${name} PROPERTIES LABELS identify)
endfunction()
# A non-finite command-line number is a usage error (it used to write "gain": null).
identify_cli_refusal(nan_gain 2 "--gain: expected a finite number, got 'nan'"
  "step ${IDENTIFY_DATA}/step_speed.csv --gain nan")
identify_cli_refusal(inf_sigma 2 "--sigma: expected a finite number, got 'inf'"
  "ramp ${IDENTIFY_DATA}/ramp_heading.csv --sigma inf")
# A command outside -100..100 % is named by FILE:LINE:COL (it used to print "fit -inf %").
identify_cli_refusal(throttle_out_of_range 1
  "throttle_out_of_range.csv:41:38: column 'throttle_pct': 1e+300 is outside the plausible range"
  "log ${IDENTIFY_DATA}/throttle_out_of_range.csv --channel surge")
# A rank-deficient fit is reported but not written as a model (it used to write
# "b": -2.5e10 and exit 0): a constant throttle cannot separate k from the offset.
identify_cli_refusal(rank_deficient 1 "the fit is rank deficient"
  "log ${IDENTIFY_DATA}/constant_throttle.csv --channel surge")
# A report that cannot be written to standard output is a failure (exit 1), not a success.
add_test(NAME identify_cli_stdout_full
  COMMAND sh -c "\"$0\" identify step \"$1\" --json >/dev/full 2>/dev/null; test $? -eq 1"
          $<TARGET_FILE:jaia-aie> ${IDENTIFY_DATA}/step_speed.csv)
set_tests_properties(identify_cli_stdout_full PROPERTIES LABELS identify)

# Issue 12: the identify -> replay loop. A surge model identified from the shipped tank test and
# evaluated with no other setting must improve the known-input KF's dS error on the shipped lake
# log over the built-in model (0.195 m; it was 2.50 m when identify wrote the paper's gain with
# b fitted for gain 1; it is 0.051 m now): the test requires < 0.1 m.
add_test(NAME identify_cli_replay_loop
  COMMAND sh -c "\"$0\" identify step \"$1/tank_step.csv\" -o \"$2\" >/dev/null && \"$0\" evaluate -q --json -c \"$2\" \"$1/lake_turns.csv\" | awk '/\"dS_m\"/ {inside = 1} inside && /\"kf\"/ {gsub(/[\",]/, \"\"); print $2; exit}' | awk '{ exit !($1 < 0.1) }'"
          $<TARGET_FILE:jaia-aie> ${PROJECT_SOURCE_DIR}/data ${IDENTIFY_OUT}/identify_loop_model.json)
set_tests_properties(identify_cli_replay_loop PROPERTIES LABELS identify)

# A gain against the input's sign (a clockwise turn fitted with a negative input level): the model is
# written and a warning on standard error says why it is doubtful (exit 0).
include(${PROJECT_SOURCE_DIR}/test/support/cli_test.cmake)
jaia_aie_cli_test(identify_cli_warns_of_a_negative_gain identify
  "-DCOMMAND=$<TARGET_FILE:jaia-aie>|identify|ramp|${IDENTIFY_DATA}/ramp_heading.csv|--input|-1|-o|${IDENTIFY_OUT}/negative_gain_model.json"
  -DEXPECT_CODE=0 -DCLEAN=${IDENTIFY_OUT}/negative_gain_model.json
  "-DEXPECT_STDERR=^jaia-aie: warning: b = -0\\.6[0-9]+ < 0 \\(95 % interval \\[[-0-9.]+, [-0-9.]+\\]\\): the response runs against the input level -1\\. Give the input's sign with --input"
  -DEXPECT_FILES=${IDENTIFY_OUT}/negative_gain_model.json)
