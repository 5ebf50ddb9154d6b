# Tests of the log component: the CSV dialect, the reader and resampler, and bad logs through the
# built CLI (exit 1, "FILE:LINE:COLUMN: what", no output file left behind).
# Also: the tangent plane against GeographicLib, the firmware's increment builder against the
# replay's grid (bit for bit), and the resampler's spill in $TMPDIR.
jaia_aie_add_gtest(jaia_aie_log_tests
  SOURCES csv_dialect_test.cpp log_reader_test.cpp log_reader_columns_test.cpp log_format_test.cpp
          tangent_plane_test.cpp increment_builder_test.cpp spill_tmpdir_test.cpp
          csv_foreign_test.cpp plausibility_shipped_test.cpp ulog_test.cpp nmea_test.cpp
          nmea_realdata_test.cpp travel_direction_test.cpp pole_antimeridian_test.cpp
  LIBS jaia_aie_log jaia_aie_sim GeographicLib::GeographicLib
  LABELS log AT_O0
  DEFINITIONS JAIA_AIE_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")

# The HDF5 reader on small written files and bad files; JDV sample-and-hold copies on a simulated
# log with GPS drop-outs (docs/hdf5.md).
jaia_aie_add_gtest(jaia_aie_hdf5_tests
  SOURCES hdf5_test.cpp held_copies_test.cpp
  LIBS jaia_aie_log jaia_aie_sim
  LABELS log AT_O0)

# The DataFlash reader on logs written by test/support/dataflash_writer.hpp: decoding, the GPS
# clock, channel roles, damaged files (docs/formats.md).
jaia_aie_add_gtest(jaia_aie_dataflash_tests
  SOURCES dataflash_test.cpp
  LIBS jaia_aie_log GeographicLib::GeographicLib
  LABELS log AT_O0)

include(${PROJECT_SOURCE_DIR}/test/support/cli_test.cmake)
set(log_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)

# COLUMN: the character where the cell begins (common/csv.hpp).
foreach(case IN ITEMS
    "bad_number|:3:5: column 'lat_deg': expected a finite number (or an empty/nan/null/na cell), got 'x'"
    "missing_column|:1: missing required column: expected 'lon_deg' (GPS longitude, WGS-84; JDV '.../TimePositionVelocity/location/lon', '.../global_fix/lon' or '.../location/lon'); the header has 'time_s', 'lat_deg', 'heading_deg': if one of them is it, map it with \"columns\": {\"lon_deg\": \"<its name>\"}"
    "time_backwards|:203:1: time goes backwards: 150.5 after 200"
    "lat_range|:3:3: column 'lat_deg': -91 is outside the plausible range -90..90 deg"
    "lon_range|:2:6: column 'lon_deg': 180.5 is outside the plausible range -180..180 deg"
    "no_fix|:4: no usable fix in the log"
    "ragged|:3:9: expected 4 fields as in the header, found 3"
    "semicolon|:1: the header is separated by ';' (3 of them"
    "time_ms|:13: time_s looks like milliseconds: its fixes are a median 200 s apart (as ms, 0.2 s); set \"units\": {\"time_s\": \"ms\"}")
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} file)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${case}" ${start} -1 message)
  string(REGEX REPLACE "([][.()*+?^$])" "\\\\\\1" message_regex "${message}")
  jaia_aie_cli_test(log_cli_error_${file} log
    "-DCOMMAND=$<TARGET_FILE:jaia-aie>|replay|${log_data}/${file}.csv|-o|${cli_out}/${file}"
    -DEXPECT_CODE=1 -DCLEAN=${cli_out}/${file} -DEXPECT_NO_FILES=${cli_out}/${file}
    "-DEXPECT_STDERR=^jaia-aie: error: [^\n]*${file}\\.csv${message_regex}")
endforeach()

# The HDF5 round trip through the built commands (fixture generator, replay, evaluate, identify).
add_test(NAME hdf5_cli
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_cli_test.sh $<TARGET_FILE:jaia-aie>
          $<TARGET_FILE:jaia-aie-h5-fixture> ${CMAKE_CURRENT_BINARY_DIR}/hdf5_cli_work
          ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(hdf5_cli PROPERTIES LABELS log)

# The NMEA 0183 reader through the built CLI: a simulated log written as sentences from standard
# input and from a file, bad lines counted, a log without a fix refused (docs/formats.md).
add_test(NAME nmea_cli
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/nmea_cli_test.sh $<TARGET_FILE:jaia-aie>
          ${CMAKE_CURRENT_BINARY_DIR}/nmea_cli_work ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(nmea_cli PROPERTIES LABELS log)
