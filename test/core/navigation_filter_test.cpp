// The navigation filter and its RTS smoother against the dense transcription
// (test/support/dense_navigation_reference.hpp) on seeded simulated runs, its Jacobians against
// central differences, angle wrap in every path, time handling and settings validation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "dense_navigation_reference.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "matrix_testing.hpp"
#include "navigation_simulation.hpp"

// Every member compiles for every scalar (the biases are run-time switches: one size).
template class jaia_aie::NavigationFilter<float>;
template class jaia_aie::NavigationFilter<long double>;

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

void expect_matches_dense(const Scenario& scenario, const NavigationSettings<double>& settings,
                          SensorCounts& counts) {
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
    ASSERT_TRUE(filter.predict_to(e.time).ok());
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
            filter.counts(kSensorCog)};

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

// F of one sub-step against central differences of the dense propagation, at a state near ±π
// with a driven yaw channel (so the input term of the mid-step heading is exercised).
TEST(NavigationJacobians, TransitionMatchesCentralDifferences) {
  NavigationSettings<double> settings = default_navigation_settings<double>();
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
  DenseNavigationFilter dense(default_navigation_settings<double>());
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
  NavigationFilter<double> d(default_navigation_settings<double>());
  NavigationFilter<float> f(default_navigation_settings<float>());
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

// ---- Angle wrap in every path ----

NavigationFilter<double> filter_at(double heading_rad, double speed, double yaw_rate) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.x0(kNavHeading) = heading_rad;
  s.x0(kNavSpeed) = speed;
  s.x0(kNavYawRate) = yaw_rate;
  s.x0(kNavCurrentNorth) = s.x0(kNavCurrentEast) = 0.0;
  s.P0_diagonal(kNavHeading) = 0.01;
  s.P0_diagonal(kNavSpeed) = 0.01;
  s.P0_diagonal(kNavCurrentNorth) = s.P0_diagonal(kNavCurrentEast) = 1e-4;
  NavigationFilter<double> f(s);
  f.predict_to(0.0);
  return f;
}

TEST(NavigationAngles, HeadingInnovationWrapsAcrossPi) {
  NavigationFilter<double> f = filter_at(kPi<double> - 0.01, 0.0, 0.0);
  // Initialise the heading channel first (the first reading re-initialises ψ), then a reading
  // 0.02 rad clockwise across the seam: innovation +0.02, not −2π + 0.02.
  ASSERT_TRUE(f.fuse_heading(kPi<double> - 0.01, 1e-4).ok());
  const Status s = f.fuse_heading(-kPi<double> + 0.01, 1e-4);
  EXPECT_TRUE(s.ok()) << s.bits;
  EXPECT_NEAR(f.innovation(kSensorHeading)(0), 0.02, 1e-12);
  // Two equal-weight readings: the estimate is half-way, i.e. exactly on the seam (±π).
  EXPECT_NEAR(std::fabs(f.state()(kNavHeading)), kPi<double>, 1e-4);
  EXPECT_LE(f.state()(kNavHeading), kPi<double>);
  EXPECT_GT(f.state()(kNavHeading), -kPi<double>);
}

TEST(NavigationAngles, CourseInnovationWrapsAcrossNorth) {
  // Heading 359°, moving at 2 m/s; a course of 1° is 2° clockwise.
  NavigationFilter<double> f = filter_at(-kRadiansPerDegree, 2.0, 0.0);
  const Status s = f.fuse_course_over_ground(kRadiansPerDegree, 1e-4);
  EXPECT_TRUE(s.ok()) << s.bits;
  EXPECT_NEAR(f.innovation(kSensorCog)(0), 2.0 * kRadiansPerDegree, 1e-12);
  EXPECT_GT(f.state()(kNavHeading), -kRadiansPerDegree);  // moved clockwise, towards 0
  // And given as 361° (outside [0, 2π)): the same innovation.
  NavigationFilter<double> g = filter_at(-kRadiansPerDegree, 2.0, 0.0);
  g.fuse_course_over_ground(361.0 * kRadiansPerDegree, 1e-4);
  EXPECT_NEAR(g.innovation(kSensorCog)(0), 2.0 * kRadiansPerDegree, 1e-12);
}

TEST(NavigationAngles, PredictionWrapsAcrossPi) {
  NavigationFilter<double> f = filter_at(kPi<double> - 0.01, 1.0, 0.1);
  ASSERT_TRUE(f.predict_to(0.5).ok());
  // ψ' = r = 0.1 (no drag for the kinematic model): π − 0.01 + 0.05 wraps to −π + 0.04.
  EXPECT_NEAR(f.state()(kNavHeading), -kPi<double> + 0.04, 1e-12);
  // Heading south-ish: north decreases.
  EXPECT_LT(f.state()(kNavNorth), -0.49);
}

