# End-to-end checks of the scripts around the jaia-aie command.
# plot.py on a real replay: every figure is written (skipped when matplotlib is missing).
add_test(NAME plot_script
  COMMAND ${CMAKE_COMMAND}
    -DJAIA_AIE=$<TARGET_FILE:jaia-aie>
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plot_script
    -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_script.cmake)
set_tests_properties(plot_script PROPERTIES LABELS cli TIMEOUT 300
  SKIP_REGULAR_EXPRESSION "matplotlib is not installed: skipped")

# Issue 11 (reliability): one test per class of failure, through the built command.
foreach(case IN ITEMS deep_json json_overflow time_jump long_span temporary_dir step_bounds
                      sim_divergence log_ranges runaway_model lost_stdout not_regular
                      signal_cleanup file_set out_of_memory disk_full tune_output)
  add_test(NAME reliability_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:jaia-aie>
            ${CMAKE_CURRENT_BINARY_DIR}/reliability ${PROJECT_SOURCE_DIR}/data ${case})
  set_tests_properties(reliability_${case} PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()

# scripts/navigation_floor.py uses the Python package, so its tests are in the pytest suite
# (python/tests/test_pipeline_scripts.py), which runs after the package is built.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  # The documented recipe identify -> tune -> replay keeps the identified model (issue 27).
  add_test(NAME tune_chain
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tune_chain_test.py
            $<TARGET_FILE:jaia-aie> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/tune_chain)
  # COST: started first. Under the sanitizers it is the longest test (about a minute: two tunes
  # through the fuzz-instrumented libraries); started last, on a fresh clone with no timing
  # history, it ran alone on one core at the end.
  set_tests_properties(tune_chain PROPERTIES LABELS cli TIMEOUT 120 COST 100)
endif()

# Configuration chains (issue 27): `model --effective-config` is a file that -c accepts and that
# gives the same effective configuration again; a later -c file that changes an earlier file's
# explicit value is a warning naming both files and the key.
add_test(NAME config_chain
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/config_chain_test.sh $<TARGET_FILE:jaia-aie>
          ${CMAKE_CURRENT_BINARY_DIR}/config_chain)
set_tests_properties(config_chain PROPERTIES LABELS cli TIMEOUT 60)

# Names and headers that are not UTF-8 (issue 28): a run, not an internal error.
add_test(NAME not_utf8_text
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/not_utf8_test.sh $<TARGET_FILE:jaia-aie>
          ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/not_utf8)
set_tests_properties(not_utf8_text PROPERTIES LABELS cli TIMEOUT 60)

# Each log-reading subcommand's --help names every format the reader recognises (one text).
add_test(NAME log_help
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/log_help_test.sh $<TARGET_FILE:jaia-aie>)
set_tests_properties(log_help PROPERTIES LABELS cli TIMEOUT 60)
