// The navigation filter and its RTS smoother against the dense transcription
// (test/support/dense_navigation_reference.hpp) on seeded simulated runs, its Jacobians against
// central differences, and the float filter against the double one (the edges: angle wrap,
// time, settings: navigation_edges_test.cpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "dense_navigation_reference.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "matrix_testing.hpp"
#include "navigation_simulation.hpp"

namespace {

using namespace jaia_aie;
using jaia_aie::nav_testing::Faults;
using jaia_aie::nav_testing::Scenario;
using jaia_aie::reference::DenseNavigationFilter;
using jaia_aie::testing::MatricesNear;
using jaia_aie::testing::MatricesNearNormwise;
using jaia_aie::testing::NormwiseRelativeError;

// The two implementations differ only in the order of operations (row operations and a rank-M
// Joseph product against full matrix products), in a contractive filter: measured differences
// are ~1e-13. 1e-9 is the bar and still catches any difference in the model.
constexpr double kAgreement = 1e-9;

/// The header filter's state restricted to the dense filter's states, with its heading replaced
/// by the dense one plus the wrapped difference, so a heading on either side of ±π compares as
/// the small difference it is.
Eigen::VectorXd comparable(const Eigen::VectorXd& full, const Eigen::VectorXd& expected,
                           const std::vector<int>& states) {
  Eigen::VectorXd out = full(states);
  const Eigen::VectorXd& actual = out;
  out(kNavHeading) = expected(kNavHeading) + wrap_pi(actual(kNavHeading) - expected(kNavHeading));
  return out;
}

/// The header filter's counts per sensor at the end of the run (to prove the paths ran).
using SensorCounts = std::array<NavigationSensorCounts, kNavigationSensors>;

/// A rudder command for the yaw-rate noise schedule, given to both filters before each
/// prediction (none, or NaN at that time: nothing is given).
using Command = double (*)(double time);

void expect_matches_dense(const Scenario& scenario, const NavigationSettings<double>& settings,
                          SensorCounts& counts, Command command = nullptr) {
  NavigationFilter<double> filter(settings);
  DenseNavigationFilter dense(settings);
  const std::vector<int>& states = dense.states();
  jaia_aie::testing::RunErrorTracker position("position"), heading("heading"),
      speed("speed, yaw rate"), current("current"), biases("biases"), nis("nis");
  double worst_covariance = 0.0;
  std::vector<NavigationFilter<double>::Record> records;
  std::vector<reference::DenseRecord> dense_records;
  for (std::size_t i = 0; i < scenario.events.size(); ++i) {
    const nav_testing::Event& e = scenario.events[i];
    if (command && std::isfinite(command(e.time))) {
      ASSERT_TRUE(filter.set_yaw_command(command(e.time)).ok());
      dense.set_yaw_command(command(e.time));
    }
    Status predicted = filter.predict_to(e.time);
    predicted.bits &= ~static_cast<std::uint32_t>(kNavigationDiverged);  // a modelled recovery
    ASSERT_TRUE(predicted.ok());
    ASSERT_TRUE(dense.predict_to(e.time));
    nav_testing::feed(filter, e);
    nav_testing::feed(dense, e);
    const Eigen::VectorXd x = comparable(filter.state(), dense.x, states);
    position.update(x.head<2>(), dense.x.head(2), static_cast<long>(i));
    heading.update(x.segment<1>(kNavHeading), dense.x.segment(kNavHeading, 1),
                   static_cast<long>(i));
    speed.update(x.segment<2>(kNavSpeed), dense.x.segment(kNavSpeed, 2), static_cast<long>(i));
    current.update(x.segment<2>(kNavCurrentNorth), dense.x.segment(kNavCurrentNorth, 2),
                   static_cast<long>(i));
    if (dense.size() > kNavGpsBiasNorth)
      biases.update(x.tail(dense.size() - kNavGpsBiasNorth),
                    dense.x.tail(dense.size() - kNavGpsBiasNorth), static_cast<long>(i));
    const int sensor = static_cast<int>(e.kind) - 1;
    if (sensor >= 0 && std::isfinite(e.a))
      nis.update(filter.nis(static_cast<NavigationSensor>(sensor)), dense.last_nis[sensor],
                 static_cast<long>(i));
    worst_covariance = std::max(
        worst_covariance,
        NormwiseRelativeError(Eigen::MatrixXd(filter.covariance()(states, states)), dense.P));
    if (nav_testing::last_at_its_time(scenario, i)) {
      records.push_back(filter.record());
      dense_records.push_back(reference::dense_record(dense));
    }
  }
  EXPECT_TRUE(position.check(kAgreement));
  EXPECT_TRUE(heading.check(kAgreement));
  EXPECT_TRUE(speed.check(kAgreement));
  EXPECT_TRUE(current.check(kAgreement));
  if (dense.size() > kNavGpsBiasNorth) {
    EXPECT_TRUE(biases.check(kAgreement));
  }
  EXPECT_TRUE(nis.check(kAgreement));
  EXPECT_LE(worst_covariance, kAgreement);
  EXPECT_EQ(filter.divergences(), dense.divergences);
  std::printf(
      "relative differences (%d states): position %.2e heading %.2e speed %.2e current %.2e "
      "biases %.2e nis %.2e covariance %.2e\n",
      dense.size(), position.relative_error(), heading.relative_error(), speed.relative_error(),
      current.relative_error(), biases.relative_error(), nis.relative_error(), worst_covariance);
  std::printf(
      "gps fused %lld rejected %lld resets %lld skipped %lld; heading rejected %lld "
      "resets %lld; sog skipped %lld; cog skipped %lld\n",
      filter.counts(kSensorGps).fused, filter.counts(kSensorGps).rejected,
      filter.counts(kSensorGps).resets, filter.counts(kSensorGps).skipped,
      filter.counts(kSensorHeading).rejected, filter.counts(kSensorHeading).resets,
      filter.counts(kSensorSog).skipped, filter.counts(kSensorCog).skipped);
  counts = {filter.counts(kSensorGps), filter.counts(kSensorHeading), filter.counts(kSensorSog),
            filter.counts(kSensorCog), filter.counts(kSensorVelocity)};

  std::vector<SmoothedEstimate<double, NavigationFilter<double>::kStates>> smoothed(records.size());
  const Status status = rts_smooth(records.data(), records.size(), smoothed.data());
  EXPECT_TRUE(status.ok()) << status.bits;
  std::vector<Eigen::VectorXd> xs;
  std::vector<Eigen::MatrixXd> Ps;
  reference::dense_rts(dense_records, xs, Ps);
  jaia_aie::testing::RunErrorTracker smoothed_state("smoothed state");
  double worst_smoothed_covariance = 0.0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    smoothed_state.update(comparable(smoothed[k].state, xs[k], states), xs[k],
                          static_cast<long>(k));
    worst_smoothed_covariance = std::max(
        worst_smoothed_covariance,
        NormwiseRelativeError(Eigen::MatrixXd(smoothed[k].covariance(states, states)), Ps[k]));
  }
  // The backward pass multiplies by gains C_k with |C| ≲ 1: the forward differences carry over
  // without growth (measured ~1e-12).
  EXPECT_TRUE(smoothed_state.check(kAgreement));
  EXPECT_LE(worst_smoothed_covariance, kAgreement);
  std::printf("smoothed: state %.2e covariance %.2e\n", smoothed_state.relative_error(),
              worst_smoothed_covariance);
}