TEST(NavigationAngles, SmootherWrapsAcrossPi) {
  // A steady turn across the seam: the smoothed heading must step by ~r dt between records,
  // never by ~2π (the unwrapped difference would pull the estimate to the far side).
  NavigationFilter<double> f = filter_at(kPi<double> - 0.05, 1.0, 0.1);
  std::vector<NavigationFilter<double>::Record> records;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    f.predict_to(t);
    f.fuse_heading(wrap_pi(kPi<double> - 0.05 + 0.1 * t), 1e-4);
    records.push_back(f.record());
  }
  std::vector<SmoothedEstimate<double, kNavMaxStates>> smoothed(records.size());
  ASSERT_TRUE(rts_smooth(records.data(), records.size(), smoothed.data()).ok());
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    const double expected = wrap_pi(kPi<double> - 0.05 + 0.01 * static_cast<double>(k));
    EXPECT_NEAR(wrap_pi(smoothed[k].state(kNavHeading) - expected), 0.0, 2e-3) << k;
    EXPECT_LE(std::fabs(smoothed[k].state(kNavHeading)), kPi<double>);
  }
}

// ---- Time ----

TEST(NavigationTime, DuplicatedBackwardsAndLongGaps) {
  NavigationFilter<double> f = filter_at(0.3, 1.0, 0.02);
  ASSERT_TRUE(f.predict_to(1.0).ok());
  const Eigen::VectorXd x = f.state();
  const Eigen::MatrixXd P = f.covariance();
  // Duplicated timestamp: no prediction at all (bit-identical).
  EXPECT_EQ(f.predict_to(1.0).bits, 0u);
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  // Backwards and non-finite: reported, nothing changes.
  EXPECT_TRUE(f.predict_to(0.5).has(kTimeWentBackwards));
  EXPECT_TRUE(f.predict_to(std::numeric_limits<double>::quiet_NaN()).has(kTimeWentBackwards));
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  EXPECT_TRUE(MatricesNear(f.covariance(), P, 0.0));
  EXPECT_EQ(f.time(), 1.0);
  // A 10⁶ s gap is max_substeps sub-steps (bounded work), and matches the dense filter's.
  DenseNavigationFilter dense(f.settings());
  dense.x = f.state()(dense.states());
  dense.P = f.covariance()(dense.states(), dense.states());
  dense.predict_to(1.0);
  ASSERT_TRUE(f.predict_to(1e6 + 1.0).ok());
  dense.predict_to(1e6 + 1.0);
  EXPECT_TRUE(MatricesNearNormwise(comparable(f.state(), dense.x, dense.states()), dense.x, 1e-12));
  EXPECT_TRUE(MatricesNearNormwise(Eigen::MatrixXd(f.covariance()(dense.states(), dense.states())),
                                   dense.P, 1e-12));
}

TEST(NavigationTime, NonFiniteAndInvalidMeasurementsAreNotFused) {
  NavigationFilter<double> f = filter_at(0.3, 1.0, 0.0);
  const Eigen::VectorXd x = f.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(f.fuse_gps(nan, 1.0, 1.0, 1.0).has(kNoMeasurement));
  EXPECT_TRUE(f.fuse_heading(nan, 1e-4).has(kNoMeasurement));
  EXPECT_TRUE(f.fuse_gps(1.0, 1.0, 0.0, 1.0).has(kInvalidMeasurementVariance));
  EXPECT_TRUE(f.fuse_heading(0.3, -1.0).has(kInvalidMeasurementVariance));
  EXPECT_TRUE(f.set_inputs(nan, 0.0).has(kNonFiniteInput));
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  EXPECT_EQ(f.counts(kSensorGps).skipped, 1);
  EXPECT_EQ(f.counts(kSensorGps).fused, 0);
}

// ---- Settings ----

TEST(NavigationValidation, CreateReportsAndConstructorThrows) {
  const NavigationSettings<double> good = default_navigation_settings<double>();
  Validation v;
  EXPECT_TRUE(NavigationFilter<double>::create(good, &v).has_value());
  EXPECT_TRUE(v.ok());
  auto expect_invalid = [](const NavigationSettings<double>& s, const char* key) {
    Validation out;
    EXPECT_FALSE(NavigationFilter<double>::create(s, &out).has_value()) << key;
    ASSERT_FALSE(out.ok()) << key;
    EXPECT_NE(std::strstr(out.error, key), nullptr) << out.error;
    EXPECT_THROW(NavigationFilter<double>{s}, std::invalid_argument) << key;
  };
  NavigationSettings<double> s = good;
  s.speed.a = -1.0;
  expect_invalid(s, "speed.a");
  s = good;
  s.yaw.process_noise = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "yaw.process_noise");
  s = good;
  s.P0_diagonal(kNavCurrentEast) = 0.0;
  expect_invalid(s, "P0_diagonal");
  s = good;
  s.gps.threshold = 0.0;
  expect_invalid(s, "threshold");
  s = good;
  s.max_substeps = 0;
  expect_invalid(s, "max_substeps");
  s = good;
  s.min_course_speed = -0.1;
  expect_invalid(s, "min_course_speed");
  // A kinematic channel ignores a and b.
  s = good;
  s.speed.source = InputSource::kNone;
  s.speed.a = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(NavigationFilter<double>::create(s).has_value());
}

TEST(NavigationStatus, BitNamesAreUniqueAndSnakeCase) {
  std::set<std::uint32_t> bits;
  std::set<std::string> names;
  for (const auto& [bit, name] : kStatusBitNames) {
    EXPECT_TRUE(bits.insert(bit).second) << name;
    EXPECT_TRUE(names.insert(name).second) << name;
    for (const char* c = name; *c != '\0'; ++c) EXPECT_TRUE(*c == '_' || std::islower(*c)) << name;
  }
}

}  // namespace
