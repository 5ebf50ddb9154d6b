// The navigation filter's behaviour at the edges: angle wrap in every path (filter and smoother),
// time handling (duplicates, backwards, gaps, non-finite inputs), settings validation, the
// status bit names and the transition's sparsity pattern. The dense-reference comparisons are in
// navigation_filter_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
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

namespace {

using namespace jaia_aie;
using jaia_aie::reference::DenseNavigationFilter;
using jaia_aie::testing::MatricesNear;
using jaia_aie::testing::MatricesNearNormwise;

// ---- The transition's pattern (navigation_model.hpp's structured product relies on it) ----

// Driven inputs, both biases on, a turning state and predictions of 1 to 40 sub-steps: every
// entry of Φ outside kNavTransitionPattern stays exactly the identity's (the sub-step Jacobians
// only add rows inside it), and the structured P Φᵀ agrees with the dense (Φ P)ᵀ to round-off
// (~10 ε relative: the same products summed in another order).
TEST(NavigationTransition, KeepsThePatternTheStructuredProductUses) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kAie);
  s.gps_bias = true;
  s.compass_bias = true;
  s.x0(kNavSpeed) = 1.5;
  s.x0(kNavYawRate) = 0.3;
  NavigationFilter<double> f(s);
  f.set_inputs(0.8, -0.4);
  f.predict_to(0.0);
  bool allowed[kNavMaxStates][kNavMaxStates] = {};
  for (const detail::NavigationTransitionEntry& e : detail::kNavTransitionPattern)
    allowed[e.row][e.column] = true;
  double t = 0.0;
  for (const double dt : {0.1, 0.25, 0.6, 3.0, 10.0}) {
    t += dt;
    f.predict_to(t);
    f.fuse_heading(f.state()(kNavHeading) + 0.01, 3e-4);
    const NavigationFilter<double>::Matrix& phi = f.transition();
    for (int i = 0; i < kNavMaxStates; ++i)
      for (int j = 0; j < kNavMaxStates; ++j)
        if (!allowed[i][j])
          EXPECT_EQ(phi(i, j), i == j ? 1.0 : 0.0) << "dt " << dt << " at " << i << ", " << j;
    EXPECT_NE(phi(kNavNorth, kNavHeading), 0.0);
    const NavigationFilter<double>::Matrix& P = f.covariance();
    const NavigationFilter<double>::Matrix dense = (phi * P).transpose();
    const NavigationFilter<double>::Matrix structured =
        detail::covariance_times_transition_transposed<double, kNavMaxStates>(phi, P);
    EXPECT_LE((structured - dense).norm(), 1e-14 * phi.norm() * P.norm()) << "dt " << dt;
  }
}

/// Both bias states on, initialised at t = 0 by a first fix and heading.
NavigationFilter<double> initialised_biased_filter() {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.gps_bias = true;
  s.compass_bias = true;
  NavigationFilter<double> f(s);
  f.predict_to(0.0);
  f.fuse_gps(1.0, 2.0, 2.25, 2.25);
  f.fuse_heading(0.3, 3e-4);
  return f;
}

// Each record's factor reproduces its updates' change, filtered − predicted = −W Wᵀ, to
// round-off of P (the Joseph form equals P − K S Kᵀ only in exact arithmetic): with one to five
// measurements at one time (heading; GPS; heading + GPS + SOG + COG), and rank −1 (the dense
// change) where a state was re-initialised (the first fix and heading) or a duplicated time
// needs more than kNavMaxChangeRank columns.
TEST(NavigationRecordChange, FactorReproducesTheUpdatesChange) {
  NavigationFilter<double> f = initialised_biased_filter();
  EXPECT_EQ(f.record().change_rank, -1);  // the first fix and heading re-initialise
  int ranks_seen[kNavMaxChangeRank + 1] = {};
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.1 * k;
    f.predict_to(t);
    f.fuse_heading(0.3 + 0.1 * t + 0.01 * std::sin(3.0 * k), 3e-4);
    if (k % 2 == 0) f.fuse_gps(1.0 + 1.5 * t, 2.0 + 0.5 * t + std::cos(k), 2.25, 2.25);
    if (k % 4 == 0) {
      f.fuse_speed_over_ground(1.58, 0.0025);
      f.fuse_course_over_ground(0.32, 0.001);
    }
    const NavigationFilter<double>::Record r = f.record();
    ASSERT_GE(r.change_rank, 1) << k;
    ++ranks_seen[r.change_rank];
    NavigationFilter<double>::Matrix reconstructed = r.predicted_cov();
    for (int c = 0; c < r.change_rank; ++c)
      reconstructed.noalias() -= r.change_column(c) * r.change_column(c).transpose();
    EXPECT_LE((reconstructed - r.filtered_cov()).norm(), 1e-13 * r.predicted_cov().norm()) << k;
  }
  EXPECT_GT(ranks_seen[1], 0);  // heading only
  EXPECT_GT(ranks_seen[3], 0);  // heading + GPS
  EXPECT_GT(ranks_seen[5], 0);  // all four sensors
  // A duplicated time keeps adding columns: one more fix (where the filter expects it, so the
  // gate passes it) needs 5 + 2 > kNavMaxChangeRank.
  NavigationFilter<double>::Vector2 fix;
  NavigationFilter<double>::Matrix2 fix_covariance;
  f.predicted_fix(fix, fix_covariance);
  ASSERT_EQ(f.fuse_gps(fix(0), fix(1), 2.25, 2.25).bits, 0u);
  EXPECT_EQ(f.record().change_rank, -1);
  f.predict_to(20.1);  // a new time starts a new factor
  EXPECT_EQ(f.record().change_rank, 0);
}

