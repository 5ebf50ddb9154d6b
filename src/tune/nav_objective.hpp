#pragma once
// The navigation filter's tuning objective (docs/tuning.md, "The navigation filter"): one
// forward pass of the filter exactly as replay runs it (resolve_settings, NavigationFeed, the
// inputs held over each grid step), scoring
//   * every innovation the filter forms (GPS, compass, SOG, COG) by its Gaussian log-density
//     log N(ν; 0, S), and
//   * the GPS fixes withheld from the fit (blocks of `block` consecutive fixes in every `period`):
//     not fused; their predicted position and covariance score them, log N(y; N̂Ê, P_NE + R).
// A gated (rejected) innovation counts as one at the gate (its NIS replaced by the threshold):
// a bounded penalty, so that a few outliers do not inflate the variances. Only sensor samples
// enter: no truth.
#include <array>
#include <cstdint>
#include <vector>

#include "config/config.hpp"
#include "jaia_aie/navigation_sensors.hpp"
#include "log/log_sample.hpp"

namespace jaia_aie::tune {

/// The blocks of fixes left out of the fit and scored by their prediction.
struct FixHoldout {
  int block = 10;   ///< consecutive fixes withheld (2 s at 5 Hz: a short drop-out)
  int period = 60;  ///< one block in every this many fixes (1/6 of the fixes)
  bool withheld(std::int64_t fix_index) const {
    return block > 0 && fix_index % period >= period - block;
  }
};

/// What the filter sees of a log: its raw samples and commands in time order, the grid times
/// (the prediction is split there, as in replay) and the tangent plane's origin.
struct NavigationSeries {
  std::vector<LogSample> samples;
  std::vector<double> grid_t_s;
  /// Inputs (u_s, u_h) held after each grid step; empty when neither channel is driven.
  std::vector<std::array<double, 2>> inputs;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;
  std::int64_t fixes = 0;  ///< the FixSamples among `samples`
};

/// Per sensor (kSensorGps ... kSensorVelocity) and for the withheld fixes, the slot after them:
/// Σ log-density, terms.
struct NavigationScore {
  static constexpr int kWithheld = kNavigationSensors;
  static constexpr std::size_t kSlots = kNavigationSensors + 1;
  std::array<double, kSlots> log_likelihood{};
  std::array<std::int64_t, kSlots> terms{};
  /// Per slot, the terms inside their predicted 95 % region (NIS <= the χ² quantile of its
  /// dimension: 3.841, or 5.991 for a fix); a rejected innovation is outside.
  std::array<std::int64_t, kSlots> inside{};
  /// Per sensor, the scored innovations its gate rejected (never a withheld fix).
  std::array<std::int64_t, kSlots> rejected{};
  bool diverged = false;
  /// inside over terms for `slot` (1 when it has none).
  double coverage(int slot) const;
  double withheld_coverage() const { return coverage(kWithheld); }
  double total() const;
  std::int64_t total_terms() const;
};

/// One pass of the navigation filter configured by `config` over `series`.
NavigationScore score_navigation(const Config& config, const NavigationSeries& series,
                                 const FixHoldout& holdout);

/// The Gaussian log-density of an M-dimensional innovation with covariance S whose
/// νᵀ S⁻¹ ν is `nis` (capped at `gate`): −½ (M log 2π + log det S + min(nis, gate)).
double gated_log_density(int dimension, double log_det_S, double nis, double gate);

}  // namespace jaia_aie::tune
