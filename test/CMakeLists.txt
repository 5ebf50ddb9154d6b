include(GoogleTest)

# jaia_aie_add_gtest(NAME [LONG] [AT_O0] [RELEASE_FLAGS] [OPTIMISED_SET] [SOURCES src...]
#                    [UNITY_GROUPS group src,src,... ...] [LIBS lib...] [LABELS label...]
#                    [INCLUDE_DIRS dir...] [DEFINITIONS def...] [OPTIONS option...])
# Test executables are unity builds: the sources of one executable share the same template
# instantiations (filters, references, Eigen kernels), which one translation unit compiles once.
# SOURCES make one translation unit (the replay tests' two batches of 8 took 56 s of compiler
# CPU, one unit 38 s); UNITY_GROUPS names the groups explicitly (one translation unit per group)
# where a single unit would be too large to compile in parallel.
# OPTIMISED_SET: built under JAIA_AIE_TEST_SET=optimised too (CMakeLists.txt); the others are left
# to the sanitizer build beside it, which compiles the same test code at the same -O1 and runs
# it with AddressSanitizer, UBSan and assertions (docs/testing.md, "CI duration").
function(jaia_aie_add_gtest name)
  cmake_parse_arguments(ARG "LONG;AT_O0;RELEASE_FLAGS;OPTIMISED_SET" ""
                        "SOURCES;UNITY_GROUPS;LIBS;LABELS;INCLUDE_DIRS;DEFINITIONS;OPTIONS" ${ARGN})
  if(JAIA_AIE_TEST_SET STREQUAL "optimised" AND NOT ARG_OPTIMISED_SET)
    return()
  endif()
  set(sources ${ARG_SOURCES})
  set(groups ${ARG_UNITY_GROUPS})
  while(groups)
    list(POP_FRONT groups group members)
    string(REPLACE "," ";" members "${members}")
    set_source_files_properties(${members} PROPERTIES UNITY_GROUP ${group})
    list(APPEND sources ${members})
  endwhile()
  add_executable(${name} ${sources})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD}
                                           UNITY_BUILD_BATCH_SIZE 0)
  if(ARG_UNITY_GROUPS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD_MODE GROUP)
  endif()
  target_link_libraries(${name} PRIVATE jaia_aie::jaia_aie jaia_aie_test_support ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${ARG_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_compile_options(${name} PRIVATE ${ARG_OPTIONS})
  jaia_aie_set_warnings(${name})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # GoogleTest's TYPED_TEST_SUITE(Suite, Types) leaves its variadic argument empty (not
    # ISO C++17 before C++20; clang's -Wpedantic says so, GCC's does not).
    target_compile_options(${name} PRIVATE -Wno-gnu-zero-variadic-macro-arguments)
  endif()
  # Optimisation. The libraries, the command, the Python module and the benchmarks keep the
  # build's flags: they are what users run and what the benchmarks time. A test needs the same
  # IEEE semantics (no fast-math, no FMA contraction on the x86-64 baseline), not the same speed:
  # the optimised build's ctest runs in about a minute, its compile takes five. So in an
  # optimised build the tests compile at -O1: less compiler time, the same numbers bit for bit
  # (docs/testing.md, "CI duration"). RELEASE_FLAGS keeps the build's flags for a test of the
  # optimised code itself (the real-time tests: zero allocations, the soak). AT_O0: -O0 in both
  # builds, for a third to a half of the compiler time, where the tests run seconds longer at
  # most. Not for an executable whose tests run header code for long, nor for one that
  # instantiates what a compiled library runs (the filters, the identify fits' Jets): the linker
  # keeps one copy of each inline function, the test's, and the library would run it at -O0
  # too (the tuner's tests ran 3-22x longer under the sanitizers). At -O1 that costs little.
  if(ARG_AT_O0)
    target_compile_options(${name} PRIVATE -O0)
  elseif(NOT JAIA_AIE_SANITIZE AND NOT ARG_RELEASE_FLAGS
         AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  if(JAIA_AIE_SANITIZE)
    # Tests whose long searches repeat the same code paths run a shorter version under the
    # sanitizers (each says what it shortens).
    target_compile_definitions(${name} PRIVATE JAIA_AIE_UNDER_SANITIZERS=1)
    # Four UBSan checks stay with the libraries, the command and the fuzz targets, where bytes
    # from files are cast and parsed and the project's virtual calls are made (row sources, fit
    # engines, the forward pass), and are off in the tests' own units: in test code and the
    # header filters it instantiates, a null or far-off pointer that is used is AddressSanitizer's
    # report anyway and the Eigen objects are aligned by their types. 11 % less sanitizer-build
    # CPU, 25 % less test CPU (docs/testing.md, "CI duration").
    target_compile_options(${name} PRIVATE -fno-sanitize=alignment,null,pointer-overflow,vptr)
  endif()
  # LONG: the executable holds tests of tens of seconds. ctest starts tests of a higher COST
  # first; on a fresh clone, with no timing history, the long ones would otherwise run last,
  # alone on one core.
  set(cost)
  if(ARG_LONG)
    set(cost COST 100)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "JAIA_AIE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${cost})
endfunction()

add_subdirectory(support)
add_subdirectory(core)
# The firmware build (-fno-exceptions) and the installed-header consumer check how the headers
# compile, which the optimised build does; the code they run is the core tests', which the
# sanitizer build runs. So are the real-time tests: the zero-allocation proof needs its own
# malloc, which the sanitizers own, and the soak shows that round-off does not pile up in the
# optimised code; the step functions it runs are the core tests', under the sanitizers too.
if(NOT JAIA_AIE_SANITIZE)
  add_subdirectory(realtime)
  add_subdirectory(firmware)
  add_subdirectory(install)
endif()
if(JAIA_AIE_BUILD_TOOLS)
  # Longest units first: ninja starts the compilations that are ready in the order of its
  # manifest, which follows these lines, and the test units become ready together once the
  # libraries are built. With tune (58 s under the sanitizers) last, it compiled alone for the
  # last 50 s of the sanitizer build while the other core idled (docs/testing.md, "CI duration").
  add_subdirectory(tune)
  add_subdirectory(replay)
  add_subdirectory(identify)
  add_subdirectory(sim)
  add_subdirectory(config)
  add_subdirectory(log)
  add_subdirectory(cli)
  add_subdirectory(package)
endif()
