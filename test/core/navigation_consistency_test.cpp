// Consistency and accuracy on seeded simulated runs whose truth has the filter's structure and
// process noise and whose fixes carry the simulator's default GPS error, white plus correlated
// (navigation_simulation.hpp, simulator_gps_error): the truth lies inside the smoother's 95 %
// position ellipse 90–99 % of the time and the smoother beats the filter (both pooled over the
// runs), and both beat the raw GPS;
// the smoothed heading beats the raw compass; the smoothed covariance never exceeds the filtered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>

#include "jaia_aie/navigation_filter.hpp"
#include "navigation_simulation.hpp"

namespace {

using namespace jaia_aie;
using namespace jaia_aie::nav_testing;

constexpr double kChiSquare95TwoDof = 5.991;
constexpr double kWarmUpS = 30.0;  // the first fixes and headings set the state

struct Scores {
  double filter_position = 0, smoother_position = 0, gps_position = 0;
  double filter_heading = 0, smoother_heading = 0, compass_heading = 0;
  double inside_smoother = 0, inside_filter = 0;
};

Scores score(const Scenario& s, const Run& run) {
  Scores out;
  long fixes = 0, headings = 0, scored = 0;
  for (std::size_t k = 0; k < run.records.size(); ++k) {
    const Event& e = s.events[run.event[k]];
    const Truth& truth = s.truth[run.event[k]];
    if (e.time < kWarmUpS) continue;
    const auto filtered = run.records[k].filtered_state();
    const Eigen::VectorXd smoothed = run.smoothed[k].state;
    ++scored;
    out.inside_smoother +=
        position_distance2(truth, smoothed, run.smoothed[k].covariance.topLeftCorner<2, 2>()) <=
        kChiSquare95TwoDof;
    out.inside_filter +=
        position_distance2(truth, filtered, run.records[k].filtered_cov().topLeftCorner<2, 2>()) <=
        kChiSquare95TwoDof;
    auto squared = [](double v) { return v * v; };
    out.filter_heading += squared(wrap_pi(filtered(kNavHeading) - truth.heading));
    out.smoother_heading += squared(wrap_pi(smoothed(kNavHeading) - truth.heading));
    ++headings;
    // Position is scored at the fixes' times, where the raw GPS has a value too. The GPS, SOG
    // and COG share a timestamp; the record is taken after all three.
    const std::size_t first = run.event[k] >= 2 ? run.event[k] - 2 : 0;
    for (std::size_t i = first; i <= run.event[k]; ++i) {
      if (s.events[i].kind != kGpsEvent || s.events[i].time != e.time) continue;
      out.gps_position +=
          squared(s.events[i].a - truth.north) + squared(s.events[i].b - truth.east);
      out.filter_position +=
          squared(filtered(kNavNorth) - truth.north) + squared(filtered(kNavEast) - truth.east);
      out.smoother_position +=
          squared(smoothed(kNavNorth) - truth.north) + squared(smoothed(kNavEast) - truth.east);
      ++fixes;
    }
  }
  long compass = 0;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    if (s.events[i].kind != kHeadingEvent || s.events[i].time < kWarmUpS) continue;
    out.compass_heading += std::pow(wrap_pi(s.events[i].a - s.truth[i].heading), 2);
    ++compass;
  }
  out.filter_position = std::sqrt(out.filter_position / fixes);
  out.smoother_position = std::sqrt(out.smoother_position / fixes);
  out.gps_position = std::sqrt(out.gps_position / fixes);
  out.filter_heading = std::sqrt(out.filter_heading / headings) * kDegreesPerRadian;
  out.smoother_heading = std::sqrt(out.smoother_heading / headings) * kDegreesPerRadian;
  out.compass_heading = std::sqrt(out.compass_heading / compass) * kDegreesPerRadian;
  out.inside_smoother /= static_cast<double>(scored);
  out.inside_filter /= static_cast<double>(scored);
  return out;
}

