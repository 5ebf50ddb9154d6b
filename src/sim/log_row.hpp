#pragma once
// One row of the simulated log: a sensor sample with the truth at the same instant.
#include <limits>

namespace jaia_aie::sim {

enum class RowKind { kGps, kCompass, kTank };

/// One sensor sample with the truth at the same instant. NaN = not measured on this row.
struct LogRow {
  static constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
  RowKind kind = RowKind::kGps;
  double time_s = 0.0;  ///< since the start (start_time_s not added)
  // GPS rows
  double lat_deg = kMissing;
  double lon_deg = kMissing;
  double sog_mps = kMissing;
  double cog_deg = kMissing;
  double hdop = kMissing;
  int gps_mode = 0;
  int gps_quality = 0;            ///< GGA quality (written only with gps.fix_quality_changes)
  double fix_sd_m = kMissing;     ///< the receiver's reported σ per axis (GST), if any
  bool gps_outlier = false;       ///< the fix carries an outlier offset (not written)
  double gps_north_m = kMissing;  ///< the measured fix in the local frame (not written)
  double gps_east_m = kMissing;
  // compass rows
  double heading_deg = kMissing;
  // tank rows
  double distance_m = kMissing;
  double speed_mps = kMissing;
  // every row
  double throttle_pct = 0.0;  ///< commands in force just after this instant
  double rudder_pct = 0.0;
  double true_lat_deg = 0.0;
  double true_lon_deg = 0.0;
  double true_north_m = 0.0;
  double true_east_m = 0.0;
  double true_heading_deg = 0.0;  ///< [0, 360), clockwise from north
  double true_speed_mps = 0.0;    ///< speed over ground, negative when moving astern
  double true_surge_mps = 0.0;    ///< speed through water along the hull
  double true_yaw_rate_rad_s = 0.0;
  double true_distance_m = 0.0;     ///< straight-line distance from the start point
  double true_thrust_n = 0.0;       ///< thrust really produced
  double true_yaw_torque_nm = 0.0;  ///< rudder torque really produced
};

}  // namespace jaia_aie::sim
