#pragma once
// The simulated log as CSV: one column table per format drives both the header and every row.
// Field missions write the native log; tank_step and yaw_ramp write the reduced formats of the
// identification tests (see data/README.md).
#include <ostream>
#include <string>
#include <vector>

#include "sim/log_row.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace jaia_aie::sim {

enum class TimeColumn { kSeconds, kUnixMicroseconds };

/// One column after the time: its header name and how it writes a row's cell (empty = missing).
struct LogColumn {
  using CellWriter = void (*)(std::string& out, const Scenario& scenario, const LogRow& row);
  const char* name;
  CellWriter write;
};

/// The columns after the time column, in order, of the log written for `scenario` (its mission;
/// gps_quality and fix_sd_m only with gps.fix_quality_changes).
const std::vector<LogColumn>& log_columns(const Scenario& scenario);

/// Header of the CSV written for `scenario` (no newline).
std::string csv_header(const Scenario& scenario, TimeColumn time_column);

/// Appends one CSV line (with its newline) for `row`.
void append_csv_row(std::string& line, const Scenario& scenario, TimeColumn time_column,
                    const LogRow& row);

/// Writes the header and the rows as CSV.
void write_csv(const SimulationResult& result, TimeColumn time_column, std::ostream& out);

/// Runs the scenario and streams the CSV (write_csv's format) to `out`.
void simulate_to_csv(const Scenario& scenario, TimeColumn time_column, std::ostream& out);

}  // namespace jaia_aie::sim
