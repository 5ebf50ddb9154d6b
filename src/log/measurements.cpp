#include "log/measurements.hpp"

#include <cmath>

#include "jaia_aie/angles.hpp"

namespace jaia_aie::log {

GridStep MeasurementBuilder::build(const ResampledStep& step, std::int64_t k, double t_s) {
  const auto& v = step.v;
  GridStep out;
  out.k = k;
  out.t_s = t_s;
  out.north_meas_m = v[kNorth];
  out.east_meas_m = v[kEast];
  out.heading_meas_rad = v[kHeadingDeg] * kRadiansPerDegree;
  out.sog_mps = v[kSogValue];
  out.throttle_pct = v[kThrottleValue];
  out.rudder_pct = v[kRudderValue];
  out.true_north_m = v[kTrueNorth];
  out.true_east_m = v[kTrueEast];
  out.true_heading_rad = v[kTrueHeadingDeg] * kRadiansPerDegree;
  out.true_speed_mps = v[kTrueSpeedValue];
  out.true_thrust_n = v[kTrueThrustValue];
  out.true_yaw_torque_nm = v[kTrueTorqueValue];
  out.origin_lat_deg = origin_lat_deg_;
  out.origin_lon_deg = origin_lon_deg_;
  out.held_north_m = v[kHeldNorth];
  out.held_east_m = v[kHeldEast];
  out.held_heading_rad = v[kHeldHeadingDeg] * kRadiansPerDegree;
  // The rule is the firmware's (jaia_aie/step_grid.hpp): both give the same bits.
  const grid::StepIncrements increments =
      rule_.next(k, out.north_meas_m, out.east_meas_m, out.heading_meas_rad, v[kSogIntegral]);
  out.dS_gps_difference_m = increments.dS_gps_difference_m;
  out.dS_sog_m = increments.dS_sog_m;
  out.dS_gps_along_heading_m = increments.dS_gps_along_heading_m;
  out.dtheta_meas_rad = increments.dtheta_rad;
  if (from_log_) {
    if (choice_.see(out)) surge_measurement_ = choice_.measurement();
    sog_steps_ += std::isfinite(out.dS_sog_m) ? 1 : 0;
    gps_steps_ += std::isfinite(out.dS_gps_difference_m) ? 1 : 0;
  }
  out.dS_meas_m = select_surge_increment(surge_measurement_, out.dS_gps_difference_m,
                                         out.dS_gps_along_heading_m, out.dS_sog_m);
  return out;
}

std::string MeasurementBuilder::choice_doubt() const {
  if (!from_log_ || !choice_.decided()) return {};
  const bool sog = surge_measurement_ == SurgeMeasurement::kSog;
  // tune's rule for SOG as data: on at least half as many steps as the GPS differences.
  const bool sog_as_data = sog_steps_ > 0 && 2 * sog_steps_ >= gps_steps_;
  if (sog == sog_as_data) return {};
  const std::int64_t taken = sog ? sog_steps_ : gps_steps_, other = sog ? gps_steps_ : sog_steps_;
  return std::string("surge.measurement \"auto\" took ") +
         (sog ? "the speed over ground, which the log's first surge increment has, but only " +
                    std::to_string(taken) + " grid steps have one against " +
                    std::to_string(other) +
                    " with a GPS difference: set surge.measurement \"gps_difference\""
              : "the fixes' difference along the heading, the log's first surge increment "
                "having no speed over ground, but " +
                    std::to_string(other) + " grid steps have one (" + std::to_string(taken) +
                    " a GPS difference): set surge.measurement \"sog\"") +
         " (docs/algorithm.md §2)";
}

}  // namespace jaia_aie::log
