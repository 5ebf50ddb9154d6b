#pragma once
// The streaming log reader: a CSV log (native columns, Jaia Data Vision export names, or the
// user's `columns` mapping; log/schema.hpp) resampled onto the uniform grid of config.step_s
// (docs/algorithm.md §2). Memory does not grow with the log's length: only the few grid steps
// still waiting for a bracketing sample are held (log/resampler.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/grid_step.hpp"
#include "log/log_sample.hpp"
#include "log/schema.hpp"

namespace jaia_aie {

struct LogSummary {
  std::string file;                          ///< as named in messages ("<stdin>" for "-")
  std::string format;                        ///< "native", "jdv", "hdf5", "ulog" or "dataflash"
  std::string time_column;                   ///< canonical: "time_s" or "time_us"
  std::int64_t rows = 0;                     ///< data rows read (header and skipped lines excluded)
  std::int64_t bytes = 0;                    ///< bytes read
  std::int64_t fixes = 0;                    ///< rows with a usable fix
  std::int64_t fixes_rejected_gps_mode = 0;  ///< fixes dropped because gps_mode < 2
  std::int64_t headings = 0;                 ///< rows with a heading
  std::int64_t grid_steps = 0;
  std::int64_t steps_without_surge_measurement = 0;
  std::int64_t steps_without_heading_measurement = 0;
  /// Gaps between rows longer than max_gap_s (after the grid started) and the grid steps not
  /// created inside them (log/resampler.hpp).
  std::int64_t gaps = 0, grid_steps_skipped = 0;
  /// canonical name -> the log's column name, for every column used.
  std::map<std::string, std::string> columns_used;
  std::vector<std::string> columns_ignored;  ///< in header order
  std::vector<std::string> warnings;         ///< also printed unless LogReadOptions.warnings off
  /// JDV exports: message -> rows whose every cell of that message repeated the previous row's
  /// (sample-and-hold copies, read as no new sample; log/held_copies.hpp).
  std::map<std::string, std::int64_t> held_copies;
  /// What a non-CSV reader counted (RowSource::counts; NMEA: sentences read, bad ones, ...).
  std::map<std::string, std::int64_t> format_counts;
  /// Fixes dropped because their gps_quality is one the configuration does not use
  /// (navigation.fix_quality; 0, invalid, always).
  std::int64_t fixes_rejected_quality = 0;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;  ///< NaN until a fix was read
  /// The first grid time in the log's own clock, seconds (time_s) or seconds since the epoch
  /// (time_us / 1e6); NaN if the grid never started.
  double first_grid_time_s = 0.0;
  double step_s = 0.0;
  /// The grid steps' dS_meas_m: the configured one, or the log's choice under "auto" (final once
  /// the log is read).
  SurgeMeasurement surge_measurement = SurgeMeasurement::kGpsDifference;
  bool has_sog = false, has_commands = false;
  bool has_truth = false;  ///< any true_* column
  bool has_truth_position = false, has_truth_heading = false;
};

struct LogReadOptions {
  bool warnings = true;   ///< print warnings to stderr (they are in LogSummary.warnings anyway)
  bool progress = false;  ///< rows/s (and percent when the size is known) to stderr
  /// Called once after the header has been understood (columns_used etc. filled), before any
  /// step; may throw to stop early.
  std::function<void(const LogSummary&)> on_header;
  /// Called for each usable raw sample (fix with gps_mode >= 2, heading, sog, cog) and each
  /// change of the rudder or throttle command, in time order, each before the grid step at or after
  /// its time. Before the grid starts only the newest sample of each kind is kept; they are handed
  /// on (oldest first) when it starts.
  std::function<void(const LogSample&)> on_sample;
  /// Asked of each usable fix once the grid has started (its time on the grid's clock), before
  /// anything else uses it; true drops the fix from the grid and from on_sample alike, as if the
  /// log had never had it (evaluate --withhold when the fixes' increments drive the navigation
  /// filter). Fixes before the grid starts are never asked.
  std::function<bool(const FixSample&)> hide_fix;
  /// Called for each row as read, after its range checks: its canonical values by field
  /// (log/schema.hpp; NaN where missing; the time in value[kTimeS] or value[kTimeUs] as
  /// LogSummary::time_column says). `jaia-aie convert` writes them.
  std::function<void(const std::array<double, log::kFieldCount>&)> on_row;
  /// A log without a fix or a heading is not an error (a warning; no grid steps): convert.
  bool allow_no_grid = false;
};

/// Streams the log at `path` ("-" = stdin) onto the grid of config.step_s, calling on_step for
/// each grid step in order. Throws InputError on bad input ("FILE:LINE:COLUMN: what" in the CSV
/// dialect of common/csv.hpp).
LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step);

LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step,
                         const LogReadOptions& options);

}  // namespace jaia_aie
