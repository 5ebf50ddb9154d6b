# Real-time guarantees of the step functions: no heap allocation, no drift over 10⁷ steps.
jaia_aie_add_gtest(soak_test SOURCES soak_test.cpp LABELS realtime)
if(JAIA_AIE_SANITIZE)
  # The 10⁷-step soak is the optimised build's; under the sanitizers 10⁶ steps check the same
  # code paths for memory errors in a tenth of the time.
  target_compile_definitions(soak_test PRIVATE JAIA_AIE_SOAK_STEPS=1000000)
endif()

# The allocation counter interposes malloc, which the sanitizers own: optimised builds only.
if(NOT JAIA_AIE_SANITIZE)
  jaia_aie_add_gtest(no_allocation_test SOURCES no_allocation_test.cpp malloc_counter.cpp
                     LABELS realtime)
endif()
