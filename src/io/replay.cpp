#include "io/replay.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "io/pipeline.hpp"

namespace jaia_aie {

namespace {

constexpr std::size_t kFlushBytes = 1 << 18;

void append_cell(std::string& out, double value) {
  out += ',';
  if (std::isfinite(value)) append_shortest(out, value);  // missing: empty cell, as in the input
}

void append_integer(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_status(std::string& out, Status status) {
  out += ',';
  append_integer(out, static_cast<std::int64_t>(status.bits));
}

/// One track's coordinates, spooled to an anonymous temporary file so that memory does not
/// grow with the log's length.
class TrackSpool {
 public:
  TrackSpool() : file_(std::tmpfile()) {
    if (file_ == nullptr)
      throw InputError(std::string("cannot create a temporary file for the track: ") +
                       std::strerror(errno));
  }
  TrackSpool(const TrackSpool&) = delete;
  TrackSpool& operator=(const TrackSpool&) = delete;
  ~TrackSpool() { std::fclose(file_); }

  void add(double lon_deg, double lat_deg) {
    if (!std::isfinite(lon_deg) || !std::isfinite(lat_deg)) return;
    if (points_ > 0) buffer_ += ',';
    buffer_ += '[';
    append_shortest(buffer_, lon_deg);
    buffer_ += ',';
    append_shortest(buffer_, lat_deg);
    buffer_ += ']';
    ++points_;
    if (buffer_.size() > kFlushBytes) flush();
  }
  std::int64_t points() const { return points_; }

  void copy_to(std::ostream& out) {
    flush();
    std::rewind(file_);
    char chunk[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(chunk, 1, sizeof chunk, file_)) > 0)
      out.write(chunk, static_cast<std::streamsize>(got));
    if (std::ferror(file_)) throw InputError("cannot read back the temporary track file");
  }

 private:
  void flush() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw InputError("cannot write the temporary track file (disk full?)");
    buffer_.clear();
  }
  std::FILE* file_;
  std::string buffer_;
  std::int64_t points_ = 0;
};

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
          {"columns_recognised", recognised},
          {"columns_ignored", log.columns_ignored},
          {"warnings", log.warnings},
          {"origin", {{"lat_deg", log.origin_lat_deg}, {"lon_deg", log.origin_lon_deg}}},
          {"first_grid_time_s", log.first_grid_time_s}};
}

const char* const kTrackNames[kEstimatorCount] = {"measured", "AIE", "KF (nominal input)",
                                                  "augmented KF"};

/// What the writer thread needs of one grid step.
struct Record {
  std::int64_t k = 0;
  double t_s = 0.0;
  StepEstimates e;
  std::array<double, 2 * kMaxThetaSize> theta{};  ///< surge θ then heading θ (--trace)
};

struct Batch {
  std::vector<Record> records = std::vector<Record>(512);
  std::size_t size = 0;
};

/// A bounded single-producer single-consumer hand-over of batches between two threads.
class BatchQueue {
 public:
  BatchQueue() {
    for (auto& batch : batches_) free_.push_back(&batch);
  }
  /// Producer: an empty batch (waits for one); nullptr once aborted.
  Batch* next_empty() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return aborted_ || !free_.empty(); });
    if (aborted_) return nullptr;
    Batch* batch = free_.front();
    free_.pop_front();
    batch->size = 0;
    return batch;
  }
  void push_full(Batch* batch) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      full_.push_back(batch);
    }
    changed_.notify_all();
  }
  /// Consumer: the next full batch; nullptr when finished (all consumed) or aborted.
  Batch* next_full() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return aborted_ || finished_ || !full_.empty(); });
    if (aborted_ || full_.empty()) return nullptr;
    Batch* batch = full_.front();
    full_.pop_front();
    return batch;
  }
  void recycle(Batch* batch) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(batch);
    }
    changed_.notify_all();
  }
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    changed_.notify_all();
  }
  void abort() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      aborted_ = true;
    }
    changed_.notify_all();
  }

 private:
  std::array<Batch, 4> batches_;
  std::deque<Batch*> free_, full_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool finished_ = false, aborted_ = false;
};