/// The whitened directions and innovations against the update written out from S: for a
/// compass update (H = e_ψ + e_b, S = H P⁻ Hᵀ + R) V Vᵀ = Hᵀ S⁻¹ H and W = P⁻ V; for every
/// record the correction is Σ W_c e_c over the updates, sequential or not.
TEST(NavigationRecordChange, WhitenedDirectionsGiveTheGainAndTheCorrection) {
  NavigationFilter<double> f = initialised_biased_filter();
  using Vector = NavigationFilter<double>::Vector;
  using Matrix = NavigationFilter<double>::Matrix;
  for (int k = 1; k <= 80; ++k) {
    const double t = 0.1 * k;
    f.predict_to(t);
    f.fuse_heading(0.3 + 0.1 * t + 0.01 * std::sin(3.0 * k), 3e-4);
    if (k % 2 == 0) f.fuse_gps(1.0 + 1.5 * t, 2.0 + 0.5 * t + std::cos(k), 2.25, 2.25);
    const NavigationFilter<double>::Record r = f.record();
    ASSERT_EQ(r.change_rank, k % 2 == 0 ? 3 : 1) << k;
    EXPECT_TRUE(r.change_update_start[0]) << k;  // the compass, then the fix's two columns
    if (r.change_rank == 3) {
      EXPECT_TRUE(r.change_update_start[1]) << k;
      EXPECT_FALSE(r.change_update_start[2]) << k;
    }
    Vector correction = r.filtered_state() - r.predicted_state();
    correction(kNavHeading) = wrap_pi(correction(kNavHeading));
    Vector sum = Vector::Zero();
    for (int c = 0; c < r.change_rank; ++c) sum += r.change_column(c) * r.change_innovation[c];
    // Both are K ν summed in another order: round-off of the largest term (~1e-16 of it).
    EXPECT_LE((sum - correction).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + correction.norm())) << k;

    // The compass update is the first, from the prediction.
    Vector H = Vector::Zero();
    H(kNavHeading) = H(kNavCompassBias) = 1.0;
    const Matrix& prior = r.predicted_cov();
    const double S = H.dot(prior * H) + 3e-4;
    const Vector v = r.change_direction_column(0);
    EXPECT_LE((v * v.transpose() - H * H.transpose() / S).cwiseAbs().maxCoeff(), 1e-12 / S) << k;
    EXPECT_LE((prior * v - r.change_column(0)).cwiseAbs().maxCoeff(),
              1e-12 * r.change_column(0).norm())
        << k;
  }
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

// ---- A divergence and the smoother ----

