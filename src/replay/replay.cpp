#include "replay/replay.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <ostream>

#include "common/atomic_file.hpp"
#include "common/checksum.hpp"
#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "replay/estimate_columns.hpp"
#include "replay/forward_pass.hpp"
#include "replay/navigation_track.hpp"
#include "replay/results_order.hpp"
#include "replay/writer.hpp"

namespace jaia_aie {

namespace {

/// {"<message>": rows held, ...}: sample-and-hold copies in a JDV export (empty otherwise).
nlohmann::json held_copies_json(const LogSummary& log) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [message, count] : log.held_copies) out[message] = count;
  return out;
}

nlohmann::json input_json(const LogSummary& log) {
  nlohmann::json recognised = nlohmann::json::object();
  for (const auto& [canonical, name] : log.columns_used) recognised[canonical] = name;
  return {{"file", log.file},
          {"format", log.format},
          {"time_column", log.time_column},
          {"rows", log.rows},
          {"bytes", log.bytes},
          {"fixes", log.fixes},
          {"fixes_rejected_gps_mode", log.fixes_rejected_gps_mode},
          {"headings", log.headings},
          {"fixes_rejected_quality", log.fixes_rejected_quality},
          {"held_copies", held_copies_json(log)},
          {"format_counts", log.format_counts},
          {"columns_recognised", recognised},
          {"columns_ignored", log.columns_ignored},
          {"warnings", log.warnings},
          {"origin", {{"lat_deg", log.origin_lat_deg}, {"lon_deg", log.origin_lon_deg}}},
          {"first_grid_time_s", log.first_grid_time_s},
          {"gaps", log.gaps},
          {"grid_steps_skipped", log.grid_steps_skipped}};
}

/// {"aie": {"surge": {"no_measurement": n, ...}, "heading": {...}}, "kf": ..., "augkf": ...}
nlohmann::json status_counts_json(const ReplayPipeline& pipeline) {
  nlohmann::json out;
  for (int filter = kFirstFilter; filter < kEstimatorCount; ++filter) {
    for (const Channel channel : {Channel::kSurge, Channel::kHeading}) {
      nlohmann::json counts = nlohmann::json::object();
      for (std::size_t b = 0; b < kStatusBitNames.size(); ++b)
        counts[kStatusBitNames[b].second] = pipeline.status_count(channel, filter, b);
      out[estimator_name(filter)][channel_name(channel)] = counts;
    }
  }
  return out;
}

/// {"aie": {"surge": rms, "heading": rms}, ...}, over steps with a measurement.
nlohmann::json innovation_rms_json(const ReplayPipeline& pipeline) {
  nlohmann::json out;
  for (int filter = kFirstFilter; filter < kEstimatorCount; ++filter)
    out[estimator_name(filter)] = {
        {"surge", number_or_null(pipeline.innovation_rms(Channel::kSurge, filter))},
        {"heading", number_or_null(pipeline.innovation_rms(Channel::kHeading, filter))}};
  return out;
}

/// [{"name", "unit", "meaning"}, ...] in file order: estimates.csv describes itself.
nlohmann::json columns_json(const std::vector<EstimateColumn>& columns) {
  nlohmann::json out = nlohmann::json::array();
  for (const EstimateColumn& column : columns)
    out.push_back({{"name", column.name}, {"unit", column.unit}, {"meaning", column.meaning}});
  return out;
}

nlohmann::json summary_json(const Config& config, const LogSummary& log,
                            const ReplayPipeline& pipeline, const NavigationTrack& navigation,
                            const std::vector<EstimateColumn>& columns) {
  nlohmann::json summary;
  summary["estimates_columns"] = columns_json(columns);
  summary["config"] = to_json(config);
  summary["config_files"] = config.files;
  summary["models"] = models_json(config);
  summary["input"] = input_json(log);
  // The one the filters took: with "auto", the log's choice (config.surge.measurement says "auto").
  summary["surge_measurement"] = surge_measurement_name(pipeline.surge_measurement());
  summary["grid"] = {
      {"steps", log.grid_steps},
      {"step_s", config.step_s},
      {"duration_s",
       log.grid_steps > 0 ? static_cast<double>(log.grid_steps - 1) * config.step_s : 0.0}};
  summary["steps_without_measurement"] = {{"surge", log.steps_without_surge_measurement},
                                          {"heading", log.steps_without_heading_measurement}};
  summary["status_counts"] = status_counts_json(pipeline);
  summary["innovation_rms"] = innovation_rms_json(pipeline);
  summary["navigation"] = navigation.summary_json();
  if (log.has_truth) {
    summary["truth"] = pipeline.truth().to_json();
    navigation.evaluation().add_to(summary["truth"]);
  }
  return summary;
}

