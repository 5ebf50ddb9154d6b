# Core tests: the real-time header library against independent references written from
# docs/algorithm.md (test/support/dense_reference.hpp and dense_navigation_reference.hpp).
# Label: core. Compiled as unity groups: the files of a group instantiate the same filters,
# references and Eigen kernels, which one translation unit compiles once (about half the
# compiler time of separate files; docs/testing.md, "CI duration").

# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's packet math for the long double,
# run-time-sized AdaptiveInputEstimator (the vector is ThetaVector::Zero(n) just above); reported
# to the header's owner.
set(gcc_eigen_options $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# The AIE (with its health monitor and orders) and the navigation filter and smoother (the dense
# transcription, fault scenarios and consistency on seeded runs, with the header-only streams
# of src/common/random.hpp).
jaia_aie_add_gtest(jaia_aie_core_tests LABELS core LONG UNITY_GROUPS
  core_aie aie_test.cpp,aie_health_test.cpp,aie_orders_test.cpp,rls_markov_test.cpp,status_test.cpp
  core_navigation navigation_filter_test.cpp,navigation_edges_test.cpp,navigation_speed_schedule_test.cpp,navigation_fault_test.cpp,navigation_consistency_test.cpp,navigation_consider_test.cpp
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/src OPTIONS ${gcc_eigen_options})

# The models, the KF and the augmented KF, validation and the scalar types. An executable of its
# own so that it can compile at -O0 in both builds: 2.9× less compiler time under the sanitizers
# and 1.7× less than -O2, for tests that then run seconds longer (the AIE's and the navigation's
# would run 6–12× longer; docs/testing.md, "CI duration").
jaia_aie_add_gtest(jaia_aie_core_kf_tests LABELS core AT_O0 UNITY_GROUPS
  core_kf kalman_filter_test.cpp,fixed_symmetric_test.cpp,augmented_kf_test.cpp,estimation_quality_test.cpp,model_test.cpp,validation_test.cpp,instantiation_test.cpp
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/src  # random.hpp
  OPTIONS ${gcc_eigen_options})
# Every member of the real-time templates compiles for every scalar (explicit instantiations):
# a check of the compiler's, with nothing to run. So the files link into nothing and only the
# optimised build checks them (in the sanitizer build they would check nothing more). They are
# compiled with -fsyntax-only: the front end instantiates every member of an explicit
# instantiation definition, so the same errors and warnings appear (a member broken for long
# double, an Eigen size mismatch, a -Wdouble-promotion were reported identically) for two thirds
# of the CPU of -O0 code generation (docs/testing.md, "CI duration"). The launcher leaves an empty
# object file, which nothing links, so that the step counts as done.
if(NOT JAIA_AIE_SANITIZE)
  add_library(jaia_aie_instantiation_check OBJECT instantiate_float.cpp instantiate_double.cpp
                                                  instantiate_long_double.cpp)
  target_link_libraries(jaia_aie_instantiation_check PRIVATE jaia_aie::jaia_aie)
  set_target_properties(jaia_aie_instantiation_check PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD}
                                                                UNITY_BUILD_BATCH_SIZE 8)
  target_compile_options(jaia_aie_instantiation_check PRIVATE -fsyntax-only)
  set_target_properties(jaia_aie_instantiation_check PROPERTIES CXX_COMPILER_LAUNCHER
                        "sh;${PROJECT_SOURCE_DIR}/cmake/syntax_only_launcher.sh")
  jaia_aie_set_warnings(jaia_aie_instantiation_check)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(jaia_aie_instantiation_check PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()
# The Ceres Jet instantiation needs Ceres (found when the tools are built).
if(TARGET Ceres::ceres)
  jaia_aie_add_gtest(jaia_aie_core_jet_test SOURCES jet_test.cpp LIBS Ceres::ceres LABELS core
                     AT_O0)
endif()
