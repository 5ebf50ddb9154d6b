# Tests of the sim component: the simulator library (GoogleTest) and `jaia-aie simulate` (CLI);
# real_boat_replay_test replays a simulated log, hence the replay library.
jaia_aie_add_gtest(sim_tests
  SOURCES scenario_test.cpp dynamics_test.cpp sensors_test.cpp error_models_test.cpp
          real_motion_test.cpp real_boat_replay_test.cpp
  LIBS jaia_aie_sim jaia_aie_replay GeographicLib::GeographicLib
  LABELS sim AT_O0)

# The built command: exit codes, no file left behind on failure, determinism, and that the
# shipped samples in data/ are exactly what data/README.md says regenerates them.
add_test(NAME sim_cli
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:jaia-aie>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_work ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(sim_cli PROPERTIES LABELS sim)
