#pragma once
// The replay's writer side: formatting the numbers costs as much as reading and filtering them,
// so it runs on two threads of its own. The reader's thread fills batches of records; each
// formatting thread takes the next full batch, formats it into its own text (estimates rows and
// each track's points) and then, in batch order, writes that text, so the outputs are those of
// a single formatter. A fixed number of batches and texts circulates, so memory stays bounded
// whatever the log's length. The tracks for track.geojson are spooled to temporary files.
#include <array>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/hand_off.hpp"
#include "replay/estimate_columns.hpp"

namespace jaia_aie {

/// The tracks spooled for track.geojson: one per estimator (indexed as they are), then the
/// navigation filter, its smoother and the log's truth. write_track_geojson orders them for the
/// reader: the navigation layer first, the increment filters' reconstructions last.
inline constexpr int kNavTrack = kEstimatorCount, kSmoothTrack = kEstimatorCount + 1;
inline constexpr int kTruthTrack = kEstimatorCount + 2;
inline constexpr int kTrackCount = kEstimatorCount + 3;

struct EstimateBatch {
  std::vector<EstimateRecord> records = std::vector<EstimateRecord>(512);
  std::size_t size = 0;
  std::int64_t sequence = 0;  ///< its place in the output (set by EstimatesWriter::next)
};

/// Lets threads that finished formatting their batches out of order write them in order.
class WriteTurns {
 public:
  /// Waits until batch `sequence` is the next to write; false once aborted.
  bool wait_for(std::int64_t sequence);
  /// The batch whose turn it was is written: the next one's turn.
  void done();
  void abort();

 private:
  std::int64_t next_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool aborted_ = false;
};

/// A run of one track's points, formatted: each point and each time preceded by a comma.
struct TrackText {
  std::string coordinates, times;
  std::int64_t points = 0;
  /// A point at a time already formatted as a JSON number (or null); skipped when the position
  /// is missing. (The tracks share each step's time: it is formatted once.)
  void add(double lon_deg, double lat_deg, std::string_view time_json);
  void clear();
};

/// One track's points and their times, spooled to anonymous temporary files so that memory does
/// not grow with the log's length.
class TrackSpool {
 public:
  TrackSpool();
  TrackSpool(const TrackSpool&) = delete;
  TrackSpool& operator=(const TrackSpool&) = delete;
  ~TrackSpool();

  /// Appends the next run of points (the first comma of the track is dropped).
  void append(const TrackText& text);
  std::int64_t points() const { return points_; }
  /// "[lon,lat],[lon,lat],..." (no brackets around the list).
  void copy_coordinates_to(std::ostream& out) { copy(coordinates_, out); }
  /// "t,t,..." aligned with the coordinates.
  void copy_times_to(std::ostream& out) { copy(times_, out); }

 private:
  static void write(std::FILE* file, std::string_view text);
  static void copy(std::FILE* file, std::ostream& out);
  std::FILE* coordinates_ = nullptr;
  std::FILE* times_ = nullptr;
  std::int64_t points_ = 0;
};

/// track.geojson's FeatureCollection (docs/outputs.md): the smoother, the navigation filter, the
/// truth (when the log has it), the measured fixes, then the increment filters' reconstructed
/// tracks; each feature's "layer" says which group it is in.
void write_track_geojson(std::array<TrackSpool, kTrackCount>& tracks, std::ostream& out);

/// estimates.csv written by two formatting threads: the reader's thread fills records, the
/// formatters format them (header, then rows, in order) into `out` and feed the tracks.
class EstimatesWriter {
 public:
  EstimatesWriter(const std::vector<EstimateColumn>& columns, std::ostream& out,
                  std::array<TrackSpool, kTrackCount>& tracks);
  /// Stops and joins the threads if finish() or abort() was not called (an exception).
  ~EstimatesWriter();
  EstimatesWriter(const EstimatesWriter&) = delete;
  EstimatesWriter& operator=(const EstimatesWriter&) = delete;

  /// The next record to fill (waits for a free batch); throws if the writer stopped.
  EstimateRecord& next();
  /// Hands on the last records and waits for the writer; rethrows its error.
  void finish();
  /// After finish(): the cells written empty because their value was not finite, by column.
  const std::vector<NonFiniteCount>& non_finite_counts() const { return non_finite_; }
  /// The reader failed: stops the writer; rethrows the writer's own error if it had one (the
  /// first cause), otherwise returns so that the caller rethrows the reader's.
  void abort();

 private:
  /// What each formatting thread owns: its batch's text and its share of the counts.
  struct Formatter {
    std::string rows;
    std::array<TrackText, kTrackCount> tracks;
    std::vector<NonFiniteCount> non_finite;
    std::thread thread;
  };
  void run(Formatter& formatter, const std::vector<EstimateColumn>& columns, std::ostream& out,
           std::array<TrackSpool, kTrackCount>& tracks);
  void format(const EstimateBatch& batch, const std::vector<EstimateColumn>& columns,
              Formatter& formatter);
  void fail(std::exception_ptr error);
  void stop();
  /// Hands the filled batch on, numbered in push order.
  void push();

  HandOff<EstimateBatch> queue_;  // to whichever formatter is free; turns_ restores the order
  WriteTurns turns_;
  EstimateBatch* batch_ = nullptr;
  std::int64_t pushed_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;  // the first formatter's error
  std::array<Formatter, 2> formatters_;
  std::vector<NonFiniteCount> non_finite_;  // the formatters' counts, summed once joined
};

}  // namespace jaia_aie
