#pragma once
// The forward pass, the one owner of what replay, evaluate, tune and the Python package run over
// a log: the reader's two streams (grid steps, raw samples), each grid step through the increment
// filters (ReplayPipeline) and the navigation filter (NavigationTrack, on a thread of its own:
// replay/navigation_thread.hpp), then the smoother's backward pass. An observer sees each raw
// sample (and may hide it from the navigation filter, or a fix from the read itself), each grid
// step as it is computed and, after the log, each smoothed navigation record in grid order.
// Several lanes may share one read (evaluate --compare-measurements: one per surge measurement).
// A log read once and held in memory (RecordedLog: tune's) runs through the same lanes again.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/grid_step.hpp"
#include "log/log_reader.hpp"
#include "log/log_sample.hpp"
#include "replay/pipeline.hpp"

namespace jaia_aie {

class NavigationTrack;       // replay/navigation_track.hpp
struct NavigationEstimates;  // replay/navigation_track.hpp

/// A log read once into memory: its grid steps and raw samples, each in time order.
struct RecordedLog {
  LogSummary summary;
  std::vector<GridStep> steps;
  std::vector<LogSample> samples;
};

struct ForwardPassOptions {
  /// One lane per entry, each with its own increment filters and navigation filter: the surge
  /// measurement its increment filters take. Empty: one lane, the configuration's (with "auto",
  /// the log's choice).
  std::vector<SurgeMeasurement> lanes;
  bool tracks = true;    ///< the increment filters' reconstructed tracks (track.geojson)
  bool geodetic = true;  ///< latitude and longitude of the navigation estimates
  /// Keep every forward record for navigation_samples.csv (NavigationTrack::keep_every_sample).
  bool every_sample = false;
  /// Each lane's navigation filter and smoother. Without: the increment filters alone, and no
  /// on_smoothed (tune, which runs the navigation filter itself on the samples it keeps).
  bool navigation = true;
  bool warnings = true;   ///< the reader's warnings on stderr
  bool progress = false;  ///< the reader's progress on stderr
};

class ForwardPassObserver {
 public:
  virtual ~ForwardPassObserver() = default;
  /// Once the log's header is understood, before any step; may throw InputError to refuse it.
  virtual void on_header(const LogSummary& /*log*/) {}
  /// Each raw sample as read, in time order, before any lane's navigation filter sees it;
  /// false hides it from them (evaluate --withhold hides the fixes it scores).
  virtual bool on_sample(const LogSample& /*sample*/) { return true; }
  /// Each fix once the grid has started (LogReadOptions::hide_fix), before anything uses it;
  /// true drops it from the read itself: from every lane's grid steps, so from the increment
  /// filters too, and from on_sample. Not asked of a RecordedLog, whose grid is already built.
  virtual bool hides_fix_from_grid(const FixSample& /*fix*/) { return false; }
  /// Each grid step of each lane, once its increment filters ran (their state in `pipeline`).
  virtual void on_step(std::size_t /*lane*/, const GridStep& /*g*/, const StepEstimates& /*e*/,
                       const ReplayPipeline& /*pipeline*/) {}
  /// After the log, each lane's navigation estimates at grid step k, k = 0, 1, ... in order.
  virtual void on_smoothed(std::size_t /*lane*/, std::int64_t /*k*/,
                           const NavigationEstimates& /*nav*/) {}
};

class ForwardPass {
 public:
  /// Builds every lane's filters from resolve_settings(config, its surge measurement), or
  /// resolve_settings(config) for the one lane of an empty ForwardPassOptions::lanes
  /// (InputError for settings they refuse).
  ForwardPass(const Config& config, ForwardPassOptions options);
  ~ForwardPass();
  ForwardPass(const ForwardPass&) = delete;
  ForwardPass& operator=(const ForwardPass&) = delete;

  /// Reads `log_path` ("-" = standard input) once through every lane, calling `observer`;
  /// throws InputError on bad input. Returns the reader's summary of the log.
  const LogSummary& run(const std::string& log_path, ForwardPassObserver& observer);
  /// As above over a recorded log: each sample handed on before the first grid step at or after
  /// its time (as the reader hands them on), the rest after the last step.
  const LogSummary& run(const RecordedLog& log, ForwardPassObserver& observer);

  std::size_t lanes() const { return pipelines_.size(); }
  const ReplayPipeline& pipeline(std::size_t lane = 0) const { return *pipelines_.at(lane); }
  /// After run() with options.navigation: the lane's navigation filter, its smoother run and
  /// every record read out.
  NavigationTrack& navigation(std::size_t lane = 0) { return *navigation_.at(lane); }
  const NavigationTrack& navigation(std::size_t lane = 0) const { return *navigation_.at(lane); }
  const LogSummary& log() const { return log_; }
  /// After run(): what the lane's result must not be passed on without, as warnings: each fault
  /// bit its increment filters raised ("aie surge: input_runaway on 12 of 600 steps"; not the
  /// informational no_measurement), then its navigation filter's (NavigationTrack::warnings).
  std::vector<std::string> warnings(std::size_t lane = 0) const;

 private:
  class Streams;  // one run's wiring of the two streams through the lanes

  Config config_;
  Config read_config_;  ///< config_, read as "sog" when a lane needs the speed over ground
  ForwardPassOptions options_;
  std::vector<std::unique_ptr<ReplayPipeline>> pipelines_;
  std::vector<std::unique_ptr<NavigationTrack>> navigation_;  ///< one per pipeline (its inputs)
  LogSummary log_;
};

}  // namespace jaia_aie
