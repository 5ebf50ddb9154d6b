#pragma once
// Which measured surge increment ΔS the filters take, for the firmware (IncrementBuilder) and for
// replay's configuration (surge.measurement: "gps_difference" or "sog") alike.

namespace jaia_aie {

/// The distance between consecutive fixes (the paper's), or T × the mean speed over ground over
/// the step.
enum class SurgeSource { kGpsDifference, kSog };

}  // namespace jaia_aie
