#include "tune/nav_objective.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "common/geodesy.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "replay/navigation_feed.hpp"
#include "replay/resolved_settings.hpp"

namespace jaia_aie::tune {

namespace {

using Filter = NavigationFilter<double>;

bool navigation_diverged(const Status& status) {
  return status.has(kNonFiniteState) || status.has(kCovarianceNotPositiveDefinite);
}

const MeasurementGate<double>& gate_of(const Filter& filter, NavigationSensor sensor) {
  const NavigationSettings<double>& s = filter.settings();
  const MeasurementGate<double>* gates[kNavigationSensors] = {&s.gps, &s.heading, &s.sog, &s.cog,
                                                              &s.velocity};
  return *gates[sensor];
}

/// One pass: the filter, the plane and the score being summed.
class NavigationPass {
 public:
  NavigationPass(const ResolvedSettings& settings, const NavigationSeries& series,
                 const FixHoldout& holdout)
      : config_(settings.navigation_config),
        filter_(settings.navigation),
        plane_(series.origin_lat_deg, series.origin_lon_deg),
        holdout_(holdout) {}

  /// NavigationFeed's updates: a fix of a withheld block is scored, not fused.
  void fuse(const LogSample& sample) {
    const FixSample* fix = std::get_if<FixSample>(&sample);
    if (fix && holdout_.withheld(fix_index_++)) {
      withhold(*fix);
    } else {
      fuse_measurement(sample);
    }
  }

  void advance(double t) { check(filter_.predict_to(t)); }
  void set_inputs(const std::array<double, 2>& u) {
    if (std::isfinite(u[0]) && std::isfinite(u[1])) check(filter_.set_inputs(u[0], u[1]));
  }

  /// Fuses `sample` as replay does and scores the innovation it formed, if any.
  void fuse_measurement(const LogSample& sample) {
    const std::optional<NavigationSensor> sensor = sensor_of(sample);
    if (!sensor) {  // a command, held as replay holds it: nothing to score
      check(fuse_sample(filter_, config_, plane_, sample));
      return;
    }
    const Formed before = formed(*sensor);
    check(fuse_sample(filter_, config_, plane_, sample));
    score_update(*sensor, before);
  }

  /// SOG and COG of one time as the ground-velocity vector, as replay fuses them.
  void fuse_velocity(const SogSample& sog, const CogSample& cog) {
    const Formed before = formed(kSensorVelocity);
    check(fuse_velocity_pair(filter_, config_, sog, cog));
    score_update(kSensorVelocity, before);
  }

  /// A withheld fix: scored by the predicted position and covariance, not fused.
  void withhold(const FixSample& fix) {
    if (!initialised_[kSensorGps]) return;  // nothing to predict from yet
    double north = 0.0, east = 0.0;
    plane_.forward(fix.latitude_deg, fix.longitude_deg, north, east);
    Filter::Vector2 predicted;
    Filter::Matrix2 S;
    const FixUse use = fix_use_of(config_, fix);
    filter_.predicted_fix(predicted, S, use.gps_bias);  // position (+ GPS bias), its covariance
    const Eigen::Vector2d nu(north - predicted(0), east - predicted(1));
    const double r = use.sd_m * use.sd_m;
    S += Eigen::Matrix2d::Identity() * r;
    const Eigen::LLT<Eigen::Matrix2d> llt(S);
    if (llt.info() != Eigen::Success) {
      score_.diverged = true;
      return;
    }
    const Eigen::Matrix2d L = llt.matrixL();
    const double log_det = 2.0 * std::log(L(0, 0) * L(1, 1));
    const double nis = nu.dot(llt.solve(nu));
    add_inside(NavigationScore::kWithheld, 2, nis);
    add(NavigationScore::kWithheld,
        gated_log_density(2, log_det, nis, filter_.settings().gps.threshold));
  }

  const NavigationSettings<double>& settings() const { return filter_.settings(); }
  const NavigationScore& score() const { return score_; }
  bool diverged() const { return score_.diverged; }

 private:
  void check(const Status& status) {
    if (navigation_diverged(status)) score_.diverged = true;
  }

