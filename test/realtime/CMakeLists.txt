# Real-time guarantees of the step functions: no heap allocation, no drift over 10⁷ steps.
# Label: realtime.
# Not in the sanitizer build (test/CMakeLists.txt): the allocation counter interposes malloc,
# which the sanitizers own.
set(realtime_sources soak_test.cpp no_allocation_test.cpp malloc_counter.cpp)
# It defines malloc and operator new: a translation unit of its own.
set_source_files_properties(malloc_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# RELEASE_FLAGS: the zero-allocation proof and the soak are about the filters as an optimised
# build compiles them, so this executable keeps the build's -O2 where the other tests take -O1.
jaia_aie_add_gtest(jaia_aie_realtime_tests SOURCES ${realtime_sources} LABELS realtime LONG
                   RELEASE_FLAGS OPTIMISED_SET)
