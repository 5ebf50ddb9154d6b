// Fault scenarios of the navigation filter, each with the behaviour it must show written down
// first. All runs are seeded simulations (navigation_simulation.hpp) of the AIE-driven
// configuration fed with the true inputs: GPS σ = 1.5 m per axis at ~1 Hz, compass σ = 1° at
// ~10 Hz, Doppler SOG/COG beside each fix, every timestamp jittered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "jaia_aie/navigation_filter.hpp"
#include "matrix_testing.hpp"
#include "navigation_simulation.hpp"

namespace {

using namespace jaia_aie;
using namespace jaia_aie::nav_testing;

/// Runs the scenario through a filter, calling `check(event index, status of the event)` after
/// each event.
template <class Check>
NavigationFilter<double> replay(const Scenario& s, Check check,
                                InputSource source = InputSource::kAie) {
  NavigationFilter<double> f(default_navigation_settings<double>(source));
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const Event& e = s.events[i];
    Status status = f.predict_to(e.time);
    switch (e.kind) {
      case kInputEvent:
        status.bits |= f.set_inputs(e.a, e.b).bits;
        break;
      case kGpsEvent:
        status.bits |= f.fuse_gps(e.a, e.b, e.variance_a, e.variance_b).bits;
        break;
      case kHeadingEvent:
        status.bits |= f.fuse_heading(e.a, e.variance_a).bits;
        break;
      case kSogEvent:
        status.bits |= f.fuse_speed_over_ground(e.a, e.variance_a).bits;
        break;
      case kCogEvent:
        status.bits |= f.fuse_course_over_ground(e.a, e.variance_a).bits;
        break;
      case kVelocityEvent:
        status.bits |= f.fuse_ground_velocity(e.a, e.b, e.variance_a).bits;
        break;
    }
    check(i, status, f);
  }
  return f;
}

double position_error(const NavigationFilter<double>& f, const Truth& t) {
  return std::hypot(f.state()(kNavNorth) - t.north, f.state()(kNavEast) - t.east);
}
double heading_error_deg(const NavigationFilter<double>& f, const Truth& t) {
  return std::fabs(wrap_pi(f.state()(kNavHeading) - t.heading)) * kDegreesPerRadian;
}

// GPS jump: every fix from t = 200 s to 220 s is 30 m north of the truth (a multipath or datum
// glitch). Expected: the first fixes of the jump fail the gate (NIS ≫ 13.8) and are rejected
// while the estimate stays on the truth (< 2 m); once 5 consecutive rejections span ≥ 3 s the
// jump counts as persistent and the position is reset to the fix (kGpsReset, once); the filter
// then follows the jumped fixes (it cannot know which is right). When the jump ends the same
// happens in reverse: rejections, one more reset, and the estimate is back on the truth. No
// other fault bit is raised.
TEST(NavigationFaults, GpsJumpIsRejectedThenResetOnceItPersists) {
  Faults faults;
  faults.gps_jump_start = 200.0;
  faults.gps_jump_end = 220.0;
  const Scenario s = simulate(201, 300.0, faults, 0.01, 0.0025, 2.5e-5);
  int rejected_in_jump = 0, resets_in_jump = 0, resets_after = 0;
  double first_reset = -1.0;
  const NavigationFilter<double> f = replay(s, [&](std::size_t i, Status status, const auto& nf) {
    const double t = s.events[i].time;
    const bool jumped = t >= faults.gps_jump_start && t < faults.gps_jump_end;
    if (status.has(kGpsReset)) {
      (jumped ? resets_in_jump : resets_after) += 1;
      if (first_reset < 0) first_reset = t;
    }
    if (jumped && status.has(kGpsRejected)) {
      ++rejected_in_jump;
      EXPECT_LT(position_error(nf, s.truth[i]), 2.0) << t;  // not dragged by the glitch
    }
    if (t > 150.0 && t < faults.gps_jump_start) {
      EXPECT_FALSE(status.has(kGpsRejected)) << t;
    }
    if (t > 235.0) {
      EXPECT_LT(position_error(nf, s.truth[i]), 3.0) << t;
    }
  });
  EXPECT_EQ(rejected_in_jump, 4);  // the 5th rejection in a row, ≥ 3 s after the first, resets
  EXPECT_EQ(resets_in_jump, 1);
  EXPECT_EQ(resets_after, 1);  // the return to the truth is a jump too
  EXPECT_GE(first_reset, faults.gps_jump_start + 3.0);
  EXPECT_LE(first_reset, faults.gps_jump_start + 6.0);
  EXPECT_EQ(f.counts(kSensorGps).resets, 2);
}

