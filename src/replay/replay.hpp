#pragma once
// `jaia-aie replay` and `jaia-aie evaluate`, end to end: read a log onto the grid, run every
// estimator, write estimates.csv, summary.json and track.geojson (replay) or compare with the
// ground truth (evaluate). The commands in apps/ only parse flags and call these.
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/log_reader.hpp"
#include "replay/estimate_columns.hpp"

namespace jaia_aie {

struct ReplayOptions {
  std::string log_path;    ///< "-" = standard input
  std::string output_dir;  ///< empty: default_output_dir(log_path)
  bool trace = false;      ///< add z and θ columns to estimates.csv
  /// Non-null: estimates.csv goes here instead of into output_dir (summary.json and
  /// track.geojson still go to output_dir).
  std::ostream* estimates_stream = nullptr;
  bool warnings = true;
  bool progress = false;
  /// Also write navigation_samples.csv: the navigation filter's forward and exact RTS estimates
  /// at every filter time (replay/navigation_samples.hpp). Without it a stale one is removed.
  bool every_sample = false;
};

struct ReplayResult {
  std::string output_dir;
  nlohmann::json summary;  ///< what summary.json holds
  /// One line per status fault bit that fired in a filter, with its count (also printed to
  /// stderr unless ReplayOptions.warnings is off).
  std::vector<std::string> fault_warnings;
};

/// "./jaia-aie-out/<log file name without extension>" ("stdin" for "-").
std::string default_output_dir(const std::string& log_path);

/// estimates.csv's columns under `config` (with trace, θ's: 2 aie.ne + 1 per channel), the
/// table replay writes and the Python package's replay fills; replay/estimate_columns.hpp.
std::vector<EstimateColumn> replay_estimate_columns(const Config& config, bool trace);

/// The header of estimates.csv (without the trailing newline): replay_estimate_columns'.
std::string estimates_header(const Config& config, bool trace);

/// Runs the replay and writes its files; throws InputError on bad input. No output file
/// appears unless the whole run succeeded (summary.json is written last).
ReplayResult run_replay(const Config& config, const ReplayOptions& options);

/// A replay without files (the Python package): every grid step's record goes to on_record,
/// on the calling thread; columns as estimate_columns(trace, 2 ne + 1, 2 ne + 1).
struct ReplayRecordsOptions {
  std::string log_path;  ///< "-" = standard input
  bool trace = false;
  bool warnings = true;
};

/// Returns what summary.json would hold, without "outputs" (output_dir stays empty).
ReplayResult run_replay_records(const Config& config, const ReplayRecordsOptions& options,
                                const std::function<void(const EstimateRecord&)>& on_record);

/// Replays in memory (no files) and compares with the log's truth columns (InputError if it
/// has none); replay/evaluate.cpp.
struct EvaluateOptions {
  std::string log_path;
  bool compare_measurements = false;  ///< evaluate gps_difference and sog in one pass
  bool warnings = true;
  bool progress = false;
};

struct EvaluateResult {
  /// TruthEvaluation::to_json(), or {"gps_difference": {...}, "sog": {...}} when comparing.
  nlohmann::json json;
  std::string table;  ///< the same, human-readable
  /// Each lane's ForwardPass::warnings (named by its surge measurement when comparing), printed
  /// on stderr with EvaluateOptions::warnings; each lane's json has its own under "warnings".
  std::vector<std::string> warnings;
};

EvaluateResult run_evaluate(const Config& config, const EvaluateOptions& options);

}  // namespace jaia_aie
