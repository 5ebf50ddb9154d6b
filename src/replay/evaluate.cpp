#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "log/schema.hpp"
#include "replay/forward_pass.hpp"
#include "replay/navigation_track.hpp"
#include "replay/replay.hpp"

namespace jaia_aie {

namespace {

/// Evaluate's view of the forward pass: only the log's header, refused without truth columns.
/// (The lanes evaluate themselves against the truth on the way.)
class TruthRequired : public ForwardPassObserver {
 public:
  void on_header(const LogSummary& log) override {
    if (log.has_truth) return;
    std::string truth_columns;
    for (const log::ColumnSpec& column : log::kColumns)
      if (std::string(column.name).rfind("true_", 0) == 0)
        truth_columns += (truth_columns.empty() ? "" : ", ") + std::string(column.name);
    throw InputError(log.file + ": no ground-truth columns (" + truth_columns +
                     "): evaluate needs a log written by a simulator");
  }
};

}  // namespace

EvaluateResult run_evaluate(const Config& config, const EvaluateOptions& options) {
  ForwardPassOptions pass_options;
  if (options.compare_measurements)
    pass_options.lanes = {SurgeMeasurement::kGpsDifference, SurgeMeasurement::kSog};
  pass_options.tracks = false;
  pass_options.geodetic = false;
  pass_options.warnings = options.warnings;
  pass_options.progress = options.progress;
  ForwardPass pass(config, pass_options);
  TruthRequired observer;
  pass.run(options.log_path, observer);
  std::vector<nlohmann::json> truth;
  for (std::size_t i = 0; i < pass.lanes(); ++i) {
    truth.push_back(pass.pipeline(i).truth().to_json());
    pass.navigation(i).evaluation().add_to(truth.back());
  }
  EvaluateResult result;
  for (std::size_t i = 0; i < pass.lanes(); ++i) {
    const std::vector<std::string> lane = pass.warnings(i);
    truth[i]["warnings"] = lane;
    const SurgeMeasurement measurement = pass.pipeline(i).truth().surge_measurement;
    const std::string prefix =
        options.compare_measurements ? std::string(surge_measurement_name(measurement)) + ": " : "";
    for (const std::string& warning : lane) result.warnings.push_back(prefix + warning);
  }
  if (options.warnings) print_warnings(result.warnings);
  if (options.compare_measurements) {
    result.json = nlohmann::json::object();
    for (std::size_t i = 0; i < pass.lanes(); ++i) {
      const char* name = surge_measurement_name(pass.pipeline(i).truth().surge_measurement);
      result.json[name] = truth[i];
      // The navigation results first: they are the ones to use (README, docs/navigation.md).
      result.table +=
          pass.navigation(i).evaluation().table() + pass.pipeline(i).truth().table() + "\n";
    }
  } else {
    result.json = truth.front();
    result.table = pass.navigation().evaluation().table() + pass.pipeline().truth().table();
  }
  return result;
}

}  // namespace jaia_aie
