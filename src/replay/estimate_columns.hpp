#pragma once
// The one column table of estimates.csv: it writes both the header and every row, so the two
// cannot drift apart. Columns are grouped: the step and its times, then per estimator (measured,
// AIE, KF, augmented KF) its increments, inputs, heading and track, then the navigation filter
// and its smoother, the log's truth (true_*), the filters' status words, then (--trace) the AIE's
// innovations and coefficients. docs/outputs.md lists them.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "replay/navigation_track.hpp"
#include "replay/pipeline.hpp"

namespace jaia_aie {

/// What the writer needs of one grid step.
struct EstimateRecord {
  std::int64_t k = 0;
  double t_s = 0.0;
  double log_time_s = 0.0;  ///< t_s on the log's own clock (GridStep::log_time_s)
  StepEstimates e;
  NavigationEstimates nav;  ///< the navigation filter and its smoother
  /// navigation_samples.csv's rows: each sensor's update at the row's time (null: none).
  const NavigationUpdates* updates = nullptr;
  std::array<double, 2 * kMaxThetaSize> theta{};  ///< surge θ then heading θ (--trace)
};

struct EstimateColumn {
  std::string name;
  std::string unit;  ///< "" for a count or a dimensionless number
  std::string meaning;
  enum class Format { kInteger, kReal, kStatus } format = Format::kReal;
  std::function<double(const EstimateRecord&)> value;   ///< kReal, kInteger (k)
  std::function<Status(const EstimateRecord&)> status;  ///< kStatus
};

/// The columns in file order. `theta_surge`, `theta_heading`: the AIE's coefficient counts
/// (2 ne + 1), used only with `trace`.
std::vector<EstimateColumn> estimate_columns(bool trace, int theta_surge, int theta_heading);

/// The columns of navigation_samples.csv (`replay --every-sample`): t_s, log_time_s and the
/// navigation groups of estimate_columns, read from EstimateRecord's t_s, log_time_s and nav.
std::vector<EstimateColumn> navigation_sample_columns();

/// The header line (no newline).
std::string estimates_header(const std::vector<EstimateColumn>& columns);

/// Cells written empty because the value was not finite, by column (summary.json
/// "non_finite_cells"): NaN is how every column says "no value"; ±inf is never a value.
struct NonFiniteCount {
  std::int64_t nan = 0, inf = 0;
};

/// Appends one row and its newline. Every non-finite value (NaN: missing, ±inf: overflow) is an
/// empty cell, never "nan"/"inf" text; counted per column in `counts` when it is given (one
/// entry per column).
void append_estimates_row(std::string& out, const std::vector<EstimateColumn>& columns,
                          const EstimateRecord& record,
                          std::vector<NonFiniteCount>* counts = nullptr);

}  // namespace jaia_aie