/// One grid step's record for the column table: the step, its estimates and (trace) θ.
void fill_record(EstimateRecord& record, const GridStep& g, const StepEstimates& e,
                 const ReplayPipeline& pipeline, bool trace) {
  record.k = g.k;
  record.t_s = g.t_s;
  record.log_time_s = g.log_time_s;
  record.e = e;
  if (!trace) return;
  const int theta_surge = pipeline.theta_size(Channel::kSurge);
  const int theta_heading = pipeline.theta_size(Channel::kHeading);
  const auto& surge_theta = pipeline.aie(Channel::kSurge).coefficients();
  const auto& heading_theta = pipeline.aie(Channel::kHeading).coefficients();
  for (int i = 0; i < theta_surge; ++i) record.theta[i] = surge_theta(i);
  for (int i = 0; i < theta_heading; ++i) record.theta[theta_surge + i] = heading_theta(i);
}

/// What replay warns of after the run: the pass's (ForwardPass::warnings), then `more`.
/// Printed unless `print` is false, and kept in the summary's `warnings` (the report lists them
/// with the reader's input.warnings): a doubtful result is never passed on quietly, -q or not.
void conclude_warnings(ReplayResult& result, const ForwardPass& pass, std::vector<std::string> more,
                       bool print) {
  result.fault_warnings = pass.warnings();
  for (std::string& warning : more) result.fault_warnings.push_back(std::move(warning));
  if (print) print_warnings(result.fault_warnings);
  result.summary["warnings"] = result.fault_warnings;
}

/// Replay's view of the forward pass: each grid step's record waits in a spill until the
/// smoother has run (it needs the whole forward pass); then each finished record, its
/// navigation estimates added, goes to `emit`, in grid order.
template <class Emit>
class ReplayRecords : public ForwardPassObserver {
 public:
  ReplayRecords(bool trace, Emit& emit) : trace_(trace), emit_(emit) {}

  void on_step(std::size_t /*lane*/, const GridStep& g, const StepEstimates& e,
               const ReplayPipeline& pipeline) override {
    EstimateRecord record;  // its navigation estimates come after the smoother
    fill_record(record, g, e, pipeline, trace_);
    rows_.push_back(record);
  }
  void on_smoothed(std::size_t /*lane*/, std::int64_t k, const NavigationEstimates& nav) override {
    EstimateRecord record = rows_[k];
    record.nav = nav;
    emit_(record);
  }

 private:
  bool trace_;
  Emit& emit_;
  SpillArray<EstimateRecord> rows_;
};

ForwardPassOptions replay_pass_options(bool warnings, bool progress, bool every_sample) {
  ForwardPassOptions options;
  options.warnings = warnings;
  options.progress = progress;
  options.every_sample = every_sample;
  return options;
}

std::vector<EstimateColumn> replay_columns(const ForwardPass& pass, bool trace) {
  return estimate_columns(trace, pass.pipeline().theta_size(Channel::kSurge),
                          pass.pipeline().theta_size(Channel::kHeading));
}

/// The forward pass over `log_path`, each finished record to `emit`, in grid order.
template <class Emit>
void run_records(ForwardPass& pass, const std::string& log_path, bool trace, Emit&& emit) {
  ReplayRecords<Emit> records(trace, emit);
  pass.run(log_path, records);
}

nlohmann::json pass_summary(const Config& config, const ForwardPass& pass, bool trace) {
  return summary_json(config, pass.log(), pass.pipeline(), pass.navigation(),
                      replay_columns(pass, trace));
}

