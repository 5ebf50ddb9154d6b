# jaia_aie_log: the streaming log reader. The schema (schema.hpp) is header-only so that the
# configuration can name the canonical columns without linking the reader. HDF5 (the .h5 reader
# and the fixture writer) is a private dependency: no HDF5 type appears in a header.
add_library(jaia_aie_log STATIC columns.cpp log_reader.cpp grid_reader_rows.cpp measurements.cpp
                                progress.cpp resampler.cpp held_copies.cpp plausibility.cpp hdf5_source.cpp log_format.cpp
                                ulog_messages.cpp ulog_source.cpp dataflash_decoder.cpp dataflash_source.cpp
                                nmea_sentence.cpp nmea_source.cpp hdf5_writer.cpp hdf5_precheck.cpp log_info.cpp heading_offset.cpp
                                ulog_roles.cpp)
target_link_libraries(jaia_aie_log PUBLIC jaia_aie_config jaia_aie_common)
target_include_directories(jaia_aie_log SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(jaia_aie_log PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(jaia_aie_log PRIVATE ${HDF5_C_LIBRARIES})
jaia_aie_set_warnings(jaia_aie_log)
