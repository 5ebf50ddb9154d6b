#pragma once
// Runs a scenario: the vehicle, Jaiabot's controllers, the environment and the sensors, and
// writes the log with ground truth.
#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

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
  double true_speed_mps = 0.0;    ///< speed over ground
  double true_surge_mps = 0.0;    ///< speed through water along the hull
  double true_yaw_rate_rad_s = 0.0;
  double true_distance_m = 0.0;     ///< path length through the water since the start
  double true_thrust_n = 0.0;       ///< thrust really produced
  double true_yaw_torque_nm = 0.0;  ///< rudder torque really produced
};

struct SimulationResult {
  Scenario scenario;
  std::vector<LogRow> rows;  ///< in time order
};

using RowSink = std::function<void(const LogRow&)>;

/// Runs the scenario, handing each row to `sink` in time order (memory stays constant).
void simulate(const Scenario& scenario, const RowSink& sink);

/// Runs the scenario and keeps every row.
SimulationResult simulate(const Scenario& scenario);

enum class TimeColumn { kSeconds, kUnixMicroseconds };

/// Writes the rows as CSV: the native log for field missions, the reduced identification formats
/// for tank_step (time, distance_m, speed_mps, input, ...) and yaw_ramp (time, heading_deg,
/// input, ...).
void write_csv(const SimulationResult& result, TimeColumn time_column, std::ostream& out);

/// Runs the scenario and streams the CSV (write_csv's format) to `out`.
void simulate_to_csv(const Scenario& scenario, TimeColumn time_column, std::ostream& out);

/// Appends one CSV line (with its newline) for `row`.
void append_csv_row(std::string& line, const Scenario& scenario, TimeColumn time_column,
                    const LogRow& row);

/// Header of the CSV written for `mission`.
std::string csv_header(Mission mission, TimeColumn time_column);

}  // namespace jaia_aie::sim
