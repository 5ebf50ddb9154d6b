#pragma once
// One step of the uniform grid t_k = t_0 + k T onto which a log is resampled
// (docs/algorithm.md §2): the measurements the filters take, and the truth when the log has it.
#include <cmath>
#include <cstdint>

#include "jaia_aie/surge_source.hpp"

namespace jaia_aie {

/// One grid step. Angles in radians inside the library; positions in metres north and east of
/// the tangent plane at the first usable fix (common/geodesy.hpp).
struct GridStep {
  std::int64_t k = 0;
  double t_s = 0.0;  ///< seconds since the first grid time
  /// t_s on the log's own clock: LogSummary::first_grid_time_s + t_s (seconds of time_s, or
  /// Unix seconds when the log has time_us).
  double log_time_s = 0.0;
  // The surge measurement chosen by config.surge.measurement and the heading increment; NaN: no
  // measurement (always NaN at k = 0).
  double dS_meas_m = 0.0, dtheta_meas_rad = 0.0;
  double heading_meas_rad = 0.0, north_meas_m = 0.0, east_meas_m = 0.0;  ///< NaN if none
  double throttle_pct = 0.0, rudder_pct = 0.0, sog_mps = 0.0;  ///< NaN if the log has none
  double true_north_m = 0.0, true_east_m = 0.0, true_heading_rad = 0.0, true_speed_mps = 0.0,
         true_thrust_n = 0.0, true_yaw_torque_nm = 0.0;  ///< NaN if none
  double dS_gps_difference_m = 0.0;  ///< |r_k - r_{k-1}|, whatever the configured measurement
  double dS_sog_m = 0.0;  ///< ∫ sog dt over the step (interpolated, every sample), NaN without
  double dS_gps_along_heading_m = 0.0;  ///< (r_k - r_{k-1}) · the heading halfway through the step
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;  ///< the tangent plane's origin
  /// The newest position / heading sample at or before t_k (sample-and-hold, no gap limit);
  /// where a track must start even when step 0 has no interpolated measurement.
  double held_north_m = 0.0, held_east_m = 0.0, held_heading_rad = 0.0;
};

/// surge.measurement "auto": the log decides at its first grid step with a surge increment,
/// "sog" if that step has one from the speed over ground, else "gps_along_heading" (so a sog_mps
/// column left empty, as in a converted log, is no SOG): tune's choice for a log without SOG
/// (docs/tuning.md, "The surge measurement"). No step before it has an increment of
/// any measurement, so a filter that waited for the choice has taken the same steps as one
/// given it from the start. The reader, replay's filters and tune decide by this alone.
class SurgeMeasurementChoice {
 public:
  /// Sees the next grid step (in order); true once the choice is made (at this step or before).
  bool see(const GridStep& g) {
    if (!decided_ && (std::isfinite(g.dS_sog_m) || std::isfinite(g.dS_gps_difference_m))) {
      decided_ = true;
      measurement_ = std::isfinite(g.dS_sog_m) ? SurgeSource::kSog : SurgeSource::kGpsAlongHeading;
    }
    return decided_;
  }
  bool decided() const { return decided_; }
  /// The choice; "gps_along_heading" until it is made (a log without any surge increment).
  SurgeSource measurement() const { return measurement_; }

 private:
  bool decided_ = false;
  SurgeSource measurement_ = SurgeSource::kGpsAlongHeading;
};

}  // namespace jaia_aie
