# Real-time guarantees of the step functions: no heap allocation, no drift over 10⁷ steps.
# Label: realtime.
set(realtime_sources soak_test.cpp)
# The allocation counter interposes malloc, which the sanitizers own: optimised builds only.
if(NOT JAIA_AIE_SANITIZE)
  list(APPEND realtime_sources no_allocation_test.cpp malloc_counter.cpp)
  # It defines malloc and operator new: a translation unit of its own.
  set_source_files_properties(malloc_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
jaia_aie_add_gtest(jaia_aie_realtime_tests SOURCES ${realtime_sources} LABELS realtime)
if(JAIA_AIE_SANITIZE)
  # The 10⁷-step soak is the optimised build's; under the sanitizers 10⁶ steps check the same
  # code paths for memory errors in a tenth of the time.
  target_compile_definitions(jaia_aie_realtime_tests PRIVATE JAIA_AIE_SOAK_STEPS=1000000)
endif()
