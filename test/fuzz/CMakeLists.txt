# libFuzzer targets of the input parsers (docs/testing.md, "Fuzzing"); configured only with
# -DJAIA_AIE_FUZZ=ON and clang. Each target expects InputError for bad input: any other exception,
# a crash, a sanitizer report, a hang or a memory blow-up is a finding. scripts/fuzz.sh runs them.
add_custom_target(jaia_aie_fuzzers)

# jaia_aie_add_fuzzer(NAME SOURCE LIBS...)
function(jaia_aie_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  jaia_aie_set_warnings(${name})
  add_dependencies(jaia_aie_fuzzers ${name})
endfunction()

jaia_aie_add_fuzzer(fuzz_log_reader fuzz_log_reader.cpp jaia_aie_log)
jaia_aie_add_fuzzer(fuzz_ulog fuzz_ulog.cpp jaia_aie_log)
jaia_aie_add_fuzzer(fuzz_config fuzz_config.cpp jaia_aie_config)
jaia_aie_add_fuzzer(fuzz_scenario fuzz_scenario.cpp jaia_aie_sim)
jaia_aie_add_fuzzer(fuzz_csv_table fuzz_csv_table.cpp jaia_aie_csv_table)
jaia_aie_add_fuzzer(fuzz_dataflash fuzz_dataflash.cpp jaia_aie_log)
jaia_aie_add_fuzzer(fuzz_nmea fuzz_nmea.cpp jaia_aie_log)
jaia_aie_add_fuzzer(fuzz_hdf5 fuzz_hdf5.cpp jaia_aie_log ${HDF5_C_LIBRARIES})
# fuzz_hdf5 asks libhdf5 itself whether an input left an identifier open.
target_include_directories(fuzz_hdf5 SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_hdf5 PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
# Its seeds are written by the HDF5 fixture generator (scripts/fuzz.sh).
add_dependencies(jaia_aie_fuzzers jaia-aie-h5-fixture)