// A divergence (here at the first prediction: a confident x0 of 4 rad/s, beyond max_yaw_rate)
// restarts the heading and the yaw rate in the record as well: the prediction's covariance
// re-initialised for them, their rows of Φ zero, so the smoother's gain has zero columns there
// and carries nothing of the runaway back (NavigationFilter.MatchesDenseReferenceThroughADivergence
// checks the smoothed estimates against the dense reference's RTS, which restarts them too).
// Every other state's prediction is untouched.
TEST(NavigationDivergence, TheRecordRestartsTheHeadingForTheSmoother) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.x0(kNavYawRate) = 4.0;
  s.P0_diagonal(kNavYawRate) = 1e-6;
  NavigationFilter<double> f(s);
  ASSERT_TRUE(f.predict_to(0.0).ok());
  f.fuse_gps(0.0, 0.0, 2.25, 2.25);
  f.fuse_heading(0.0, 3e-4);
  const NavigationFilter<double>::Record before = f.record();
  ASSERT_TRUE(f.predict_to(0.5).has(kNavigationDiverged));
  const NavigationFilter<double>::Record r = f.record();
  EXPECT_EQ(r.change_rank, -1);
  for (int state = 0; state < kNavMaxStates; ++state) {
    const bool restarted = state == kNavHeading || state == kNavYawRate;
    for (int other = 0; other < kNavMaxStates; ++other) {
      if (restarted || other == kNavHeading || other == kNavYawRate) {
        EXPECT_EQ(r.predicted_cov()(state, other), state == other ? s.P0_diagonal(state) : 0.0)
            << state << ", " << other;
      }
      if (restarted) EXPECT_EQ(r.transition_matrix()(state, other), 0.0) << state << ", " << other;
    }
  }
  EXPECT_EQ(r.predicted_state()(kNavYawRate), 4.0);  // the runaway, no longer read by the gain
  // So the smoothed heading before the divergence is the filtered one.
  SmoothedEstimate<double, kNavMaxStates> next = rts_start(r), out;
  ASSERT_TRUE(rts_step(before, r, next, out).ok());
  EXPECT_EQ(out.state(kNavHeading), before.filtered_state()(kNavHeading));
  EXPECT_EQ(out.state(kNavYawRate), before.filtered_state()(kNavYawRate));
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
  const NavigationSettings<double> good = default_navigation_settings<double>(InputSource::kAie);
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
  s = good;
  s.yaw_noise_schedule = {true, 0.02, 0.3, 0.0};
  expect_invalid(s, "full_command");
  s.yaw_noise_schedule = {true, 0.02, -0.1, 50.0};
  expect_invalid(s, "full_noise");
  s.yaw_noise_schedule = {true, std::numeric_limits<double>::quiet_NaN(), 0.3, 50.0};
  expect_invalid(s, "quiet_noise");
  // A kinematic channel ignores a and b; a schedule that is off is not read.
  s = good;
  s.speed.source = InputSource::kNone;
  s.speed.a = std::numeric_limits<double>::quiet_NaN();
  s.yaw_noise_schedule = {false, -1.0, -1.0, 0.0};
  EXPECT_TRUE(NavigationFilter<double>::create(s).has_value());
}

// The yaw rate's variance grows by q_r(c) h over one prediction of a random-walk yaw rate (its
// row of F is the identity's), with q_r(c) = q₀ + (q₁ − q₀) min(1, (c / c₁)²): written out here
// for q₀ = 0.02, q₁ = 0.3, c₁ = 50, and yaw.process_noise = 0.1 until a command is given.
TEST(NavigationYawNoiseSchedule, VarianceGrowsByTheScheduledIntensity) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.yaw.process_noise = 0.1;
  s.yaw_noise_schedule = {true, 0.02, 0.3, 50.0};
  const double h = 0.1;  // one sub-step (max_substep_s 0.25)
  auto growth = [&](const NavigationSettings<double>& settings, double command) {
    NavigationFilter<double> f(settings);
    f.predict_to(0.0);
    if (std::isfinite(command)) EXPECT_TRUE(f.set_yaw_command(command).ok());
    const double before = f.covariance()(kNavYawRate, kNavYawRate);
    f.predict_to(h);
    return f.covariance()(kNavYawRate, kNavYawRate) - before;
  };
  // Differences of entries of O(0.01): their round-off is ~1e-17.
  constexpr double kTolerance = 1e-15;
  EXPECT_NEAR(growth(s, std::numeric_limits<double>::quiet_NaN()), 0.1 * h, kTolerance);
  EXPECT_NEAR(growth(s, 0.0), 0.02 * h, kTolerance);
  EXPECT_NEAR(growth(s, 25.0), (0.02 + 0.28 * 0.25) * h, kTolerance);
  EXPECT_NEAR(growth(s, -25.0), (0.02 + 0.28 * 0.25) * h, kTolerance);
  EXPECT_NEAR(growth(s, 50.0), 0.3 * h, kTolerance);
  EXPECT_NEAR(growth(s, -80.0), 0.3 * h, kTolerance);
  NavigationSettings<double> off = s;
  off.yaw_noise_schedule.enabled = false;
  EXPECT_NEAR(growth(off, 80.0), 0.1 * h, kTolerance);

  // A non-finite command is reported and not taken: the previous one stays.
  NavigationFilter<double> f(s);
  f.predict_to(0.0);
  EXPECT_TRUE(f.set_yaw_command(50.0).ok());
  EXPECT_TRUE(f.set_yaw_command(std::numeric_limits<double>::infinity()).has(kNonFiniteInput));
  const double before = f.covariance()(kNavYawRate, kNavYawRate);
  f.predict_to(h);
  EXPECT_NEAR(f.covariance()(kNavYawRate, kNavYawRate) - before, 0.3 * h, kTolerance);
  // reset() forgets the command: the unscheduled noise again.
  f.reset();
  f.predict_to(0.0);
  const double at_rest = f.covariance()(kNavYawRate, kNavYawRate);
  f.predict_to(h);
  EXPECT_NEAR(f.covariance()(kNavYawRate, kNavYawRate) - at_rest, 0.1 * h, kTolerance);
}

