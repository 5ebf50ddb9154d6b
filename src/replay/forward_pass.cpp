#include "replay/forward_pass.hpp"

#include <utility>

#include "replay/navigation_thread.hpp"
#include "replay/navigation_track.hpp"

namespace jaia_aie {

/// One run's wiring, the one place the reader's two streams go through the lanes: each raw
/// sample, past the observer's hook, to every lane's navigation filter; each grid step through
/// every lane's increment filters, their inputs on to its navigation filter, then the observer.
/// Each navigation filter runs on a thread of its own until finish() (joined, on an error, before
/// the tracks they use go).
class ForwardPass::Streams {
 public:
  Streams(ForwardPass& pass, ForwardPassObserver& observer) : pass_(pass), observer_(observer) {
    for (auto& track : pass_.navigation_)
      threads_.push_back(std::make_unique<NavigationThread>(*track));
  }

  void header(const LogSummary& log) {
    check_command_columns(pass_.config_, log);
    observer_.on_header(log);
  }

  void sample(const LogSample& sample) {
    if (!observer_.on_sample(sample)) return;
    for (auto& thread : threads_) thread->add_sample(sample);
  }

  void step(const GridStep& g) {
    for (std::size_t lane = 0; lane < pass_.pipelines_.size(); ++lane) {
      const StepEstimates& e = pass_.pipelines_[lane]->step(g);
      if (!threads_.empty()) threads_[lane]->step(g, pass_.navigation_[lane]->inputs(e));
      observer_.on_step(lane, g, e, *pass_.pipelines_[lane]);
    }
  }

  /// The navigation threads joined, then each smoother's backward pass and the smoothed
  /// estimates in order (evaluated on the way).
  void finish() {
    for (auto& thread : threads_) thread->finish();
    for (std::size_t lane = 0; lane < pass_.navigation_.size(); ++lane) {
      NavigationTrack& track = *pass_.navigation_[lane];
      track.smooth();
      for (std::int64_t k = 0; k < track.grid_steps(); ++k)
        observer_.on_smoothed(lane, k, track.next_smoothed());
    }
  }

 private:
  ForwardPass& pass_;
  ForwardPassObserver& observer_;
  std::vector<std::unique_ptr<NavigationThread>> threads_;  ///< one per lane, or none
};

ForwardPass::ForwardPass(const Config& config, ForwardPassOptions options)
    : config_(config), read_config_(config), options_(std::move(options)) {
  std::vector<ResolvedSettings> lanes;
  if (options_.lanes.empty()) lanes.push_back(resolve_settings(config));  // "auto" included
  for (const SurgeMeasurement measurement : options_.lanes) {
    // Reading as "sog" makes a log without the speed over ground a clear error.
    if (measurement == SurgeMeasurement::kSog)
      read_config_ = with_surge_measurement(config, measurement);
    lanes.push_back(resolve_settings(config, measurement));
  }
  for (const ResolvedSettings& settings : lanes) {
    pipelines_.push_back(std::make_unique<ReplayPipeline>(settings, options_.tracks));
    if (!options_.navigation) continue;
    navigation_.push_back(std::make_unique<NavigationTrack>(settings, options_.geodetic));
    if (options_.every_sample) navigation_.back()->keep_every_sample();
  }
}

ForwardPass::~ForwardPass() = default;

const LogSummary& ForwardPass::run(const std::string& log_path, ForwardPassObserver& observer) {
  Streams streams(*this, observer);
  LogReadOptions read_options;
  read_options.warnings = options_.warnings;
  read_options.progress = options_.progress;
  read_options.on_header = [&streams](const LogSummary& header) { streams.header(header); };
  read_options.on_sample = [&streams](const LogSample& sample) { streams.sample(sample); };
  read_options.hide_fix = [&observer](const FixSample& fix) {
    return observer.hides_fix_from_grid(fix);
  };
  log_ = read_log_grid(
      log_path, read_config_, [&streams](const GridStep& g) { streams.step(g); }, read_options);
  streams.finish();
  return log_;
}

const LogSummary& ForwardPass::run(const RecordedLog& log, ForwardPassObserver& observer) {
  Streams streams(*this, observer);
  streams.header(log.summary);
  std::size_t next = 0;
  for (const GridStep& g : log.steps) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= g.t_s; ++next)
      streams.sample(log.samples[next]);
    streams.step(g);
  }
  for (; next < log.samples.size(); ++next) streams.sample(log.samples[next]);
  streams.finish();
  log_ = log.summary;
  return log_;
}

std::vector<std::string> ForwardPass::warnings(std::size_t lane) const {
  std::vector<std::string> out;
  const ReplayPipeline& lane_pipeline = pipeline(lane);
  for (int filter = kFirstFilter; filter < kEstimatorCount; ++filter) {
    for (const Channel channel : {Channel::kSurge, Channel::kHeading}) {
      for (std::size_t b = 0; b < kStatusBitNames.size(); ++b) {
        if (kStatusBitNames[b].first == kNoMeasurement) continue;
        const std::int64_t count = lane_pipeline.status_count(channel, filter, b);
        if (count == 0) continue;
        out.push_back(std::string(estimator_name(filter)) + " " + channel_name(channel) + ": " +
                      kStatusBitNames[b].second + " on " + std::to_string(count) + " of " +
                      std::to_string(lane_pipeline.steps()) + " steps");
      }
    }
  }
  if (options_.navigation)
    for (std::string& warning : navigation(lane).warnings(lane_pipeline.surge_measurement() ==
                                                          SurgeMeasurement::kGpsAlongHeading))
      out.push_back(std::move(warning));
  return out;
}

}  // namespace jaia_aie