void format_row(std::string& out, const Record& record, bool trace, int theta_surge,
                int theta_heading) {
  const StepEstimates& e = record.e;
  append_integer(out, record.k);
  append_cell(out, record.t_s);
  append_cell(out, e.surge.increment[kMeasured]);
  append_cell(out, e.surge.increment[kAie]);
  append_cell(out, e.surge.increment[kKf]);
  append_cell(out, e.surge.input_aie);
  append_cell(out, e.heading.increment[kMeasured]);
  append_cell(out, e.heading.increment[kAie]);
  append_cell(out, e.heading.increment[kKf]);
  append_cell(out, e.heading.input_aie);
  append_cell(out, e.heading_deg[kMeasured]);
  append_cell(out, e.heading_deg[kAie]);
  append_cell(out, e.heading_deg[kKf]);
  append_cell(out, e.north_m[kMeasured]);
  append_cell(out, e.east_m[kMeasured]);
  append_cell(out, e.north_m[kAie]);
  append_cell(out, e.east_m[kAie]);
  append_cell(out, e.north_m[kKf]);
  append_cell(out, e.east_m[kKf]);
  append_cell(out, e.lat_deg[kAie]);
  append_cell(out, e.lon_deg[kAie]);
  append_cell(out, e.lat_deg[kKf]);
  append_cell(out, e.lon_deg[kKf]);
  append_status(out, e.surge.status_aie);
  append_status(out, e.heading.status_aie);
  append_cell(out, e.surge.increment[kAugKf]);
  append_cell(out, e.surge.input_augkf);
  append_cell(out, e.heading.increment[kAugKf]);
  append_cell(out, e.heading.input_augkf);
  append_cell(out, e.heading_deg[kAugKf]);
  append_cell(out, e.north_m[kAugKf]);
  append_cell(out, e.east_m[kAugKf]);
  append_cell(out, e.lat_deg[kAugKf]);
  append_cell(out, e.lon_deg[kAugKf]);
  append_status(out, e.surge.status_kf);
  append_status(out, e.heading.status_kf);
  append_status(out, e.surge.status_augkf);
  append_status(out, e.heading.status_augkf);
  append_cell(out, e.lat_deg[kMeasured]);
  append_cell(out, e.lon_deg[kMeasured]);
  if (trace) {
    append_cell(out, e.surge.innovation_aie);
    append_cell(out, e.heading.innovation_aie);
    for (int i = 0; i < theta_surge + theta_heading; ++i) append_cell(out, record.theta[i]);
  }
  out += '\n';
}

}  // namespace

std::string default_output_dir(const std::string& log_path) {
  const std::string stem =
      log_path == "-" ? std::string("stdin") : std::filesystem::path(log_path).stem().string();
  return (std::filesystem::path(".") / "jaia-aie-out" / (stem.empty() ? "log" : stem)).string();
}

