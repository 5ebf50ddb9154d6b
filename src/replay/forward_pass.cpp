#include "replay/forward_pass.hpp"

#include <utility>

#include "replay/navigation_thread.hpp"

namespace jaia_aie {

ForwardPass::ForwardPass(const Config& config, ForwardPassOptions options)
    : config_(config), read_config_(config), options_(std::move(options)) {
  if (options_.lanes.empty()) options_.lanes.push_back(config.surge.measurement);
  for (const SurgeMeasurement measurement : options_.lanes) {
    // Reading as "sog" makes a log without the speed over ground a clear error.
    if (measurement == SurgeMeasurement::kSog)
      read_config_.surge.measurement = SurgeMeasurement::kSog;
    const ResolvedSettings settings = resolve_settings(config, measurement);
    pipelines_.push_back(std::make_unique<ReplayPipeline>(settings, options_.tracks));
    navigation_.push_back(std::make_unique<NavigationTrack>(settings, options_.geodetic));
    if (options_.every_sample) navigation_.back()->keep_every_sample();
  }
}

ForwardPass::~ForwardPass() = default;

const LogSummary& ForwardPass::run(const std::string& log_path, ForwardPassObserver& observer) {
  // Each lane's navigation filter on a thread of its own until finish() (joined, on an error,
  // before the tracks they use go).
  std::vector<std::unique_ptr<NavigationThread>> threads;
  for (auto& track : navigation_) threads.push_back(std::make_unique<NavigationThread>(*track));
  LogReadOptions read_options;
  read_options.warnings = options_.warnings;
  read_options.progress = options_.progress;
  read_options.on_header = [this, &observer](const LogSummary& header) {
    check_command_columns(config_, header);
    observer.on_header(header);
  };
  read_options.on_sample = [&threads](const LogSample& sample) {
    for (auto& thread : threads) thread->add_sample(sample);
  };
  log_ = read_log_grid(
      log_path, read_config_,
      [&](const GridStep& g) {
        for (std::size_t lane = 0; lane < pipelines_.size(); ++lane) {
          const StepEstimates& e = pipelines_[lane]->step(g);
          threads[lane]->step(g, navigation_[lane]->inputs(e));
          observer.on_step(lane, g, e, *pipelines_[lane]);
        }
      },
      read_options);
  for (auto& thread : threads) thread->finish();
  // The smoother's backward pass, then the smoothed estimates in order (evaluated on the way).
  for (std::size_t lane = 0; lane < navigation_.size(); ++lane) {
    NavigationTrack& track = *navigation_[lane];
    track.smooth();
    for (std::int64_t k = 0; k < track.grid_steps(); ++k)
      observer.on_smoothed(lane, k, track.next_smoothed());
  }
  return log_;
}

}  // namespace jaia_aie
