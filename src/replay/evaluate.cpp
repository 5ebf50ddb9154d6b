#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "log/schema.hpp"
#include "replay/navigation_thread.hpp"
#include "replay/navigation_track.hpp"
#include "replay/pipeline.hpp"
#include "replay/replay.hpp"

namespace jaia_aie {

EvaluateResult run_evaluate(const Config& config, const EvaluateOptions& options) {
  Config read_config = config;
  // Comparing needs the speed over ground; reading as "sog" makes its absence a clear error.
  if (options.compare_measurements) read_config.surge.measurement = SurgeMeasurement::kSog;
  std::vector<std::unique_ptr<ReplayPipeline>> pipelines;
  std::vector<std::unique_ptr<NavigationTrack>> navigation;  // one per pipeline (its inputs)
  if (options.compare_measurements) {
    pipelines.push_back(
        std::make_unique<ReplayPipeline>(config, SurgeMeasurement::kGpsDifference, false));
    pipelines.push_back(std::make_unique<ReplayPipeline>(config, SurgeMeasurement::kSog, false));
  } else {
    pipelines.push_back(std::make_unique<ReplayPipeline>(config, config.surge.measurement, false));
  }
  for (std::size_t i = 0; i < pipelines.size(); ++i)
    navigation.push_back(std::make_unique<NavigationTrack>(config, false));
  // Each track on a thread of its own, as in replay (declared after the tracks: joined first).
  std::vector<std::unique_ptr<NavigationThread>> threads;
  for (auto& track : navigation) threads.push_back(std::make_unique<NavigationThread>(*track));
  LogReadOptions read_options;
  read_options.on_sample = [&](const LogSample& sample) {
    for (auto& thread : threads) thread->add_sample(sample);
  };
  read_options.warnings = options.warnings;
  read_options.progress = options.progress;
  read_options.on_header = [&config](const LogSummary& log) {
    check_command_columns(config, log);
    if (!log.has_truth) {
      std::string truth_columns;
      for (const log::ColumnSpec& column : log::kColumns)
        if (std::string(column.name).rfind("true_", 0) == 0)
          truth_columns += (truth_columns.empty() ? "" : ", ") + std::string(column.name);
      throw InputError(log.file + ": no ground-truth columns (" + truth_columns +
                       "): evaluate needs a log written by a simulator");
    }
  };
  read_log_grid(
      options.log_path, read_config,
      [&](const GridStep& g) {
        for (std::size_t i = 0; i < pipelines.size(); ++i)
          threads[i]->step(g, navigation[i]->inputs(pipelines[i]->step(g)));
      },
      read_options);
  for (auto& thread : threads) thread->finish();
  // The smoother's backward pass, then the smoothed estimates in order (evaluated on the way).
  std::vector<nlohmann::json> truth;
  std::string table;
  for (std::size_t i = 0; i < pipelines.size(); ++i) {
    navigation[i]->smooth();
    for (std::int64_t k = 0; k < navigation[i]->grid_steps(); ++k)
      (void)navigation[i]->next_smoothed();
    truth.push_back(pipelines[i]->truth().to_json());
    navigation[i]->evaluation().add_to(truth.back());
  }
  EvaluateResult result;
  if (options.compare_measurements) {
    result.json = nlohmann::json::object();
    for (std::size_t i = 0; i < pipelines.size(); ++i) {
      const char* name = surge_measurement_name(pipelines[i]->truth().surge_measurement);
      result.json[name] = truth[i];
      result.table += navigation[i]->evaluation().table() + pipelines[i]->truth().table() + "\n";
    }
  } else {
    result.json = truth.front();
    // The navigation results first: they are the ones to use (README, docs/navigation.md).
    result.table = navigation.front()->evaluation().table() + pipelines.front()->truth().table();
  }
  return result;
}

}  // namespace jaia_aie
