#pragma once
// "No value": the one NaN of every sample, grid step, estimate and output field.
#include <limits>

namespace jaia_aie {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

namespace grid {
using jaia_aie::kNaN;  // the step grid's own spelling, grid::kNaN
}  // namespace grid

}  // namespace jaia_aie