std::string estimates_header(const Config& config, bool trace) {
  std::string header =
      "k,t_s,dS_meas_m,dS_aie_m,dS_kf_m,u_surge_aie,dtheta_meas_rad,dtheta_aie_rad,dtheta_kf_rad,"
      "u_heading_aie,heading_meas_deg,heading_aie_deg,heading_kf_deg,north_meas_m,east_meas_m,"
      "north_aie_m,east_aie_m,north_kf_m,east_kf_m,lat_aie_deg,lon_aie_deg,lat_kf_deg,lon_kf_deg,"
      "status_surge,status_heading,dS_augkf_m,u_surge_augkf,dtheta_augkf_rad,u_heading_augkf,"
      "heading_augkf_deg,north_augkf_m,east_augkf_m,lat_augkf_deg,lon_augkf_deg,status_surge_kf,"
      "status_heading_kf,status_surge_augkf,status_heading_augkf,lat_meas_deg,lon_meas_deg";
  if (trace) {
    header += ",z_surge,z_heading";
    for (const auto& [name, channel] :
         {std::pair<const char*, const ChannelConfig*>{"surge", &config.surge},
          std::pair<const char*, const ChannelConfig*>{"heading", &config.heading}}) {
      for (int i = 0; i < 2 * channel->aie.ne + 1; ++i)
        header += std::string(",theta_") + name + "_" + std::to_string(i);
    }
  }
  return header;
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

  std::unique_ptr<AtomicOutputFile> estimates_file;
  std::ostream* estimates = options.estimates_stream;
  if (estimates == nullptr) {
    estimates_file = std::make_unique<AtomicOutputFile>((dir / "estimates.csv").string());
    estimates = &estimates_file->stream();
  }
  std::array<TrackSpool, kEstimatorCount> tracks;

  ReplayPipeline pipeline(config, config.surge.measurement, true);
  const int theta_surge = pipeline.theta_size(Channel::kSurge);
  const int theta_heading = pipeline.theta_size(Channel::kHeading);

  // Formatting the numbers costs as much as reading and filtering them, so it runs on a second
  // thread: the reader's thread fills batches of records, the writer formats and writes them.
  // A fixed number of batches circulates, so memory stays bounded whatever the log's length.
  BatchQueue queue;
  std::string header = estimates_header(config, options.trace);
  header += '\n';
  std::exception_ptr writer_error;
  std::thread writer([&] {
    try {
      std::string out = header;
      out.reserve(kFlushBytes + 8192);
      while (Batch* batch = queue.next_full()) {
        for (std::size_t i = 0; i < batch->size; ++i) {
          const Record& record = batch->records[i];
          format_row(out, record, options.trace, theta_surge, theta_heading);
          for (int est = 0; est < kEstimatorCount; ++est)
            tracks[est].add(record.e.lon_deg[est], record.e.lat_deg[est]);
          if (out.size() > kFlushBytes) {
            estimates->write(out.data(), static_cast<std::streamsize>(out.size()));
            out.clear();
          }
        }
        queue.recycle(batch);
      }
      estimates->write(out.data(), static_cast<std::streamsize>(out.size()));
    } catch (...) {
      writer_error = std::current_exception();
      queue.abort();
    }
  });
  // Joins the writer on every path out of this scope (an exception from the reader included).
  struct Joiner {
    std::thread& thread;
    BatchQueue& queue;
    ~Joiner() {
      if (thread.joinable()) {
        queue.abort();
        thread.join();
      }
    }
  } joiner{writer, queue};

  Batch* batch = nullptr;
  auto on_step = [&](const GridStep& g) {
    const StepEstimates& e = pipeline.step(g);
    if (batch == nullptr) {
      batch = queue.next_empty();
      if (batch == nullptr) throw InputError("estimates: the writer stopped");  // see writer_error
    }
    Record& record = batch->records[batch->size++];
    record.k = g.k;
    record.t_s = g.t_s;
    record.e = e;
    if (options.trace) {
      const auto& surge_theta = pipeline.aie(Channel::kSurge).coefficients();
      const auto& heading_theta = pipeline.aie(Channel::kHeading).coefficients();
      for (int i = 0; i < theta_surge; ++i) record.theta[i] = surge_theta(i);
      for (int i = 0; i < theta_heading; ++i) record.theta[theta_surge + i] = heading_theta(i);
    }
    if (batch->size == batch->records.size()) {
      queue.push_full(batch);
      batch = nullptr;
    }
  };

  LogReadOptions read_options;
  read_options.warnings = options.warnings;
  read_options.progress = options.progress;
  LogSummary log;
  try {
    log = read_log_grid(options.log_path, config, on_step, read_options);
  } catch (...) {
    queue.abort();
    writer.join();
    if (writer_error) std::rethrow_exception(writer_error);
    throw;
  }
  if (batch != nullptr) queue.push_full(batch);
  queue.finish();
  writer.join();
  if (writer_error) std::rethrow_exception(writer_error);
  if (!*estimates) throw InputError("estimates: write failed (disk full or closed pipe?)");
  if (options.estimates_stream != nullptr) {
    options.estimates_stream->flush();
    if (!*options.estimates_stream) throw InputError("estimates: write to standard output failed");
  }

  // track.geojson
  AtomicOutputFile track_file((dir / "track.geojson").string());
  std::ostream& track = track_file.stream();
  track << "{\"type\":\"FeatureCollection\",\"features\":[\n";
  for (int est = 0; est < kEstimatorCount; ++est) {
    track << (est > 0 ? ",\n" : "") << "{\"type\":\"Feature\",\"properties\":{\"name\":\""
          << kTrackNames[est] << "\",\"estimator\":\"" << estimator_name(est)
          << "\",\"points\":" << tracks[est].points()
          << "},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
    tracks[est].copy_to(track);
    track << "]}}";
  }
  track << "\n]}\n";

  nlohmann::json& summary = result.summary;
  summary["config"] = to_json(config);
  summary["models"] = models_json(config);
  summary["input"] = input_json(log);
  summary["surge_measurement"] = surge_measurement_name(config.surge.measurement);
  summary["grid"] = {
      {"steps", log.grid_steps},
      {"step_s", config.step_s},
      {"duration_s",
       log.grid_steps > 0 ? static_cast<double>(log.grid_steps - 1) * config.step_s : 0.0}};
  summary["steps_without_measurement"] = {{"surge", log.steps_without_surge_measurement},
                                          {"heading", log.steps_without_heading_measurement}};
  summary["status_counts"] = pipeline.status_counts_json();
  summary["innovation_rms"] = pipeline.innovation_rms_json();
  if (log.has_truth) summary["truth"] = pipeline.truth().to_json();
  summary["outputs"] = {
      {"estimates", options.estimates_stream != nullptr ? std::string("<stdout>")
                                                        : (dir / "estimates.csv").string()},
      {"track", (dir / "track.geojson").string()},
      {"summary", (dir / "summary.json").string()}};

  // Commit in an order where summary.json, written last, marks a finished run.
  if (estimates_file) estimates_file->commit();
  track_file.commit();
  write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  return result;
}