// GPS outage: no fix (nor SOG/COG) from 200 s to 260 s. Expected: dead reckoning on the compass
// and the speed model; the position's standard deviation grows: from ~1.2 m (the GPS bias,
// which the fixes cannot separate from the position, sets that floor) by more than 1.2 m in
// quadrature by the end of the outage (2.4 m measured; before the bias state the start was
// ~0.3 m and the bar "> 4×", the same growth), and the truth stays within 3σ on each axis at every
// sample; no fix is rejected when they return (the grown covariance takes the first one in), and
// the error is back under 1.5 m within 10 s.
TEST(NavigationFaults, GpsOutageGrowsTheCovarianceAndKeepsTheTruthInside3Sigma) {
  Faults faults;
  faults.gps_outage_start = 200.0;
  faults.gps_outage_end = 260.0;
  const Scenario s = simulate(202, 300.0, faults, 0.01, 0.0025, 2.5e-5);
  double sd_at_start = 0.0, sd_at_end = 0.0;
  int outage_samples = 0;
  replay(s, [&](std::size_t i, Status status, const auto& nf) {
    const double t = s.events[i].time;
    const double sd_north = std::sqrt(nf.covariance()(kNavNorth, kNavNorth));
    const double sd_east = std::sqrt(nf.covariance()(kNavEast, kNavEast));
    if (t < faults.gps_outage_start) sd_at_start = std::max(sd_north, sd_east);
    if (t >= faults.gps_outage_start && t < faults.gps_outage_end) {
      ++outage_samples;
      sd_at_end = std::max(sd_north, sd_east);
      EXPECT_LE(std::fabs(nf.state()(kNavNorth) - s.truth[i].north), 3.0 * sd_north) << t;
      EXPECT_LE(std::fabs(nf.state()(kNavEast) - s.truth[i].east), 3.0 * sd_east) << t;
    }
    if (t >= faults.gps_outage_end) {
      EXPECT_FALSE(status.has(kGpsRejected)) << t;
    }
    if (t >= faults.gps_outage_end + 10.0) {
      EXPECT_LT(position_error(nf, s.truth[i]), 1.5) << t;
    }
  });
  EXPECT_GT(outage_samples, 500);
  EXPECT_GT(std::sqrt(sd_at_end * sd_at_end - sd_at_start * sd_at_start), 1.2)
      << sd_at_start << " → " << sd_at_end;
}

// Compass stuck: from 300 s to 330 s every reading repeats the last good one while the vehicle
// keeps turning. Expected: the filter follows the frozen reading only until it has repeated
// bit for bit for compass_stuck_seconds (2 s: heading error at most r × 2 s); from then on the
// readings are rejected as stuck (kHeadingRejected); the course over ground holds the heading
// within 3σ of the truth, either fused directly (with q_r derived from the hard turn, 0.1, the
// heading variance grows fast enough for the gate) or after at most one reset of heading and
// current (kCogReset) if it disagrees persistently (with the earlier q_r 0.01 it did, once); the
// position stays within 3 m throughout; when the compass recovers the heading is within 3° of the
// truth within 2 s.
TEST(NavigationFaults, StuckCompassIsRejectedAndCourseHoldsTheHeading) {
  Faults faults;
  faults.compass_stuck_start = 300.0;
  faults.compass_stuck_end = 330.0;
  const Scenario s = simulate(201, 360.0, faults, 0.01, 0.0025, 2.5e-5);
  int stuck_rejections = 0, cog_resets = 0;
  replay(s, [&](std::size_t i, Status status, const auto& nf) {
    const double t = s.events[i].time;
    const bool stuck = t >= faults.compass_stuck_start && t < faults.compass_stuck_end;
    if (stuck && s.events[i].kind == kHeadingEvent && status.has(kHeadingRejected))
      ++stuck_rejections;
    if (status.has(kCogReset)) ++cog_resets;
    if (t > 250.0) {
      EXPECT_LT(position_error(nf, s.truth[i]), 3.0) << t;
    }
    if (stuck && t > faults.compass_stuck_start + 12.0) {
      const double sd = std::sqrt(nf.covariance()(kNavHeading, kNavHeading)) * kDegreesPerRadian;
      EXPECT_LE(heading_error_deg(nf, s.truth[i]), 3.0 * sd) << t;
    }
    if (t > faults.compass_stuck_end + 2.0) {
      EXPECT_LT(heading_error_deg(nf, s.truth[i]), 3.0) << t;
    }
  });
  // 30 s at 10 Hz, less the first 2 s that look like a vehicle holding its heading.
  EXPECT_GE(stuck_rejections, 270);
  EXPECT_LE(cog_resets, 1);
}

