#pragma once
// The tuner's objective (docs/tuning.md): the Gaussian predictive log-likelihood of a channel's
// measurements under one filter,
//     ℓ = −½ Σ_k (log 2π S_k + z_k² / S_k)   over the steps with a measurement,
// from the innovation z_k and its variance S_k that the filter computes anyway. It needs only the
// measurements: a filter whose one-step predictions are sharp and right scores high, one that is
// over- or under-confident scores low.
#include <cstdint>
#include <vector>

#include "config/config.hpp"
#include "replay/evaluation.hpp"  // Estimator: which filter is scored

namespace jaia_aie::tune {

/// Σ of the Gaussian log-density of innovations; count() is the number of terms.
class LogLikelihood {
 public:
  void add(double innovation, double variance);
  double value() const { return sum_; }
  std::int64_t count() const { return count_; }

 private:
  double sum_ = 0.0;
  std::int64_t count_ = 0;
};

/// One channel's inputs to the filters, on the grid: the measured increment (NaN = none) and,
/// for the known-input KF, its input.
struct ChannelSeries {
  std::vector<double> measured;
  std::vector<double> known_input;  ///< empty: the configuration's nominal input
  std::int64_t measurements = 0;    ///< finite entries of `measured`
};

/// The score of one filter pass: the log-likelihood, or `diverged` when the filter raised a
/// numerical fault or its input ran away (the score is then −∞).
struct Score {
  double log_likelihood = 0.0;
  std::int64_t terms = 0;
  bool diverged = false;
  /// Per measurement, for comparing logs of different lengths.
  double mean() const { return terms > 0 ? log_likelihood / static_cast<double>(terms) : 0.0; }
};

/// Runs `filter` (kAie, kKf or kAugkf; kMeasured throws std::invalid_argument) of `channel`
/// (step `step_s`) over `series` once and scores its one-step predictions (the innovations).
/// Invalid settings throw std::invalid_argument (the filters' own check).
Score score_channel(const ChannelConfig& channel, double step_s, Estimator filter,
                    const ChannelSeries& series);

/// The AIE's predictive log-likelihood 1 to `lead` steps ahead: the sum over h = 1 … lead of
/// every y_{k+h} scored against the prediction made at step k, C x_{k+h|k} with û_k held, and its
/// variance C P_{k+h|k} Cᵀ + V2 (a composite likelihood; docs/tuning.md, "The AIE's lead").
/// lead = 1 is score_channel's. The terms of h ≥ 2 cannot profit from an input that only
/// corrects the next prediction (such as the negative lag-1 correlation of increments of
/// independently noisy samples); the h = 1 terms keep the increments' one-step accuracy.
Score score_aie_lead(const ChannelConfig& channel, double step_s, const ChannelSeries& series,
                     int lead);

}  // namespace jaia_aie::tune