EvaluateResult run_evaluate(const Config& config, const EvaluateOptions& options) {
  Config read_config = config;
  // Comparing needs the speed over ground; reading as "sog" makes its absence a clear error.
  if (options.compare_measurements) read_config.surge.measurement = SurgeMeasurement::kSog;
  std::vector<std::unique_ptr<ReplayPipeline>> pipelines;
  if (options.compare_measurements) {
    pipelines.push_back(
        std::make_unique<ReplayPipeline>(config, SurgeMeasurement::kGpsDifference, false));
    pipelines.push_back(std::make_unique<ReplayPipeline>(config, SurgeMeasurement::kSog, false));
  } else {
    pipelines.push_back(std::make_unique<ReplayPipeline>(config, config.surge.measurement, false));
  }
  LogReadOptions read_options;
  read_options.warnings = options.warnings;
  read_options.progress = options.progress;
  read_options.on_header = [](const LogSummary& log) {
    if (!log.has_truth)
      throw InputError(log.file +
                       ": no ground-truth columns (true_lat_deg, true_lon_deg, true_heading_deg, "
                       "true_speed_mps, true_thrust_n, true_yaw_torque_nm): evaluate needs a log "
                       "written by a simulator");
  };
  read_log_grid(
      options.log_path, read_config,
      [&](const GridStep& g) {
        for (auto& pipeline : pipelines) pipeline->step(g);
      },
      read_options);
  EvaluateResult result;
  if (options.compare_measurements) {
    result.json = nlohmann::json::object();
    for (auto& pipeline : pipelines) {
      const char* name = surge_measurement_name(pipeline->truth().surge_measurement);
      result.json[name] = pipeline->truth().to_json();
      result.table += pipeline->truth().table() + "\n";
    }
  } else {
    result.json = pipelines.front()->truth().to_json();
    result.table = pipelines.front()->truth().table();
  }
  return result;
}

}  // namespace jaia_aie