// No Doppler SOG/COG at all (an older receiver or a log without the columns). Expected: GPS and
// compass alone still give a forward position error below the raw fixes' (RMSE < 0.5× raw) and
// a heading within the compass noise; the SOG/COG counts stay zero; no fault bit.
TEST(NavigationFaults, WithoutSogAndCogGpsAndCompassSuffice) {
  Faults faults;
  faults.sog_cog = false;
  const Scenario s = simulate(203, 600.0, faults, 0.01, 0.0025, 2.5e-5);
  double filter2 = 0.0, raw2 = 0.0;
  long fixes = 0;
  std::uint32_t bits = 0;
  const NavigationFilter<double> f = replay(s, [&](std::size_t i, Status status, const auto& nf) {
    bits |= status.bits;
    if (s.events[i].kind != kGpsEvent || s.events[i].time < 30.0) return;
    const Truth& t = s.truth[i];
    filter2 += std::pow(position_error(nf, t), 2);
    raw2 += std::pow(s.events[i].a - t.north, 2) + std::pow(s.events[i].b - t.east, 2);
    ++fixes;
    EXPECT_LT(heading_error_deg(nf, t), 3.0) << s.events[i].time;
  });
  EXPECT_EQ(f.counts(kSensorSog).fused + f.counts(kSensorCog).fused, 0);
  EXPECT_EQ(bits & ~(kNoMeasurement | kGpsRejected | kHeadingRejected), 0u) << bits;
  EXPECT_LT(std::sqrt(filter2 / fixes), 0.5 * std::sqrt(raw2 / fixes));
}

// Irregular and duplicated timestamps are in every scenario (jitter; GPS, SOG and COG share a
// time). Duplicates must not predict twice: fusing the same fix twice at one time is exactly a
// fix with half the variance (linear measurement, no prediction in between), to round-off.
TEST(NavigationFaults, DuplicatedTimestampFusesWithoutPredicting) {
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kAie);
  NavigationFilter<double> twice(settings), once(settings);
  for (NavigationFilter<double>* f : {&twice, &once}) {
    f->predict_to(0.0);
    f->fuse_gps(0.0, 0.0, 2.25, 2.25);
    f->fuse_heading(0.5, 3e-4);
    f->set_inputs(0.7, 0.4);
    f->predict_to(1.3);
  }
  twice.fuse_gps(1.0, 0.8, 2.25, 2.25);
  ASSERT_EQ(twice.predict_to(1.3).bits, 0u);
  twice.fuse_gps(1.0, 0.8, 2.25, 2.25);
  once.fuse_gps(1.0, 0.8, 1.125, 1.125);
  EXPECT_TRUE(jaia_aie::testing::MatricesNearNormwise(twice.state(), once.state(), 1e-12));
  EXPECT_TRUE(
      jaia_aie::testing::MatricesNearNormwise(twice.covariance(), once.covariance(), 1e-12));
}