// Without commands the compass's innovations schedule q_r (YawNoiseSchedule): q_r f while the
// running mean NIS m is at most 1, q_r at compass_full_nis, linear between, m the exponentially
// time-weighted mean of each reading's NIS capped at the gate. Written out here from the NIS the
// filter reports, for q_r 0.1, f 0.1, window 0.5 s, full 4, readings at 10 Hz.
TEST(NavigationYawNoiseSchedule, CompassInnovationsRaiseItWithoutCommands) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.yaw.process_noise = 0.1;
  s.yaw_noise_schedule = {true, 0.002, 0.24, 100.0, 0.5, 4.0, 0.1};
  NavigationFilter<double> f(s);
  // The assignments are exact products of doubles: 1e-15 covers their last-bit rounding.
  constexpr double kTolerance = 1e-15;
  EXPECT_NEAR(f.yaw_noise(), 0.01, kTolerance);  // no reading yet: m = 0
  const double variance = 1e-4;                  // σ 0.01 rad
  double t = 0.0, mean = 0.0;
  bool started = false;
  auto read = [&](double heading) {
    f.predict_to(t);
    f.fuse_heading(heading, variance);
    const double keep = started ? std::exp(-0.1 / 0.5) : 0.0;
    mean = keep * mean + (1.0 - keep) * std::min(f.nis(kSensorHeading), s.heading.threshold);
    started = true;
    t += 0.1;
    return 0.1 * (0.1 + 0.9 * std::clamp((mean - 1.0) / 3.0, 0.0, 1.0));
  };
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(f.yaw_noise(), read(0.0), kTolerance) << i;
  EXPECT_LT(mean, 1.0);
  EXPECT_NEAR(f.yaw_noise(), 0.01, kTolerance);  // a steady heading: the quiet fraction
  // A turn the kinematic model did not predict: the compass runs away at 1 rad/s.
  double heading = 0.0, peak = 0.0;
  for (int i = 0; i < 10; ++i) {
    heading += 0.1;
    const double expected = read(heading);
    EXPECT_NEAR(f.yaw_noise(), expected, kTolerance) << i;
    peak = std::max(peak, f.yaw_noise());
  }
  EXPECT_NEAR(peak, 0.1, kTolerance);  // the hardest turn's noise at the onset
  EXPECT_GT(mean, 4.0);
  // A command takes over (the rudder centred: q₀), and the compass no longer moves it.
  EXPECT_TRUE(f.set_yaw_command(0.0).ok());
  EXPECT_NEAR(f.yaw_noise(), 0.002, kTolerance);
  f.predict_to(t);
  f.fuse_heading(heading + 1.0, variance);
  EXPECT_NEAR(f.yaw_noise(), 0.002, kTolerance);
  // reset() forgets the command and the mean.
  f.reset();
  EXPECT_NEAR(f.yaw_noise(), 0.01, kTolerance);
  // compass_window 0: yaw.process_noise throughout, as without the schedule.
  s.yaw_noise_schedule.compass_window = 0.0;
  NavigationFilter<double> unscheduled(s);
  unscheduled.predict_to(0.0);
  unscheduled.fuse_heading(0.0, variance);
  unscheduled.predict_to(0.1);
  unscheduled.fuse_heading(1.0, variance);
  EXPECT_EQ(unscheduled.yaw_noise(), 0.1);
}

