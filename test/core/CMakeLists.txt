# Core tests: the real-time header library against independent references written from
# docs/algorithm.md (test/support/dense_reference.hpp and dense_navigation_reference.hpp).
# Label: core. One executable, compiled as unity groups: the files of a group instantiate
# the same filters, references and Eigen kernels, which one translation unit compiles once
# (about half the compiler time of separate files; docs/testing.md, "CI duration").
jaia_aie_add_gtest(jaia_aie_core_tests LABELS core UNITY_GROUPS
  core_aie aie_test.cpp,aie_health_test.cpp,aie_orders_test.cpp,rls_markov_test.cpp,status_test.cpp
  core_kf kalman_filter_test.cpp,augmented_kf_test.cpp,estimation_quality_test.cpp,model_test.cpp,validation_test.cpp,instantiation_test.cpp
  # The navigation filter and smoother (docs/navigation.md): the dense transcription, fault
  # scenarios and consistency on seeded runs (with the header-only streams of src/common/random.hpp).
  core_navigation navigation_filter_test.cpp,navigation_edges_test.cpp,navigation_fault_test.cpp,navigation_consistency_test.cpp)
target_include_directories(jaia_aie_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Every member of the real-time templates compiles for every scalar (explicit instantiations):
# a check of the compiler's, with nothing to run, so the optimised build makes it and the
# sanitizer build, where it would cost a fifth of the compile time, does not.
if(NOT JAIA_AIE_SANITIZE)
  set(instances instantiate_float.cpp instantiate_double.cpp instantiate_long_double.cpp)
  set_source_files_properties(${instances} PROPERTIES UNITY_GROUP core_instances)
  target_sources(jaia_aie_core_tests PRIVATE ${instances})
endif()
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's packet math for the long double,
# run-time-sized AdaptiveInputEstimator (the vector is ThetaVector::Zero(n) just above); reported
# to the header's owner.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(jaia_aie_core_tests PRIVATE -Wno-maybe-uninitialized)
endif()
# The Ceres Jet instantiation needs Ceres (found when the tools are built).
if(TARGET Ceres::ceres)
  jaia_aie_add_gtest(jaia_aie_core_jet_test SOURCES jet_test.cpp LIBS Ceres::ceres LABELS core)
endif()
