#include "replay/writer.hpp"

#include <cerrno>
#include <cmath>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "common/temporary_file.hpp"

namespace jaia_aie {

bool WriteTurns::wait_for(std::int64_t sequence) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return aborted_ || next_ == sequence; });
  return !aborted_;
}

void WriteTurns::done() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++next_;
  }
  changed_.notify_all();
}

void WriteTurns::abort() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    aborted_ = true;
  }
  changed_.notify_all();
}

void TrackText::add(double lon_deg, double lat_deg, std::string_view time_json) {
  if (!std::isfinite(lon_deg) || !std::isfinite(lat_deg)) return;
  coordinates += ",[";
  append_shortest(coordinates, lon_deg);
  coordinates += ',';
  append_shortest(coordinates, lat_deg);
  coordinates += ']';
  times += ',';
  times += time_json;
  ++points;
}

void TrackText::clear() {
  coordinates.clear();
  times.clear();
  points = 0;
}

TrackSpool::TrackSpool() {
  coordinates_ = anonymous_temporary_file("the track");
  times_ = anonymous_temporary_file("the track");
}

TrackSpool::~TrackSpool() {
  for (std::FILE* file : {coordinates_, times_})
    if (file != nullptr) std::fclose(file);
}

void TrackSpool::append(const TrackText& text) {
  if (text.points == 0) return;
  const std::size_t first = points_ == 0 ? 1 : 0;  // the track's first point has no comma
  write(coordinates_, std::string_view(text.coordinates).substr(first));
  write(times_, std::string_view(text.times).substr(first));
  points_ += text.points;
}

void TrackSpool::write(std::FILE* file, std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file) != text.size())
    throw InputError(temporary_write_error("the temporary track file", errno));
}

void TrackSpool::copy(std::FILE* file, std::ostream& out) {
  // fflush first: rewind() would clear the error of a failed buffered write.
  if (std::fflush(file) != 0)
    throw InputError(temporary_write_error("the temporary track file", errno));
  std::rewind(file);
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0)
    out.write(chunk, static_cast<std::streamsize>(got));
  if (std::ferror(file)) throw InputError("cannot read back the temporary track file");
}

namespace {

struct TrackFeature {
  int track;
  const char* name;
  const char* estimator;  ///< the estimator's name in estimates.csv's columns
  const char* layer;
};

// The file order: what a reader should look at first comes first.
constexpr TrackFeature kTrackFeatures[kTrackCount] = {
    {kSmoothTrack, "navigation smoother", "smooth", "navigation"},
    {kNavTrack, "navigation filter", "nav", "navigation"},
    {kTruthTrack, "truth", "true", "truth"},
    {kMeasured, "measured", "meas", "measurement"},
    {kAie, "AIE reconstruction (paper)", "aie", "reconstruction"},
    {kKf, "KF (nominal input) reconstruction (paper)", "kf", "reconstruction"},
    {kAugkf, "augmented KF reconstruction (paper)", "augkf", "reconstruction"}};

}  // namespace

void write_track_geojson(std::array<TrackSpool, kTrackCount>& tracks, std::ostream& out) {
  out << "{\"type\":\"FeatureCollection\",\"features\":[\n";
  bool first = true;
  for (const TrackFeature& feature : kTrackFeatures) {
    TrackSpool& spool = tracks[feature.track];
    if (feature.track == kTruthTrack && spool.points() == 0) continue;  // a log without truth
    out << (first ? "" : ",\n") << "{\"type\":\"Feature\",\"properties\":{\"name\":\""
        << feature.name << "\",\"estimator\":\"" << feature.estimator << "\",\"layer\":\""
        << feature.layer << "\",\"points\":" << spool.points() << ",\"log_time_s\":[";
    first = false;
    spool.copy_times_to(out);
    out << "]},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
    spool.copy_coordinates_to(out);
    out << "]}}";
  }
  out << "\n]}\n";
}

