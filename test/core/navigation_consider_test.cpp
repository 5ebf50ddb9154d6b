// What the filter carries without estimating it (docs/navigation.md, "The heading's interval" and
// "The heading goals"): the compass bias's sensitivity J = ∂x̂/∂bψ (compass_bias_sensitivity)
// against its definition, the change of the whole run's estimate when every compass reading
// moves by δ, over δ; and a crab's variance across the heading in the ground velocity's noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "jaia_aie/navigation_filter.hpp"

namespace {

using namespace jaia_aie;

struct ConsiderEvent {
  double time;
  enum Kind { kCompass, kFixAndVelocity } kind;
  double a, b, c, d;  // compass: a; fix: a, b; velocity: c, d
};

NavigationSettings<double> consider_settings(bool compass_bias) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.compass_bias = compass_bias;
  // The truth below starts here: turning at 0.02 rad/s in a current.
  s.x0.setZero();
  s.x0(kNavHeading) = 0.3;
  s.x0(kNavSpeed) = 1.5;
  s.x0(kNavYawRate) = 0.02;
  s.x0(kNavCurrentNorth) = 0.1;
  s.x0(kNavCurrentEast) = -0.05;
  return s;
}

/// The measurements of the filter's own noise-free prediction from x0 (a copy of the filter that
/// only predicts, at the same times): every innovation of the run is 0, so the run's estimate is
/// differentiable in the readings with the gains of this run, which J is built from.
std::vector<ConsiderEvent> noise_free_run(const NavigationSettings<double>& settings) {
  NavigationFilter<double> truth(settings);
  std::vector<ConsiderEvent> events;
  for (int i = 0; i <= 1200; ++i) {  // 120 s: compass at 10 Hz, a fix and a velocity at 1 Hz
    const double t = 0.1 * i;
    truth.predict_to(t);
    const auto& x = truth.state();
    events.push_back({t, ConsiderEvent::kCompass, x(kNavHeading), 0, 0, 0});
    if (i % 10 == 0) {
      const auto v = truth.ground_velocity();
      events.push_back({t, ConsiderEvent::kFixAndVelocity, x(kNavNorth), x(kNavEast), v(0), v(1)});
    }
  }
  return events;
}

/// Runs the events with the compass shifted by `shift` [rad]; calls `at` after each event.
template <class At>
void run_consider(NavigationFilter<double>& filter, const std::vector<ConsiderEvent>& events,
                  double shift, At at) {
  const double heading_variance = std::pow(2.1 * kRadiansPerDegree, 2);
  for (const ConsiderEvent& e : events) {
    filter.predict_to(e.time);
    if (e.kind == ConsiderEvent::kCompass) {
      EXPECT_TRUE(filter.fuse_heading(wrap_pi(e.a + shift), heading_variance).ok());
    } else {
      EXPECT_TRUE(filter.fuse_gps(e.a, e.b, 2.2, 2.2).ok());
      EXPECT_TRUE(filter.fuse_ground_velocity(e.c, e.d, 0.0025).ok());
    }
    at(filter);
  }
}

TEST(NavigationConsider, SensitivityIsTheEstimatesDerivativeInTheCompassBias) {
  const NavigationSettings<double> settings = consider_settings(false);
  const std::vector<ConsiderEvent> events = noise_free_run(settings);
  // δ = 1e-6 rad: the estimate is smooth in the readings, so the quotient's error is O(δ)
  // relative (the gains' dependence on the state) plus rounding ~1e-16 · |x| / δ ≈ 1e-8 for
  // |x| ≈ 200 m; 1e-5 holds both, and J's entries are O(1) (J_ψ ≈ −1).
  constexpr double kShift = 1e-6, kTolerance = 1e-5;
  std::vector<NavigationFilter<double>::Vector> base_states, sensitivities, shifted_states;
  NavigationFilter<double> base(settings), shifted(settings);
  run_consider(base, events, 0.0, [&](const NavigationFilter<double>& f) {
    base_states.push_back(f.state());
    sensitivities.push_back(f.compass_bias_sensitivity());
  });
  run_consider(shifted, events, kShift,
               [&](const NavigationFilter<double>& f) { shifted_states.push_back(f.state()); });
  double worst = 0.0;
  for (std::size_t k = 0; k < base_states.size(); ++k) {
    NavigationFilter<double>::Vector quotient = (shifted_states[k] - base_states[k]) / kShift;
    quotient(kNavHeading) =
        wrap_pi(shifted_states[k](kNavHeading) - base_states[k](kNavHeading)) / kShift;
    worst = std::fmax(worst, (quotient - sensitivities[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, kTolerance);
  // The heading follows the compass, and so its bias, nearly one for one; the fixes and the
  // velocity pull a little of it out (the current and U take the rest).
  EXPECT_GT(sensitivities.back()(kNavHeading), 0.5);
  EXPECT_LT(sensitivities.back()(kNavHeading), 1.0 + kTolerance);
}

TEST(NavigationConsider, NoSensitivityWhenTheBiasIsEstimated) {
  const NavigationSettings<double> settings = consider_settings(true);
  NavigationFilter<double> filter(settings);
  double largest = 0.0;
  run_consider(filter, noise_free_run(settings), 0.0, [&](const NavigationFilter<double>& f) {
    largest = std::fmax(largest, f.compass_bias_sensitivity().cwiseAbs().maxCoeff());
  });
  EXPECT_EQ(largest, 0.0);
}

TEST(NavigationConsider, CrabVarianceWidensTheVelocityAcrossTheHeadingOnly) {
  const NavigationSettings<double> settings = consider_settings(false);
  NavigationFilter<double> plain(settings), crabbing(settings);
  constexpr double kVariance = 0.0025, kCrab = 0.05 * 0.05;  // (0.05 m/s)², (0.05 rad)²
  for (NavigationFilter<double>* f : {&plain, &crabbing}) f->predict_to(1.0);
  const double heading = plain.state()(kNavHeading), speed = plain.state()(kNavSpeed);
  const auto v = plain.ground_velocity();
  EXPECT_TRUE(plain.fuse_ground_velocity(v(0), v(1), kVariance).ok());
  EXPECT_TRUE(crabbing.fuse_ground_velocity(v(0), v(1), kVariance, kCrab).ok());
  // S differs by R's crab part alone: σ_β² U² n nᵀ, n = (−sin ψ, cos ψ) across the heading.
  const Eigen::Vector2d across(-std::sin(heading), std::cos(heading));
  const Eigen::Matrix2d expected = kCrab * speed * speed * across * across.transpose();
  const Eigen::Matrix2d difference = crabbing.innovation_covariance(kSensorVelocity) -
                                     plain.innovation_covariance(kSensorVelocity);
  // The same S otherwise (P0's heading σ π makes it ~20): rounding of 1e-16 relative only.
  const double scale = plain.innovation_covariance(kSensorVelocity).cwiseAbs().maxCoeff();
  EXPECT_LT((difference - expected).cwiseAbs().maxCoeff(), 1e-14 * scale);
  EXPECT_GT(expected.norm(), 1e-3);  // and the part is there to be seen
}

}  // namespace
