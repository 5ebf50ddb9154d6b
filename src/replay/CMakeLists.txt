# jaia_aie_replay: the replay pipeline (every estimator per grid step), the estimates column
# table, the navigation filter's thread, the threaded writer, `replay` and `evaluate` end to end.
find_package(Threads REQUIRED)
add_library(jaia_aie_replay STATIC evaluation.cpp forward_pass.cpp navigation_feed.cpp navigation_track.cpp navigation_report.cpp navigation_thread.cpp navigation_samples.cpp pipeline.cpp resolved_settings.cpp estimate_columns.cpp writer.cpp replay.cpp
                                   evaluate.cpp withhold.cpp)
target_link_libraries(jaia_aie_replay PUBLIC jaia_aie_log jaia_aie_config jaia_aie_common)
target_link_libraries(jaia_aie_replay PRIVATE Threads::Threads)
jaia_aie_set_warnings(jaia_aie_replay)
