#pragma once
// The grid's defaults, in one home for the library (IncrementModel, the presets, the firmware's
// IncrementBuilder), the configuration (step_s, max_gap_s), identify and the Python bindings.
// No dependencies: a firmware build includes it with the increment builder.

namespace jaia_aie {

/// The grid step T [s]: the paper's (its data's sample period).
inline constexpr double kDefaultStepS = 0.546;

/// The longest gap [s] between two bracketing samples that is still interpolated
/// (docs/algorithm.md §2).
inline constexpr double kDefaultMaxGapS = 2.0;

}  // namespace jaia_aie
