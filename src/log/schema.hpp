#pragma once
// The log schema (one home, header-only so that the configuration can use it without linking the
// reader): the canonical columns of a native log, with units, and the Jaia Data Vision (JDV)
// export names recognised for each. docs/outputs.md lists them.
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jaia_aie::log {

/// The canonical columns, in schema order.
enum Field : int {
  kTimeS,
  kTimeUs,
  kLat,
  kLon,
  kHeading,
  kThrottle,
  kRudder,
  kSog,
  kCog,
  kHdop,
  kGpsMode,
  kGpsQuality,
  kFixSd,
  kTrueLat,
  kTrueLon,
  kTrueHeading,
  kTrueSpeed,
  kTrueThrust,
  kTrueYawTorque,
  kFieldCount
};

/// What a value outside a column's plausible range means.
enum class OutOfRange {
  kError,     ///< rejected: "FILE:LINE:COL: column 'NAME': VALUE is outside the plausible range"
  kWrapWarn,  ///< an angle: any finite value is wrapped into [0, 360); values outside the range
              ///< are counted in one warning (stderr and summary.json)
};

struct ColumnSpec {
  const char* name;
  const char* unit;
  const char* meaning;
  double low, high;  ///< the plausible range (docs/cli.md, "Input ranges and exit codes")
  OutOfRange out_of_range;
};

// The ranges are generous bounds of what a sensor or a command can mean, so that a corrupt cell
// is an error naming it rather than garbage downstream: a time within ±1e12 s (±1e18 µs) keeps
// the grid's arithmetic exact to well below the smallest step; commands are percentages;
// speeds, thrusts and torques are orders of magnitude beyond a small vessel's.
inline constexpr std::array<ColumnSpec, kFieldCount> kColumns = {{
    {"time_s", "s", "time on any clock (one of time_s, time_us; time_s wins)", -1e12, 1e12,
     OutOfRange::kError},
    {"time_us", "us", "microseconds since the Unix epoch (JDV '_utime_')", -1e18, 1e18,
     OutOfRange::kError},
    {"lat_deg", "deg", "GPS latitude, WGS-84", -90.0, 90.0, OutOfRange::kError},
    {"lon_deg", "deg", "GPS longitude, WGS-84", -180.0, 180.0, OutOfRange::kError},
    {"heading_deg", "deg", "true heading, clockwise from north", -360.0, 720.0,
     OutOfRange::kWrapWarn},
    {"throttle_pct", "%", "throttle command", -100.0, 100.0, OutOfRange::kError},
    {"rudder_pct", "%", "rudder command", -100.0, 100.0, OutOfRange::kError},
    {"sog_mps", "m/s", "GPS speed over ground", 0.0, 100.0, OutOfRange::kError},
    {"cog_deg", "deg", "GPS course over ground (fused by the navigation filter)", -360.0, 720.0,
     OutOfRange::kWrapWarn},
    {"hdop", "1",
     "horizontal dilution of precision (scales the fix sigma with navigation.hdop_reference)", 0.0,
     1000.0, OutOfRange::kError},
    {"gps_mode", "1", "gpsd fix mode; a fix with mode < 2 is rejected", 0.0, 3.0,
     OutOfRange::kError},
    {"gps_quality", "1",
     "GGA fix quality: 0 invalid, 1 autonomous, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 dead "
     "reckoning (navigation.fix_quality sets each one's sigma)",
     0.0, 8.0, OutOfRange::kError},
    {"fix_sd_m", "m", "the fix's own sigma per axis (NMEA GST); overrides the quality's", 0.0, 1e4,
     OutOfRange::kError},
    {"true_lat_deg", "deg", "ground-truth latitude (simulated logs)", -90.0, 90.0,
     OutOfRange::kError},
    {"true_lon_deg", "deg", "ground-truth longitude", -180.0, 180.0, OutOfRange::kError},
    {"true_heading_deg", "deg", "ground-truth heading", -360.0, 720.0, OutOfRange::kWrapWarn},
    {"true_speed_mps", "m/s", "ground-truth surge speed", -100.0, 100.0, OutOfRange::kError},
    {"true_thrust_n", "N", "ground-truth thrust", -1e6, 1e6, OutOfRange::kError},
    {"true_yaw_torque_nm", "N m", "ground-truth yaw torque", -1e6, 1e6, OutOfRange::kError},
}};

/// The longest log line accepted (header included): far beyond any log's rows (a JDV export
/// with hundreds of columns is a few kB), so that a corrupt file is an error naming the line.
inline constexpr std::size_t kMaxLineBytes = 1 << 20;

/// The canonical column names, in schema order (the names `config.columns` may map).
inline const std::vector<std::string>& canonical_column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ColumnSpec& column : kColumns) out.emplace_back(column.name);
    return out;
  }();
  return names;
}

/// The JDV column-name suffixes recognised for a canonical column, in priority order (a log
/// column matches when it equals the suffix or ends with "/" + suffix).
using JdvSuffixes = std::vector<std::pair<Field, std::vector<std::string>>>;

inline const JdvSuffixes& jdv_suffixes() {
  // Priority: the raw GPS (gpsd TPV, 5 Hz) before the fused NodeStatus (5 Hz sample-and-hold)
  // before BotStatus (1 Hz, quantised). Heading: true heading only, never the IMU's magnetic
  // euler_angles/heading.
  static const JdvSuffixes suffixes = {
      {kTimeUs, {"_utime_"}},
      {kLat, {"TimePositionVelocity/location/lat", "global_fix/lat", "location/lat"}},
      {kLon, {"TimePositionVelocity/location/lon", "global_fix/lon", "location/lon"}},
      {kHeading, {"pose/heading", "attitude/heading"}},
      {kSog, {"TimePositionVelocity/speed", "speed/over_ground"}},
      {kCog,
       {"TimePositionVelocity/track", "pose/course_over_ground", "course_over_ground", "track"}},
      {kHdop, {"SkyView/hdop", "hdop"}},
      {kGpsMode, {"TimePositionVelocity/mode", "mode"}},
      {kThrottle, {"control_surfaces/motor"}},
      {kRudder, {"control_surfaces/rudder"}},
  };
  return suffixes;
}

/// The field of a canonical name; -1 if there is none.
inline int field_of(std::string_view name) {
  for (int f = 0; f < kFieldCount; ++f)
    if (name == kColumns[static_cast<std::size_t>(f)].name) return f;
  return -1;
}

}  // namespace jaia_aie::log
