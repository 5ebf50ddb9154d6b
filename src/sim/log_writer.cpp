#include "sim/log_writer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/number_format.hpp"
#include "sim/sensors.hpp"

namespace jaia_aie::sim {

namespace {

/// Decimals that show every multiple of `quantum` exactly (0.1 → 1, 1e-7 → 7).
int decimals_for(double quantum) {
  return std::max(0, static_cast<int>(std::ceil(-std::log10(quantum) - 1e-9)));
}

/// A quantised value with the quantum's decimals, else the shortest round-trip form.
void append_quantized(std::string& out, double value, double quantum) {
  if (std::isnan(value)) return;  // empty cell
  if (quantum > 0.0) {
    append_fixed(out, value, decimals_for(quantum));
  } else {
    append_shortest(out, value);
  }
}

void append_value(std::string& out, double value) {
  if (!std::isnan(value)) append_shortest(out, value);
}

void append_time(std::string& out, const Scenario& scenario, TimeColumn time_column,
                 double time_s) {
  if (time_column == TimeColumn::kUnixMicroseconds) {
    out += std::to_string(scenario.start_unix_time_us + std::llround(time_s * 1e6));
  } else {
    append_shortest(out, round_to_microsecond(scenario.start_time_s + time_s));
  }
}

// ---- Cell writers ----

/// A value in its shortest round-trip form.
template <double LogRow::*kField>
void shortest(std::string& out, const Scenario&, const LogRow& row) {
  append_value(out, row.*kField);
}

/// A latitude or longitude with the receiver's resolution.
template <double LogRow::*kField>
void gps_degrees(std::string& out, const Scenario& scenario, const LogRow& row) {
  append_quantized(out, row.*kField, scenario.gps.quantization_deg);
}

/// A heading with the compass's resolution.
template <double LogRow::*kField>
void compass_degrees(std::string& out, const Scenario& scenario, const LogRow& row) {
  append_quantized(out, row.*kField, scenario.compass.quantization_deg);
}

void hdop(std::string& out, const Scenario&, const LogRow& row) {
  append_quantized(out, row.hdop, kHdopResolution);
}

void gps_mode(std::string& out, const Scenario&, const LogRow& row) {
  if (row.kind == RowKind::kGps) out += std::to_string(row.gps_mode);
}

void gps_quality(std::string& out, const Scenario&, const LogRow& row) {
  if (row.kind == RowKind::kGps) out += std::to_string(row.gps_quality);
}

void tank_distance(std::string& out, const Scenario&, const LogRow& row) {
  append_quantized(out, row.distance_m, kTankDistanceResolutionM);
}

void tank_speed(std::string& out, const Scenario&, const LogRow& row) {
  append_quantized(out, row.speed_mps, kTankSpeedResolutionMps);
}

/// The identification tests' input: the level that changes, as a fraction.
void throttle_input(std::string& out, const Scenario&, const LogRow& row) {
  append_value(out, row.throttle_pct / 100.0);
}

void rudder_input(std::string& out, const Scenario&, const LogRow& row) {
  append_value(out, row.rudder_pct / 100.0);
}

const std::vector<LogColumn>& native_columns() {
  static const std::vector<LogColumn> columns = {
      {"lat_deg", gps_degrees<&LogRow::lat_deg>},
      {"lon_deg", gps_degrees<&LogRow::lon_deg>},
      {"sog_mps", shortest<&LogRow::sog_mps>},
      {"cog_deg", shortest<&LogRow::cog_deg>},
      {"hdop", hdop},
      {"gps_mode", gps_mode},
      {"heading_deg", compass_degrees<&LogRow::heading_deg>},
      {"throttle_pct", shortest<&LogRow::throttle_pct>},
      {"rudder_pct", shortest<&LogRow::rudder_pct>},
      {"true_lat_deg", shortest<&LogRow::true_lat_deg>},
      {"true_lon_deg", shortest<&LogRow::true_lon_deg>},
      {"true_heading_deg", shortest<&LogRow::true_heading_deg>},
      {"true_speed_mps", shortest<&LogRow::true_speed_mps>},
      {"true_thrust_n", shortest<&LogRow::true_thrust_n>},
      {"true_yaw_torque_nm", shortest<&LogRow::true_yaw_torque_nm>},
  };
  return columns;
}

/// The native log with the GGA quality and the receiver's σ, for gps.fix_quality_changes
/// (the names and meanings of the readers' columns: src/log/schema.hpp).
const std::vector<LogColumn>& native_quality_columns() {
  static const std::vector<LogColumn> columns = [] {
    std::vector<LogColumn> with_quality = native_columns();
    const auto after_mode = std::find_if(
        with_quality.begin(), with_quality.end(),
        [](const LogColumn& column) { return std::string(column.name) == "gps_mode"; });
    with_quality.insert(after_mode + 1,
                        {{"gps_quality", gps_quality}, {"fix_sd_m", shortest<&LogRow::fix_sd_m>}});
    return with_quality;
  }();
  return columns;
}

/// The tank measures speed through the water: its truth is the surge speed.
const std::vector<LogColumn>& tank_step_columns() {
  static const std::vector<LogColumn> columns = {
      {"distance_m", tank_distance},
      {"speed_mps", tank_speed},
      {"input", throttle_input},
      {"throttle_pct", shortest<&LogRow::throttle_pct>},
      {"true_distance_m", shortest<&LogRow::true_distance_m>},
      {"true_speed_mps", shortest<&LogRow::true_surge_mps>},
      {"true_thrust_n", shortest<&LogRow::true_thrust_n>},
  };
  return columns;
}

const std::vector<LogColumn>& yaw_ramp_columns() {
  static const std::vector<LogColumn> columns = {
      {"heading_deg", compass_degrees<&LogRow::heading_deg>},
      {"input", rudder_input},
      {"throttle_pct", shortest<&LogRow::throttle_pct>},
      {"rudder_pct", shortest<&LogRow::rudder_pct>},
      {"true_heading_deg", shortest<&LogRow::true_heading_deg>},
      {"true_speed_mps", shortest<&LogRow::true_speed_mps>},
      {"true_yaw_torque_nm", shortest<&LogRow::true_yaw_torque_nm>},
  };
  return columns;
}

}  // namespace

const std::vector<LogColumn>& log_columns(const Scenario& scenario) {
  switch (scenario.mission) {
    case Mission::kTankStep:
      return tank_step_columns();
    case Mission::kYawRamp:
      return yaw_ramp_columns();
    default:
      return scenario.gps.fix_quality_changes.empty() ? native_columns() : native_quality_columns();
  }
}

std::string csv_header(const Scenario& scenario, TimeColumn time_column) {
  std::string header = time_column == TimeColumn::kUnixMicroseconds ? "time_us" : "time_s";
  for (const LogColumn& column : log_columns(scenario)) {
    header += ',';
    header += column.name;
  }
  return header;
}

void append_csv_row(std::string& line, const Scenario& scenario, TimeColumn time_column,
                    const LogRow& row) {
  append_time(line, scenario, time_column, row.time_s);
  for (const LogColumn& column : log_columns(scenario)) {
    line += ',';
    column.write(line, scenario, row);
  }
  line += '\n';
}

void write_csv(const SimulationResult& result, TimeColumn time_column, std::ostream& out) {
  std::string line = csv_header(result.scenario, time_column) + '\n';
  out << line;
  for (const LogRow& row : result.rows) {
    line.clear();
    append_csv_row(line, result.scenario, time_column, row);
    out << line;
  }
}

void simulate_to_csv(const Scenario& scenario, TimeColumn time_column, std::ostream& out) {
  std::string line = csv_header(scenario, time_column) + '\n';
  out << line;
  simulate(scenario, [&](const LogRow& row) {
    line.clear();
    append_csv_row(line, scenario, time_column, row);
    out << line;
  });
}

}  // namespace jaia_aie::sim