// With the correlated GPS error the position error is correlated over ~τ = 120 s: a 900 s run
// holds only ~10 independent samples of it, so one run's fraction inside the ellipse scatters by
// ~±0.07 around its expectation (0.95 for a consistent filter) and a run's smoother can lose to
// its filter by chance. Both are therefore checked on the three runs pooled (~30 samples,
// ±0.04); the per-run checks are the ones that hold for every realisation.
// upper: the highest pooled fraction a filter of this truth may reach (0.99, the bar,
// for a filter whose q is the truth's).
void expect_consistent(InputSource source, double q_speed, double q_yaw, double upper) {
  double inside_smoother = 0.0, smoother_position2 = 0.0, filter_position2 = 0.0;
  const std::uint64_t seeds[] = {101u, 102u, 103u};
  for (std::uint64_t seed : seeds) {
    SCOPED_TRACE(seed);
    Faults sensors;
    sensors.gps = simulator_gps_error();
    const Scenario s = simulate(seed, 900.0, sensors, q_speed, q_yaw, 2.5e-5);
    const Run run = run_filter(s, default_navigation_settings<double>(source));
    // No fault bit at all: gate rejections are rare outliers (0.1 % per sample), reported only.
    const std::uint32_t rejections = kGpsRejected | kHeadingRejected | kSogRejected | kCogRejected;
    EXPECT_EQ(run.forward_bits & ~(kNoMeasurement | rejections), 0u) << run.forward_bits;
    EXPECT_EQ(run.smoother_bits, 0u);
    const Scores r = score(s, run);
    std::printf(
        "seed %llu: position RMSE gps %.3f filter %.3f smoother %.3f m; heading RMSE "
        "compass %.3f filter %.3f smoother %.3f deg; inside 95%%: filter %.3f smoother "
        "%.3f\n",
        static_cast<unsigned long long>(seed), r.gps_position, r.filter_position,
        r.smoother_position, r.compass_heading, r.filter_heading, r.smoother_heading,
        r.inside_filter, r.inside_smoother);
    inside_smoother += r.inside_smoother / static_cast<double>(std::size(seeds));
    smoother_position2 += r.smoother_position * r.smoother_position;
    filter_position2 += r.filter_position * r.filter_position;
    EXPECT_LT(r.filter_position, r.gps_position);
    EXPECT_LT(r.smoother_heading, r.filter_heading);
    EXPECT_LT(r.smoother_heading, r.compass_heading);
    for (std::size_t k = 0; k < run.records.size(); ++k) {
      // Smoothing conditions on more data: P_k|n <= P_k|k (checked on the diagonal, with
      // round-off room of 1e-9 relative).
      const Eigen::VectorXd filtered = run.records[k].filtered_cov().diagonal();
      const Eigen::VectorXd smoothed = run.smoothed[k].covariance.diagonal();
      ASSERT_TRUE((smoothed.array() <= filtered.array() * (1.0 + 1e-9)).all()) << k;
    }
  }
  std::printf("pooled: inside the smoother's 95%% ellipse %.3f\n", inside_smoother);
  EXPECT_GE(inside_smoother, 0.90);
  EXPECT_LE(inside_smoother, upper);
  EXPECT_LT(smoother_position2, filter_position2);
}

// The driven model's process noise, the truth's of both tests.
const NavigationSettings<double> kDriven = default_navigation_settings<double>(InputSource::kAie);

// The AIE-driven configuration (here with the true inputs): truth noise = the filter's q.
TEST(NavigationConsistency, DrivenFilterAndSmoother) {
  expect_consistent(InputSource::kAie, kDriven.speed.process_noise, kDriven.yaw.process_noise,
                    0.99);
}

// The generic kinematic filter on the same kind of truth: its random walks over-cover the
// driven truth by design (q 4× larger), so it is consistent too, only less sharp, and its
// fraction may come closer to 1 than a matched filter's (measured 0.995); 0.999 still catches
// a covariance inflated until nothing can be outside.
TEST(NavigationConsistency, KinematicFilterAndSmoother) {
  expect_consistent(InputSource::kNone, kDriven.speed.process_noise, kDriven.yaw.process_noise,
                    0.999);
}

}  // namespace
