#pragma once
// The estimators of a replay by index, and their evaluation against a log's ground truth: root
// mean square errors and the correlation of the estimated inputs with the true ones.
#include <array>
#include <cmath>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "config/config.hpp"
#include "jaia_aie/nan.hpp"

namespace jaia_aie {

/// The measurement and the three filters, in the order of every per-estimator array and of the
/// estimates.csv groups. Per-filter quantities (status, innovation, input) use the same indices
/// and leave [kMeasured] unused.
enum Estimator : int { kMeasured = 0, kAie = 1, kKf = 2, kAugkf = 3, kEstimatorCount = 4 };
/// The filters' range of Estimator.
inline constexpr int kFirstFilter = kAie;
/// "meas", "aie", "kf", "augkf".
inline const char* estimator_name(int estimator) {
  static constexpr const char* kNames[kEstimatorCount] = {
      filter_names::kMeasured, filter_names::kAie, filter_names::kKf, filter_names::kAugkf};
  return kNames[estimator];
}

/// Root mean square of the values added (NaN skipped and counted).
class RmsAccumulator {
 public:
  void add(double error) {
    if (!std::isfinite(error)) {
      ++skipped_;
      return;
    }
    sum_squares_ += error * error;
    ++count_;
  }
  /// NaN when nothing was added.
  double rms() const;
  std::int64_t count() const { return count_; }
  std::int64_t skipped() const { return skipped_; }

 private:
  double sum_squares_ = 0.0;
  std::int64_t count_ = 0, skipped_ = 0;
};

/// Pearson correlation, streaming (Welford co-moments); pairs with a NaN are skipped and counted.
class CorrelationAccumulator {
 public:
  void add(double x, double y);
  /// NaN with fewer than two pairs or a constant series.
  double pearson() const;
  std::int64_t count() const { return count_; }
  std::int64_t skipped() const { return skipped_; }

 private:
  double mean_x_ = 0.0, mean_y_ = 0.0, m2_x_ = 0.0, m2_y_ = 0.0, co_moment_ = 0.0;
  std::int64_t count_ = 0, skipped_ = 0;
};

/// An input estimate against its command over the grid steps where both are finite (evaluate
/// --withhold): their correlation, and how low two unrelated series as autocorrelated as these
/// would go by chance (docs/cli.md, "evaluate", "Warnings").
class CommandCorrelation {
 public:
  void add(double estimate, double command);
  /// NaN with fewer than three pairs or a constant series.
  double pearson() const { return pairs_.count() < 3 ? kNaN : pairs_.pearson(); }
  std::int64_t count() const { return pairs_.count(); }
  /// Each series' lag-1 autocorrelation φ, over its consecutive pairs.
  double estimate_lag1() const { return estimate_lag_.pearson(); }
  double command_lag1() const { return command_lag_.pearson(); }
  /// The 0.1 % quantile of the correlation of two unrelated series with these φ:
  /// −tanh(z₀.₉₉₉ / √(N_eff − 3)) (Fisher's z), with Bartlett's effective number of pairs for two
  /// AR(1) series, N_eff = N (1 − φ_e φ_c) / (1 + φ_e φ_c), at most N. NaN where N_eff ≤ 4: too
  /// few independent pairs to judge.
  double lower_quantile() const;

 private:
  CorrelationAccumulator pairs_, estimate_lag_, command_lag_;
  double previous_estimate_ = kNaN, previous_command_ = kNaN;  ///< NaN after a skipped step
};

/// Errors of the measurements and the three estimators against the log's ground truth.
struct TruthEvaluation {
  SurgeMeasurement surge_measurement = SurgeMeasurement::kGpsDifference;
  std::int64_t steps = 0;
  std::array<RmsAccumulator, kEstimatorCount> dS_m, dtheta_rad, heading_deg, position_m;
  CorrelationAccumulator surge_aie, surge_augkf, heading_aie, heading_augkf;

  /// {"rmse": {...}, "input_correlation": {...}, "steps", "surge_measurement", "used", "skipped"}
  nlohmann::json to_json() const;
  /// A human-readable table.
  std::string table() const;
};

}  // namespace jaia_aie
