#pragma once
// The order in which summary.json and `evaluate --json` present their keys: the navigation
// filter's and smoother's results first (their errors against the truth, then their own
// block), the paper's increment filters after; the remaining keys follow sorted.
#include <string>

#include "common/json_text.hpp"

namespace jaia_aie {

/// The document's text, navigation results first at every level.
inline std::string results_json_text(const nlohmann::json& document, int indent = 2) {
  return dump_json_leading(document, indent,
                           {// summary.json's top level; evaluate --compare's measurements
                            "truth", "navigation", "navigation_samples", "input", "grid",
                            // within the truth: the errors first, smoother before filter
                            "rmse", "consistency", "position_m", "heading_deg", "speed_mps", "dS_m",
                            "dtheta_rad", "smooth", "nav", "meas"});
}

}  // namespace jaia_aie
