# jaia_aie_io: the streaming log reader, the replay pipeline (filters, tracks, outputs), the
# evaluation against ground truth and a small synthetic log generator for tests and benchmarks.
find_package(Threads REQUIRED)
add_library(jaia_aie_io STATIC grid.cpp pipeline.cpp replay.cpp synthetic_log.cpp)
target_link_libraries(jaia_aie_io PUBLIC jaia_aie_config jaia_aie_common GeographicLib::GeographicLib)
target_link_libraries(jaia_aie_io PRIVATE Threads::Threads)
jaia_aie_set_warnings(jaia_aie_io)