// A log that starts while the vehicle is still (no thrust, no rudder for 60 s; only the current
// moves it, at ~0.2 m/s). Expected: SOG and COG are not fused while the predicted ground
// velocity is not significant (counted as skipped, no rejection storm); from 10 s until the
// take-off the ground velocity's truth lies inside the filter's 99.9 % velocity ellipse; the
// heading follows the compass (< 3°);
// nothing is non-finite; once under way the position error is below the raw GPS's σ (1.5 m)
// from 90 s on. The driven filter also knows U ≈ 0 (no thrust, drag): |U| < 0.3 m/s. The
// kinematic one cannot: while the heading is constant, U along the heading and the current are
// one unobservable sum (docs/navigation.md, "What it cannot know"). Measured, not asserted:
// at the take-off (0 → 1.5 m/s in ~3 s, ~0.7 m/s²) the kinematic filter, whose q_U stands for
// 0.2 m/s², lags by up to ~1.2 m/s; the input-driven one by ~0.3 m/s.
TEST(NavigationFaults, StartWhileStillIsQuietAndRecovers) {
  for (InputSource source : {InputSource::kAie, InputSource::kNone}) {
    SCOPED_TRACE(static_cast<int>(source));
    Faults faults;
    faults.still_until = 60.0;
    const Scenario s = simulate(204, 180.0, faults, 0.01, 0.0025, 2.5e-5);
    double worst_velocity_error = 0.0;
    const NavigationFilter<double> f = replay(
        s,
        [&](std::size_t i, Status status, const auto& nf) {
          const double t = s.events[i].time;
          EXPECT_FALSE(status.has(kNonFiniteState));
          EXPECT_FALSE(status.has(kCovarianceNotPositiveDefinite));
          if (t < faults.still_until) {
            EXPECT_FALSE(status.has(kSogRejected) || status.has(kCogRejected)) << t;
            if (source != InputSource::kNone) {
              EXPECT_LT(std::fabs(nf.state()(kNavSpeed)), 0.3) << t;
            }
          }
          if (t > 10.0 && t < faults.still_until) {
            const Truth& x = s.truth[i];
            const Eigen::Vector2d truth(x.speed * std::cos(x.heading) + x.current_north,
                                        x.speed * std::sin(x.heading) + x.current_east);
            // Under the filter's own velocity covariance G P Gᵀ: inside the 99.9 % ellipse.
            const double U = nf.state()(kNavSpeed), psi = nf.state()(kNavHeading);
            Eigen::Matrix<double, 2, kNavMaxStates> G =
                Eigen::Matrix<double, 2, kNavMaxStates>::Zero();
            G(0, kNavSpeed) = std::cos(psi);
            G(0, kNavHeading) = -U * std::sin(psi);
            G(0, kNavCurrentNorth) = 1.0;
            G(1, kNavSpeed) = std::sin(psi);
            G(1, kNavHeading) = U * std::cos(psi);
            G(1, kNavCurrentEast) = 1.0;
            const Eigen::Matrix2d velocity_covariance = G * nf.covariance() * G.transpose();
            const Eigen::Vector2d error = nf.ground_velocity() - truth;
            EXPECT_LT(error.dot(velocity_covariance.ldlt().solve(error)), kChiSquare999TwoDof)
                << t << " error " << error.norm();
            worst_velocity_error = std::max(worst_velocity_error, error.norm());
          }
          if (t > 10.0) {
            EXPECT_LT(heading_error_deg(nf, s.truth[i]), 3.0) << t;
          }
          if (t > 90.0) {
            EXPECT_LT(position_error(nf, s.truth[i]), 1.5) << t;
          }
        },
        source);
    std::printf("source %d: worst ground-velocity error while still %.3f m/s\n",
                static_cast<int>(source), worst_velocity_error);
    EXPECT_GE(f.counts(kSensorCog).skipped, 50);
    EXPECT_GT(f.counts(kSensorCog).fused, 60);
  }
}

// A runaway yaw rate (the filter told it turns at 5 rad/s with a confident P0; no vehicle
// does): divergence is reported once, the heading comes back from the compass at its next
// reading (within the compass's σ: fused ungated from P0 = π²), the yaw rate from ~0, and the
// rest of the run is healthy (no further divergence, the heading within 3° of the truth).
TEST(NavigationFaults, RunawayYawRateIsDetectedAndRecovered) {
  const Scenario s = nav_testing::simulate(31, 200.0, Faults{}, 0.04, 0.01, 2.5e-5);
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.x0(kNavYawRate) = 5.0;
  settings.P0_diagonal(kNavYawRate) = 1e-4;
  NavigationFilter<double> f(settings);
  std::size_t diverged_at = s.events.size();
  double worst_after = 0.0;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const nav_testing::Event& e = s.events[i];
    if (f.predict_to(e.time).has(kNavigationDiverged) && diverged_at == s.events.size())
      diverged_at = i;
    nav_testing::feed(f, e);
    if (e.time > 30.0)
      worst_after =
          std::max(worst_after, std::fabs(wrap_pi(f.state()(kNavHeading) - s.truth[i].heading)));
  }
  ASSERT_LT(diverged_at, s.events.size());
  EXPECT_EQ(f.divergences(), 1);
  EXPECT_LT(s.events[diverged_at].time, 2.0);  // at once: 5 rad/s is beyond 2.88
  EXPECT_LT(worst_after * kDegreesPerRadian, 3.0);
  EXPECT_LT(std::fabs(f.state()(kNavYawRate)), 0.5);
}

}  // namespace
