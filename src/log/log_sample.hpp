#pragma once
// One raw sample of a log, at its own time (not resampled): what the event-driven navigation
// filter fuses, or the command it holds (LogReadOptions::on_sample).
#include <limits>

namespace jaia_aie {

struct LogSample {
  /// The sensors first (their order is NavigationSensor's), then the rudder command, which is
  /// no measurement: it schedules the yaw rate's process noise (docs/navigation.md).
  enum Kind : int { kFix, kHeading, kSog, kCog, kYawCommand };
  static constexpr int kKinds = 5;
  Kind kind = kFix;
  /// Seconds since the first grid time (GridStep::t_s's clock; negative before the grid starts).
  double t_s = 0.0;
  /// kFix: latitude and longitude [deg, WGS-84]; kHeading, kCog: degrees clockwise from north in
  /// [0, 360) (b unused); kSog: m/s (b unused); kYawCommand: rudder_pct [%] (b unused).
  double a = 0.0, b = 0.0;
  /// kFix: the log's gps_quality, fix_sd_m (the receiver's own σ per axis, m; NMEA GST) and
  /// hdop for this fix (NaN: not in the log). fix_use (config/config.hpp) turns them into the
  /// variance the filter fuses and whether the GPS-bias state applies, when it is fused, so
  /// that `tune` may change the configuration after reading.
  float gps_quality = std::numeric_limits<float>::quiet_NaN();
  float fix_sd_m = std::numeric_limits<float>::quiet_NaN();
  float hdop = std::numeric_limits<float>::quiet_NaN();
};

}  // namespace jaia_aie