/// {"column": {"nan": n, "inf": m}} for the columns with any cell left empty.
nlohmann::json non_finite_json(const std::vector<EstimateColumn>& columns,
                               const std::vector<NonFiniteCount>& counts) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t c = 0; c < columns.size() && c < counts.size(); ++c)
    if (counts[c].nan > 0 || counts[c].inf > 0)
      out[columns[c].name] = {{"nan", counts[c].nan}, {"inf", counts[c].inf}};
  return out;
}

/// "estimates.csv: 3 infinite value(s) in dS_aie_m, ..." : an overflow is never a value.
std::vector<std::string> infinite_warnings(const std::vector<EstimateColumn>& columns,
                                           const std::vector<NonFiniteCount>& counts) {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < columns.size() && c < counts.size(); ++c)
    if (counts[c].inf > 0)
      out.push_back("estimates.csv: " + std::to_string(counts[c].inf) + " infinite value(s) in " +
                    columns[c].name + " written as empty cells");
  return out;
}

/// Text gathered before each write of navigation_samples.csv (as estimates.csv's writer).
constexpr std::size_t kSamplesFlushBytes = std::size_t{1} << 18;

/// navigation_samples.csv's rows, after the smoother, in the column table's format (empty cells
/// for non-finite values); returns summary.json's "navigation_samples".
nlohmann::json write_navigation_samples(NavigationTrack& navigation, double first_grid_time_s,
                                        AtomicOutputFile& file) {
  const std::vector<EstimateColumn> columns = navigation_sample_columns();
  std::vector<NonFiniteCount> counts(columns.size());
  std::string out = estimates_header(columns) + "\n";
  EstimateRecord record;
  for (std::int64_t i = 0; i < navigation.sample_rows(); ++i) {
    const NavigationSampleRow row = navigation.sample_row(i);
    record.t_s = row.t_s;
    record.log_time_s = first_grid_time_s + row.t_s;  // as GridStep::log_time_s
    record.nav.nav = row.nav;
    record.nav.smooth = row.smooth;
    record.updates = &row.updates;
    append_estimates_row(out, columns, record, &counts);
    if (out.size() > kSamplesFlushBytes) {
      file.stream().write(out.data(), static_cast<std::streamsize>(out.size()));
      out.clear();
    }
  }
  file.stream().write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!file.stream()) file.throw_write_failure();
  return {{"rows", navigation.sample_rows()},
          {"columns", columns_json(columns)},
          {"non_finite_cells", non_finite_json(columns, counts)}};
}

nlohmann::json file_json(const std::string& name, const AtomicOutputFile& file) {
  return {{"name", name}, {"bytes", file.bytes()}, {"xxh3_64", checksum_hex(file.xxh3_64())}};
}

/// Commits the file set so that a reader can tell a complete set from a mixed one
/// (docs/outputs.md): the old summary.json goes first, each file is synced and renamed, and the
/// new summary.json, written last, records the name, size and checksum of each sibling.
/// With --stdout, an estimates.csv left by an earlier run is removed: it is not of this set.
/// Likewise navigation_samples.csv (--every-sample), removed when not of this set.
void commit_file_set(const std::filesystem::path& dir, AtomicOutputFile* estimates,
                     AtomicOutputFile& track, AtomicOutputFile* samples, nlohmann::json& summary) {
  std::remove((dir / "summary.json").string().c_str());
  nlohmann::json files = nlohmann::json::array();
  if (estimates != nullptr) {
    estimates->commit();
    files.push_back(file_json("estimates.csv", *estimates));
  } else {
    std::remove((dir / "estimates.csv").string().c_str());
  }
  track.commit();
  files.push_back(file_json("track.geojson", track));
  if (samples != nullptr) {
    samples->commit();
    files.push_back(file_json("navigation_samples.csv", *samples));
  } else {
    std::remove((dir / "navigation_samples.csv").string().c_str());
  }
  summary["files"] = files;
  write_file_atomically((dir / "summary.json").string(), results_json_text(summary) + "\n");
}

}  // namespace

std::string default_output_dir(const std::string& log_path) {
  const std::string stem =
      log_path == "-" ? std::string("stdin") : std::filesystem::path(log_path).stem().string();
  return (std::filesystem::path(".") / "jaia-aie-out" / (stem.empty() ? "log" : stem)).string();
}

