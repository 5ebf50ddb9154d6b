#pragma once
// A test-only malloc/calloc/realloc interposer with an armed counter. Eigen calls malloc
// directly and EIGEN_RUNTIME_NO_MALLOC is compiled out with NDEBUG, so counting operator new
// would miss allocations in an optimised build; this catches both (operator new uses malloc).
#include <cstddef>

namespace jaia_aie::realtime_testing {

/// Starts counting allocations made by any thread.
void arm_allocation_counter();
/// Stops counting and returns how many allocations happened while armed.
long disarm_allocation_counter();

}  // namespace jaia_aie::realtime_testing
