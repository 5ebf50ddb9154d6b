# jaia_aie_instrument_fuzzed_libraries(): libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) for the project's compiled libraries that a fuzz target links,
# directly or through another library, and for no other. The fuzz targets' link lines
# (test/fuzz/CMakeLists.txt) are the one home of that set: a new target that links another
# library instruments it too. The other libraries (replay, identify, tune: no fuzz target runs
# them) stay without it. The instrumentation costs compiler time, and under the sanitizers it
# made their tests and the command's run slower for coverage that nothing reads
# (docs/testing.md, "CI duration").
function(jaia_aie_instrument_fuzzed_libraries)
  get_property(pending TARGET jaia_aie_fuzzers PROPERTY MANUALLY_ADDED_DEPENDENCIES)
  set(seen)
  while(pending)
    list(POP_FRONT pending item)
    if(NOT TARGET "${item}" OR "${item}" IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      list(APPEND pending "${aliased}")
      continue()
    endif()
    get_target_property(imported "${item}" IMPORTED)
    get_target_property(type "${item}" TYPE)
    if(imported OR type STREQUAL "INTERFACE_LIBRARY")
      continue()
    endif()
    get_target_property(source_dir "${item}" SOURCE_DIR)
    if(type STREQUAL "STATIC_LIBRARY" AND source_dir MATCHES "^${PROJECT_SOURCE_DIR}/src(/|$)")
      target_compile_options("${item}" PRIVATE -fsanitize=fuzzer-no-link)
      message(VERBOSE "libFuzzer coverage instrumentation: ${item}")
    endif()
    get_target_property(libraries "${item}" LINK_LIBRARIES)
    if(libraries)
      list(APPEND pending ${libraries})
    endif()
  endwhile()
endfunction()
