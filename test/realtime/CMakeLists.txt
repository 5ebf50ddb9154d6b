# Real-time guarantees of the step functions: no heap allocation, no drift over 10⁷ steps.
jaia_aie_add_gtest(soak_test SOURCES soak_test.cpp LABELS realtime)

# The allocation counter interposes malloc, which the sanitizers own: optimised builds only.
if(NOT JAIA_AIE_SANITIZE)
  jaia_aie_add_gtest(no_allocation_test SOURCES no_allocation_test.cpp malloc_counter.cpp
                     LABELS realtime)
endif()
