# jaia_aie_io: the streaming log reader, the replay pipeline (filters, tracks, outputs) and the
# evaluation against ground truth.
add_library(jaia_aie_io STATIC grid.cpp)
target_link_libraries(jaia_aie_io PUBLIC jaia_aie_config jaia_aie_common GeographicLib::GeographicLib)
jaia_aie_set_warnings(jaia_aie_io)
