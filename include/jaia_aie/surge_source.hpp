#pragma once
// Which measured surge increment ΔS the filters take, for the firmware (IncrementBuilder) and for
// replay's configuration (surge.measurement: "gps_difference", "gps_along_heading" or "sog") alike.

namespace jaia_aie {

/// The distance between consecutive fixes (the paper's), the part of their difference along the
/// heading, or T × the mean speed over ground over the step (docs/algorithm.md §2).
enum class SurgeSource { kGpsDifference, kSog, kGpsAlongHeading };

/// The increment `source` names among the three a grid step has (NaN: none).
inline double select_surge_increment(SurgeSource source, double gps_difference_m,
                                     double gps_along_heading_m, double sog_m) noexcept {
  switch (source) {
    case SurgeSource::kSog:
      return sog_m;
    case SurgeSource::kGpsAlongHeading:
      return gps_along_heading_m;
    case SurgeSource::kGpsDifference:
      break;
  }
  return gps_difference_m;
}

}  // namespace jaia_aie
