#include "log/measurements.hpp"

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
  if (from_log_ && choice_.see(out)) surge_measurement_ = choice_.measurement();
  out.dS_meas_m = select_surge_increment(surge_measurement_, out.dS_gps_difference_m,
                                         out.dS_gps_along_heading_m, out.dS_sog_m);
  return out;
}

}  // namespace jaia_aie::log
