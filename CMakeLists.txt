cmake_minimum_required(VERSION 3.21)
project(jaia_aie VERSION 0.1.0 DESCRIPTION "Adaptive input estimation for small marine vehicles" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Only the real-time headers are needed by a consumer; everything else is optional.
option(JAIA_AIE_BUILD_TOOLS "Build the compiled libraries and the jaia-aie command" ${PROJECT_IS_TOP_LEVEL})
option(JAIA_AIE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(JAIA_AIE_BUILD_BENCHMARKS "Build the Google Benchmark executables" ${PROJECT_IS_TOP_LEVEL})
option(JAIA_AIE_WERROR "Treat warnings as errors in this project's targets" OFF)
option(JAIA_AIE_BUILD_PYTHON "Build the Python extension module (pyproject.toml turns it on)" OFF)
option(JAIA_AIE_UNITY_BUILD "Compile the libraries, the test executables and the command as unity builds (faster builds)" ON)
option(JAIA_AIE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JAIA_AIE_FUZZ "Build the libFuzzer targets (clang; test/fuzz, scripts/fuzz.sh)" OFF)
# "optimised": only the tests whose subject is the optimised build itself (real-time, firmware,
# installed headers, package, explicit instantiations), the golden replay, the tuner's tests
# (shortened under the sanitizers) and the command's tests; for an optimised build beside a
# sanitizer build that runs the other test executables, compiled at the same -O1 (scripts/test.sh;
# docs/testing.md, "CI duration").
set(JAIA_AIE_TEST_SET "all" CACHE STRING "Which tests to build: all, or optimised")
set_property(CACHE JAIA_AIE_TEST_SET PROPERTY STRINGS all optimised)
if(NOT JAIA_AIE_TEST_SET MATCHES "^(all|optimised)$")
  message(FATAL_ERROR "JAIA_AIE_TEST_SET=${JAIA_AIE_TEST_SET}: expected all or optimised")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake" /usr/share/cmake/geographiclib)
include(GNUInstallDirs)
include(JaiaAieWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Nothing here reads errno after a math function, and without that obligation the compiler may
# fuse sin and cos of one angle into one sincos call and inline sqrt (same results, fewer calls
# in the filters' steps). Only this project's own targets: a consumer's flags are its own.
add_compile_options(-fno-math-errno)

# The fuzz targets (JAIA_AIE_FUZZ) need the sanitizers too: one clang build with both options
# serves the sanitizer tests and the fuzzers (scripts/test.sh). UBSan's object-size check is off:
# AddressSanitizer already checks every load and store against the bounds of its allocation,
# and the check cost 8-19 % of the compiler time of the units measured (docs/testing.md, "CI
# duration"). Four more are off in the tests' own units (test/CMakeLists.txt).
if(JAIA_AIE_SANITIZE OR JAIA_AIE_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=object-size
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing: the compiled libraries that the fuzz targets link are instrumented for libFuzzer's
# coverage (cmake/JaiaAieFuzzInstrumentation.cmake, below); the fuzz targets alone link
# libFuzzer's main (test/fuzz/CMakeLists.txt). Tests and the command link the instrumented
# libraries like any others (the sanitizer runtime provides the hooks).
if(JAIA_AIE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "JAIA_AIE_FUZZ needs clang (CXX=clang++)")
endif()

# ---- The header library: models and real-time filters (Eigen only) ----
add_library(jaia_aie INTERFACE)
add_library(jaia_aie::jaia_aie ALIAS jaia_aie)
target_include_directories(jaia_aie INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jaia_aie INTERFACE Eigen3::Eigen)
target_compile_features(jaia_aie INTERFACE cxx_std_17)

install(TARGETS jaia_aie EXPORT jaia_aieTargets)
install(DIRECTORY include/jaia_aie DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(JAIA_AIE_BUILD_TOOLS)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(Ceres 2.1 REQUIRED)
  enable_language(C) # FindHDF5 test-compiles a C program
  find_package(HDF5 REQUIRED COMPONENTS C) # the .h5 log reader (libhdf5-dev)
  find_package(GeographicLib REQUIRED) # Debian ships only a find module
  if(NOT TARGET GeographicLib::GeographicLib)
    add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
    set_target_properties(GeographicLib::GeographicLib PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
      INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
  endif()
  # The Python module links the compiled libraries statically: every one position-independent.
  if(JAIA_AIE_BUILD_PYTHON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
  add_subdirectory(src)
  add_subdirectory(apps)
  if(JAIA_AIE_FUZZ)
    add_subdirectory(test/fuzz)
    include(JaiaAieFuzzInstrumentation)
    jaia_aie_instrument_fuzzed_libraries()
  endif()
endif()

if(JAIA_AIE_BUILD_PYTHON)
  add_subdirectory(python)  # docs/python.md
endif()

if(JAIA_AIE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()

if(JAIA_AIE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmark)
endif()

# ---- Package config so that find_package(jaia_aie CONFIG) works from an install ----
include(CMakePackageConfigHelpers)
set(JAIA_AIE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jaia_aie)
install(EXPORT jaia_aieTargets NAMESPACE jaia_aie:: DESTINATION ${JAIA_AIE_CMAKE_DIR})
configure_package_config_file(cmake/jaia_aieConfig.cmake.in
  ${PROJECT_BINARY_DIR}/jaia_aieConfig.cmake INSTALL_DESTINATION ${JAIA_AIE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/jaia_aieConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/jaia_aieConfig.cmake ${PROJECT_BINARY_DIR}/jaia_aieConfigVersion.cmake
  DESTINATION ${JAIA_AIE_CMAKE_DIR})

# ---- Documentation, under the Debian package's name (the project's name has an underscore) ----
set(JAIA_AIE_DOC_DIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/jaia-aie)
install(FILES README.md DESTINATION ${JAIA_AIE_DOC_DIR})
# docs/ beside README.md so that the README's links still resolve; matched at install time, so a
# new page needs no re-configure.
install(DIRECTORY docs/ DESTINATION ${JAIA_AIE_DOC_DIR}/docs FILES_MATCHING PATTERN "*.md")

# ---- Debian package: cpack -G DEB (docs/packaging.md) ----
include(JaiaAiePackaging)