  struct Formed {
    long long innovations, fused;
  };
  Formed formed(NavigationSensor sensor) const {
    const NavigationSensorCounts& counts = filter_.counts(sensor);
    return {counts.fused + counts.rejected, counts.fused};
  }

  /// Scores the innovation the last update of `sensor` formed, if it formed one.
  void score_update(NavigationSensor sensor, const Formed& before) {
    const NavigationSensorCounts& counts = filter_.counts(sensor);
    if (counts.fused + counts.rejected == before.innovations) return;  // skipped: no innovation
    const bool accepted = counts.fused > before.fused;
    // The first fix (heading) re-initialises the position (heading) from a guess: not a
    // prediction of the filter, so not scored.
    const bool initialising =
        (sensor == kSensorGps || sensor == kSensorHeading) && !initialised_[sensor] && accepted;
    if (accepted) initialised_[sensor] = true;
    if (initialising) return;
    const int m = sensor == kSensorGps || sensor == kSensorVelocity ? 2 : 1;
    const Filter::Matrix2& S = filter_.innovation_covariance(sensor);
    const double log_det =
        m == 2 ? std::log(S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0)) : std::log(S(0, 0));
    add_inside(sensor, m, accepted ? filter_.nis(sensor) : kRejected);
    if (!accepted) ++score_.rejected[static_cast<std::size_t>(sensor)];
    add(sensor,
        gated_log_density(m, log_det, filter_.nis(sensor), gate_of(filter_, sensor).threshold));
  }
  static constexpr double kRejected = 1e300;
  void add_inside(int slot, int dimension, double nis) {
    const double quantile_95 = dimension == 2 ? 5.991 : 3.841;  // χ²₂, χ²₁ at 0.95
    if (nis <= quantile_95) ++score_.inside[static_cast<std::size_t>(slot)];
  }
  void add(int slot, double value) {
    score_.log_likelihood[static_cast<std::size_t>(slot)] += value;
    ++score_.terms[static_cast<std::size_t>(slot)];
  }

  const NavigationConfig& config_;
  Filter filter_;
  LocalPlane plane_;
  NavigationScore score_;
  std::array<bool, kNavigationSensors> initialised_{};
  const FixHoldout& holdout_;
  std::int64_t fix_index_ = 0;  ///< fixes seen, withheld or not
};

}  // namespace

double NavigationScore::total() const {
  double sum = 0.0;
  for (double v : log_likelihood) sum += v;
  return sum;
}

double NavigationScore::coverage(int slot) const {
  const std::int64_t n = terms[static_cast<std::size_t>(slot)];
  return n > 0
             ? static_cast<double>(inside[static_cast<std::size_t>(slot)]) / static_cast<double>(n)
             : 1.0;
}

std::int64_t NavigationScore::total_terms() const {
  std::int64_t sum = 0;
  for (std::int64_t n : terms) sum += n;
  return sum;
}

double gated_log_density(int dimension, double log_det_S, double nis, double gate) {
  return -0.5 * (dimension * std::log(2.0 * kPi<double>) + log_det_S + std::min(nis, gate));
}

NavigationScore score_navigation(const Config& config, const NavigationSeries& series,
                                 const FixHoldout& holdout) {
  // The filter replay's forward pass builds (replay/resolved_settings.hpp), fed on replay's
  // schedule (NavigationFeed), then the inputs the increment filters computed there.
  const ResolvedSettings settings = resolve_settings(config);
  NavigationPass pass(settings, series, holdout);
  const NavigationFeed feed(settings.navigation_config, pass.settings());
  std::int64_t next = 0;
  for (std::size_t k = 0; k < series.grid_t_s.size() && !pass.diverged(); ++k) {
    next = feed.feed_to(series.grid_t_s[k], series.samples, next, pass);
    if (!series.inputs.empty()) pass.set_inputs(series.inputs[k]);
  }
  NavigationScore score = pass.score();
  if (!std::isfinite(score.total())) score.diverged = true;
  return score;
}

}  // namespace jaia_aie::tune