// The default settings: driven by inputs, with the GPS bias.
TEST(NavigationFilter, MatchesDenseReferenceDrivenByInputs) {
  const Scenario s = nav_testing::simulate(11, 600.0, Faults{}, 0.01, 0.0025, 2.5e-5);
  SensorCounts counts;
  expect_matches_dense(s, default_navigation_settings<double>(InputSource::kAie), counts);
  EXPECT_GT(counts[kSensorSog].fused, 500);
  EXPECT_GT(counts[kSensorCog].fused, 500);
}

// Without the GPS bias (the inert states must change nothing) and without inputs.
TEST(NavigationFilter, MatchesDenseReferenceWithoutBiases) {
  const Scenario s = nav_testing::simulate(14, 300.0, Faults{}, 0.01, 0.0025, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.gps_bias = false;
  SensorCounts counts;
  expect_matches_dense(s, settings, counts);
  EXPECT_GT(counts[kSensorGps].fused, 250);
}

// The yaw-rate noise scheduled by a rudder command that sweeps through zero, the quadratic part
// and saturation (|c| up to 1.5 full_command), in the kinematic filter; no command for the first
// 30 s (the unscheduled yaw.process_noise).
TEST(NavigationFilter, MatchesDenseReferenceWithScheduledYawNoise) {
  const Scenario s = nav_testing::simulate(15, 300.0, Faults{}, 0.01, 0.0025, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.yaw_noise_schedule = {true, 0.02, 0.3, 50.0};
  SensorCounts counts;
  expect_matches_dense(s, settings, counts, [](double t) {
    return t < 30.0 ? std::numeric_limits<double>::quiet_NaN() : 75.0 * std::sin(0.05 * t);
  });
  EXPECT_GT(counts[kSensorGps].fused, 250);
}

// Faults exercise the gates, the resets and the skipped samples in both implementations.
TEST(NavigationFilter, MatchesDenseReferenceKinematicWithBiasAndFaults) {
  Faults faults;
  faults.gps_jump_start = 100.0;
  faults.gps_jump_end = 120.0;
  faults.gps_outage_start = 200.0;
  faults.gps_outage_end = 260.0;
  faults.compass_stuck_start = 300.0;
  faults.compass_stuck_end = 330.0;
  faults.still_until = 20.0;
  const Scenario s = nav_testing::simulate(12, 400.0, faults, 0.04, 0.01, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.compass_bias = true;  // both biases: all ten states
  SensorCounts counts;
  expect_matches_dense(s, settings, counts);
  EXPECT_GE(counts[kSensorGps].rejected, 4);
  EXPECT_GE(counts[kSensorGps].resets, 1);
  EXPECT_GE(counts[kSensorGps].skipped, 50);  // the outage
  EXPECT_GE(counts[kSensorHeading].rejected, 1);
  EXPECT_GE(counts[kSensorCog].skipped, 20);  // the still start
}

// Both biases (all ten states) with the ground velocity fused as one vector, a true crab (sway
// 0.15 m/s, which the filter does not model) and compass bias, and a GPS jump and outage for
// the gates and the velocity's skipped samples.
TEST(NavigationFilter, MatchesDenseReferenceWithVelocityVector) {
  Faults faults;
  faults.velocity_vector = true;
  faults.sway_mps = 0.15;
  faults.compass_bias_rad = 1.5 * kRadiansPerDegree;
  faults.gps_jump_start = 100.0;
  faults.gps_jump_end = 120.0;
  faults.gps_outage_start = 200.0;
  faults.gps_outage_end = 230.0;
  faults.still_until = 20.0;
  const Scenario s = nav_testing::simulate(16, 300.0, faults, 0.04, 0.01, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.compass_bias = true;
  SensorCounts counts;
  expect_matches_dense(s, settings, counts);
  EXPECT_GT(counts[kSensorVelocity].fused, 200);
  EXPECT_GE(counts[kSensorVelocity].skipped, 25);  // the outage
  EXPECT_GE(counts[kSensorGps].resets, 1);
}

// The sway noise (the ground velocity's white acceleration across the heading, through the
// currents' 2×2 block, off by default) against the dense transcription's Q: a true sway of
// 0.15 m/s and the velocity vector, the kinematic filter with both biases.
TEST(NavigationFilter, MatchesDenseReferenceWithSwayNoise) {
  Faults faults;
  faults.velocity_vector = true;
  faults.sway_mps = 0.15;
  const Scenario s = nav_testing::simulate(17, 300.0, faults, 0.04, 0.01, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.compass_bias = true;
  settings.sway_noise = 0.02;
  SensorCounts counts;
  expect_matches_dense(s, settings, counts);
  EXPECT_GT(counts[kSensorVelocity].fused, 250);  // 1 Hz over 300 s
}

// A filter started spinning at 4 rad/s (beyond max_yaw_rate, 2.88 rad/s) diverges at its
// first prediction; both implementations restart ψ and r the same way, fuse the next compass
// reading ungated and then agree on the rest of the run (the recovery is part of the model).
TEST(NavigationFilter, MatchesDenseReferenceThroughADivergence) {
  const Scenario s = nav_testing::simulate(17, 120.0, Faults{}, 0.04, 0.01, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.x0(kNavYawRate) = 4.0;
  settings.P0_diagonal(kNavYawRate) = 1e-6;
  SensorCounts counts;
  expect_matches_dense(s, settings, counts);
  NavigationFilter<double> filter(settings);
  Status status;
  for (const nav_testing::Event& e : s.events) {
    status.bits |= filter.predict_to(e.time).bits;
    nav_testing::feed(filter, e);
  }
  EXPECT_TRUE(status.has(kNavigationDiverged));
  EXPECT_EQ(filter.divergences(), 1);
}

// F of one sub-step against central differences of the dense propagation, at a state near ±π
// with a driven yaw channel (so the input term of the mid-step heading is exercised).
TEST(NavigationJacobians, TransitionMatchesCentralDifferences) {
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kAie);
  settings.compass_bias = true;
  DenseNavigationFilter dense(settings);
  dense.set_inputs(0.8, -0.3);
  Eigen::VectorXd x(10);
  x << 10.0, -5.0, kPi<double> - 0.02, 1.4, 0.07, 0.2, -0.1, 0.8, -1.1, 0.01;
  const double h = 0.25, step = 1e-6;
  const Eigen::MatrixXd F = dense.jacobian(x, h);
  Eigen::MatrixXd numeric(10, 10);
  for (int j = 0; j < 10; ++j) {
    Eigen::VectorXd plus = x, minus = x;
    plus(j) += step;
    minus(j) -= step;
    Eigen::VectorXd d = dense.propagate(plus, h) - dense.propagate(minus, h);
    d(kNavHeading) = wrap_pi(d(kNavHeading));
    numeric.col(j) = d / (2.0 * step);
  }
  // Central differences: truncation ~step² |f'''| and round-off ~1e-16 |f| / step ≈ 1e-9.
  EXPECT_TRUE(MatricesNear(F, numeric, 1e-7, 1e-8));
}

TEST(NavigationJacobians, GroundVelocityMeasurementsMatchCentralDifferences) {
  DenseNavigationFilter dense(default_navigation_settings<double>(InputSource::kAie));
  Eigen::VectorXd x(9);
  x << 0.0, 0.0, -0.3, 1.2, 0.0, 0.3, -0.2, 0.5, -0.4;
  dense.x = x;
  const Eigen::MatrixXd G = dense.ground_velocity_jacobian();
  const double step = 1e-6;
  for (int j = 0; j < 9; ++j) {
    auto velocity = [&](double delta) {
      Eigen::VectorXd y = x;
      y(j) += delta;
      return Eigen::Vector2d(y(kNavSpeed) * std::cos(y(kNavHeading)) + y(kNavCurrentNorth),
                             y(kNavSpeed) * std::sin(y(kNavHeading)) + y(kNavCurrentEast));
    };
    const Eigen::Vector2d numeric = (velocity(step) - velocity(-step)) / (2.0 * step);
    EXPECT_TRUE(MatricesNear(G.col(j), numeric, 1e-7, 1e-9)) << "column " << j;
  }
}

// The float filter on the same run as the double one: float's 6e-8 round-off on positions of
// ~100 m is ~1e-5 m per operation, forgotten at the fixes' rate; 0.05 m and 0.05° are hundreds
// of times that, and far below the estimate's own uncertainty (~0.3 m, ~0.5°).
TEST(NavigationFilter, FloatTracksDouble) {
  const Scenario s = nav_testing::simulate(13, 300.0, Faults{}, 0.01, 0.0025, 2.5e-5);
  NavigationFilter<double> d(default_navigation_settings<double>(InputSource::kAie));
  NavigationFilter<float> f(default_navigation_settings<float>(InputSource::kAie));
  double worst_position = 0.0, worst_heading = 0.0;
  for (const nav_testing::Event& e : s.events) {
    d.predict_to(e.time);
    f.predict_to(e.time);
    nav_testing::feed(d, e);
    const float a = static_cast<float>(e.a), b = static_cast<float>(e.b);
    const float va = static_cast<float>(e.variance_a), vb = static_cast<float>(e.variance_b);
    switch (e.kind) {
      case nav_testing::kInputEvent:
        f.set_inputs(a, b);
        break;
      case nav_testing::kGpsEvent:
        f.fuse_gps(a, b, va, vb);
        break;
      case nav_testing::kHeadingEvent:
        f.fuse_heading(a, va);
        break;
      case nav_testing::kSogEvent:
        f.fuse_speed_over_ground(a, va);
        break;
      case nav_testing::kCogEvent:
        f.fuse_course_over_ground(a, va);
        break;
      case nav_testing::kVelocityEvent:
        f.fuse_ground_velocity(a, b, va);
        break;
    }
    const Eigen::VectorXd x = f.state().cast<double>();
    worst_position = std::max(worst_position, std::hypot(x(kNavNorth) - d.state()(kNavNorth),
                                                         x(kNavEast) - d.state()(kNavEast)));
    worst_heading =
        std::max(worst_heading, std::fabs(wrap_pi(x(kNavHeading) - d.state()(kNavHeading))));
  }
  EXPECT_LT(worst_position, 0.05);
  EXPECT_LT(worst_heading * kDegreesPerRadian, 0.05);
  std::printf("float vs double: %.2e m, %.2e deg\n", worst_position,
              worst_heading * kDegreesPerRadian);
}

}  // namespace