TEST(NavigationYawNoiseSchedule, CompassSettingsAreValidated) {
  const NavigationSettings<double> good = default_navigation_settings<double>(InputSource::kNone);
  ASSERT_TRUE(NavigationFilter<double>::create(good).has_value());
  auto message = [](const NavigationSettings<double>& s) {
    const Validation v = NavigationFilter<double>::validate(s);
    return std::string(v.ok() ? "" : v.error);
  };
  NavigationSettings<double> s = good;
  s.yaw_noise_schedule.compass_full_nis = 1.0;
  EXPECT_NE(message(s).find("compass_full_nis"), std::string::npos);
  s = good;
  s.yaw_noise_schedule.compass_quiet_fraction = 0.0;
  EXPECT_NE(message(s).find("compass_quiet_fraction"), std::string::npos);
  s = good;
  s.yaw_noise_schedule.compass_window = -1.0;
  EXPECT_NE(message(s).find("compass_window"), std::string::npos);
  // With the window 0 the other two are not read.
  s = good;
  s.yaw_noise_schedule.compass_window = 0.0;
  s.yaw_noise_schedule.compass_full_nis = 0.0;
  s.yaw_noise_schedule.compass_quiet_fraction = 0.0;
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

// ---- The per-fix GPS-bias switch (fuse_gps's with_gps_bias: an RTK fix's error is white) ----

// The GPS-bias states evolve on their own (their transition and noise touch no other state) and
// start uncorrelated, so when no fix carries them they stay uncorrelated: a filter with the
// states whose every fix is fused without them must match a filter without them on every other
// state and covariance, to round-off (the same products; 1e-12 relative), and its bias means
// stay exactly 0.
TEST(NavigationFixBias, FixesWithoutTheBiasMatchAFilterWithoutTheBiasStates) {
  const nav_testing::Scenario run =
      nav_testing::simulate(7, 200.0, nav_testing::Faults{}, 0.01, 0.0025, 2.5e-5);
  NavigationSettings<double> with = default_navigation_settings<double>(InputSource::kAie);
  with.gps_bias = true;
  NavigationSettings<double> without = with;
  without.gps_bias = false;
  NavigationFilter<double> a(with), b(without);
  long long fixes = 0;
  for (const nav_testing::Event& e : run.events) {
    ASSERT_TRUE(a.predict_to(e.time).ok());
    ASSERT_TRUE(b.predict_to(e.time).ok());
    if (e.kind == nav_testing::kGpsEvent) {
      const Status sa = a.fuse_gps(e.a, e.b, e.variance_a, e.variance_b, false);
      const Status sb = b.fuse_gps(e.a, e.b, e.variance_a, e.variance_b);
      EXPECT_EQ(sa.bits, sb.bits);
      ++fixes;
    } else {
      nav_testing::feed(a, e);
      nav_testing::feed(b, e);
    }
  }
  ASSERT_GT(a.counts(kSensorGps).fused, 100);
  std::vector<int> others;
  for (int i = 0; i < NavigationFilter<double>::kStates; ++i)
    if (i != kNavGpsBiasNorth && i != kNavGpsBiasEast) others.push_back(i);
  const Eigen::VectorXd xa = a.state()(others), xb = b.state()(others);
  EXPECT_LE((xa - xb).norm(), 1e-12 * (1.0 + xb.norm())) << xa.transpose() << "\n"
                                                         << xb.transpose();
  const Eigen::MatrixXd Pa = a.covariance()(others, others), Pb = b.covariance()(others, others);
  EXPECT_LE((Pa - Pb).norm(), 1e-12 * Pb.norm());
  EXPECT_EQ(a.state()(kNavGpsBiasNorth), 0.0);
  EXPECT_EQ(a.state()(kNavGpsBiasEast), 0.0);
  // And with the bias on a fix it is another filter: the switch is not a no-op.
  NavigationFilter<double> c(with);
  for (const nav_testing::Event& e : run.events) {
    c.predict_to(e.time);
    nav_testing::feed(c, e);
  }
  EXPECT_GT((Eigen::VectorXd(c.state()(others)) - xb).norm(), 1e-6);
  EXPECT_GT(fixes, 0);
}
}  // namespace
