# jaia_aie_tune: choosing the filters' settings from a log's own measurements (no ground truth)
# by maximising the predictive log-likelihood of the innovations; NLopt does the search.
find_package(NLopt REQUIRED)
add_library(jaia_aie_tune STATIC objective.cpp tune_log.cpp parameters.cpp search.cpp tuner.cpp
                          nav_objective.cpp nav_tuner.cpp tune_file.cpp)
target_link_libraries(jaia_aie_tune PUBLIC jaia_aie_replay jaia_aie_log jaia_aie_config jaia_aie_common)
target_link_libraries(jaia_aie_tune PRIVATE NLopt::nlopt)
jaia_aie_set_warnings(jaia_aie_tune)
