#pragma once
// `jaia-aie evaluate LOG --withhold` (docs/evaluation.md, "Without truth"): a log without truth
// scored by itself. GPS fixes in blocks are hidden from the navigation filter; the forward
// filter, the smoother and the straight-line interpolation across each block are scored against
// the hidden fixes; each sensor's mean NIS, and, where the log has commands, the correlation of
// each input estimate with its command, and a warning where one runs against its command.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace jaia_aie {

struct WithholdOptions {
  std::string log_path;
  double block_s = 10.0;   ///< each block hides this long a stretch of fixes
  double period_s = 60.0;  ///< one block ends every period_s (the first at period_s)
  bool warnings = true;
  bool progress = false;
};

struct WithholdResult {
  nlohmann::json json;
  std::string table;
  /// Printed on stderr with WithholdOptions::warnings, and in json's "warnings" either way: the
  /// pass's (ForwardPass::warnings), then each input estimate that runs against its command.
  std::vector<std::string> warnings;
};

/// Throws InputError for a bad log, or one without a hidden fix to score.
WithholdResult run_withheld_evaluation(const Config& config, const WithholdOptions& options);

}  // namespace jaia_aie