EstimatesWriter::EstimatesWriter(const std::vector<EstimateColumn>& columns, std::ostream& out,
                                 std::array<TrackSpool, kTrackCount>& tracks)
    : non_finite_(columns.size()) {
  const std::string header = estimates_header(columns) + "\n";
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  try {
    for (Formatter& formatter : formatters_) {
      formatter.non_finite.resize(columns.size());
      formatter.thread = std::thread([this, &formatter, &columns, &out, &tracks] {
        try {
          run(formatter, columns, out, tracks);
        } catch (...) {
          fail(std::current_exception());
        }
      });
    }
  } catch (...) {
    stop();  // the first thread, if the second could not start
    throw;
  }
}

EstimatesWriter::~EstimatesWriter() { stop(); }

void EstimatesWriter::fail(std::exception_ptr error) {
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!error_) error_ = std::move(error);
  }
  queue_.abort();
  turns_.abort();
}

// Stops the formatters (a no-op for those that already ended) and joins them.
void EstimatesWriter::stop() {
  bool running = false;
  for (const Formatter& formatter : formatters_) running = running || formatter.thread.joinable();
  if (!running) return;
  queue_.abort();
  turns_.abort();
  for (Formatter& formatter : formatters_)
    if (formatter.thread.joinable()) formatter.thread.join();
}

EstimateRecord& EstimatesWriter::next() {
  if (batch_ != nullptr && batch_->size == batch_->records.size()) push();
  if (batch_ == nullptr) {
    batch_ = queue_.next_empty();
    if (batch_ == nullptr) throw InputError("estimates: the writer stopped");  // see error_
    batch_->size = 0;
  }
  return batch_->records[batch_->size++];
}

void EstimatesWriter::push() {
  batch_->sequence = pushed_++;
  queue_.push_full(batch_);
  batch_ = nullptr;
}

void EstimatesWriter::finish() {
  if (batch_ != nullptr) push();
  queue_.finish();
  for (Formatter& formatter : formatters_) formatter.thread.join();
  if (error_) std::rethrow_exception(error_);
  for (const Formatter& formatter : formatters_) {
    for (std::size_t c = 0; c < non_finite_.size(); ++c) {
      non_finite_[c].nan += formatter.non_finite[c].nan;
      non_finite_[c].inf += formatter.non_finite[c].inf;
    }
  }
}

void EstimatesWriter::abort() {
  stop();
  if (error_) std::rethrow_exception(error_);
}

void EstimatesWriter::run(Formatter& formatter, const std::vector<EstimateColumn>& columns,
                          std::ostream& estimates, std::array<TrackSpool, kTrackCount>& tracks) {
  while (EstimateBatch* batch = queue_.next_full()) {
    const std::int64_t sequence = batch->sequence;
    format(*batch, columns, formatter);
    queue_.recycle(batch);
    if (!turns_.wait_for(sequence)) return;
    estimates.write(formatter.rows.data(), static_cast<std::streamsize>(formatter.rows.size()));
    for (int track = 0; track < kTrackCount; ++track) tracks[track].append(formatter.tracks[track]);
    turns_.done();
  }
}

void EstimatesWriter::format(const EstimateBatch& batch, const std::vector<EstimateColumn>& columns,
                             Formatter& formatter) {
  formatter.rows.clear();
  for (TrackText& track : formatter.tracks) track.clear();
  std::string time_json;
  for (std::size_t i = 0; i < batch.size; ++i) {
    const EstimateRecord& record = batch.records[i];
    append_estimates_row(formatter.rows, columns, record, &formatter.non_finite);
    time_json.clear();
    if (std::isfinite(record.log_time_s))
      append_shortest(time_json, record.log_time_s);
    else
      time_json = "null";
    for (int est = 0; est < kEstimatorCount; ++est)
      formatter.tracks[est].add(record.e.lon_deg[est], record.e.lat_deg[est], time_json);
    formatter.tracks[kNavTrack].add(record.nav.nav.lon_deg, record.nav.nav.lat_deg, time_json);
    formatter.tracks[kSmoothTrack].add(record.nav.smooth.lon_deg, record.nav.smooth.lat_deg,
                                       time_json);
    formatter.tracks[kTruthTrack].add(record.e.truth.lon_deg, record.e.truth.lat_deg, time_json);
  }
}

}  // namespace jaia_aie