std::vector<EstimateColumn> replay_estimate_columns(const Config& config, bool trace) {
  return estimate_columns(trace, 2 * config.surge.aie.ne + 1, 2 * config.heading.aie.ne + 1);
}

std::string estimates_header(const Config& config, bool trace) {
  return estimates_header(replay_estimate_columns(config, trace));
}

ReplayResult run_replay(const Config& config, const ReplayOptions& options) {
  ReplayResult result;
  result.output_dir =
      options.output_dir.empty() ? default_output_dir(options.log_path) : options.output_dir;
  std::error_code error;
  std::filesystem::create_directories(result.output_dir, error);
  if (error)
    throw InputError(result.output_dir +
                     ": cannot create the output directory: " + error.message());
  const std::filesystem::path dir(result.output_dir);
  // Refuse a symlink, pipe or device among the outputs before any work (common/atomic_file.hpp).
  for (const char* name :
       {"estimates.csv", "track.geojson", "summary.json", "navigation_samples.csv"})
    require_regular_file_or_absent((dir / name).string());

  std::unique_ptr<AtomicOutputFile> estimates_file;
  std::ostream* estimates = options.estimates_stream;
  if (estimates == nullptr) {
    estimates_file = std::make_unique<AtomicOutputFile>((dir / "estimates.csv").string());
    estimates = &estimates_file->stream();
  }
  std::array<TrackSpool, kTrackCount> tracks;

  ForwardPass pass(config,
                   replay_pass_options(options.warnings, options.progress, options.every_sample));
  const std::vector<EstimateColumn> columns = replay_columns(pass, options.trace);
  EstimatesWriter writer(columns, *estimates, tracks);
  try {
    run_records(pass, options.log_path, options.trace,
                [&writer](const EstimateRecord& record) { writer.next() = record; });
  } catch (...) {
    writer.abort();  // rethrows the writer's error if it failed first
    throw;
  }
  writer.finish();
  if (!*estimates && estimates_file) estimates_file->throw_write_failure();
  if (!*estimates)
    throw InputError(
        std::string(options.estimates_stream != nullptr ? "standard output" : "estimates.csv") +
        ": write failed (disk full or closed pipe?)");
  if (options.estimates_stream != nullptr) {
    options.estimates_stream->flush();
    if (!*options.estimates_stream) throw InputError("estimates: write to standard output failed");
  }

  AtomicOutputFile track_file((dir / "track.geojson").string());
  write_track_geojson(tracks, track_file.stream());
  result.summary = pass_summary(config, pass, options.trace);
  std::unique_ptr<AtomicOutputFile> samples_file;
  if (options.every_sample) {
    samples_file = std::make_unique<AtomicOutputFile>((dir / "navigation_samples.csv").string());
    result.summary["navigation_samples"] =
        write_navigation_samples(pass.navigation(), pass.log().first_grid_time_s, *samples_file);
  }
  result.summary["outputs"] = {
      {"estimates", options.estimates_stream != nullptr ? std::string("<stdout>")
                                                        : (dir / "estimates.csv").string()},
      {"track", (dir / "track.geojson").string()},
      {"summary", (dir / "summary.json").string()}};
  if (options.every_sample)
    result.summary["outputs"]["navigation_samples"] = (dir / "navigation_samples.csv").string();
  result.summary["non_finite_cells"] = non_finite_json(columns, writer.non_finite_counts());
  conclude_warnings(result, pass, infinite_warnings(columns, writer.non_finite_counts()),
                    options.warnings);

  commit_file_set(dir, estimates_file.get(), track_file, samples_file.get(), result.summary);
  return result;
}

ReplayResult run_replay_records(const Config& config, const ReplayRecordsOptions& options,
                                const std::function<void(const EstimateRecord&)>& on_record) {
  ForwardPass pass(config, replay_pass_options(options.warnings, false, false));
  run_records(pass, options.log_path, options.trace, on_record);
  ReplayResult result;
  result.summary = pass_summary(config, pass, options.trace);
  conclude_warnings(result, pass, {}, options.warnings);
  return result;
}

}  // namespace jaia_aie
