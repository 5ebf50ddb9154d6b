// After construction, no step function allocates: 10⁴ steps of every filter, with gaps and
// faults, under an armed malloc counter in an optimised build.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/increment_builder.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/presets.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "malloc_counter.hpp"

namespace {

using namespace jaia_aie;

constexpr int kMeasuredSteps = 10000;

/// Measurements prepared before arming: slow variation, every 37th missing, one infinity.
std::vector<double> measurements() {
  std::vector<double> y(kMeasuredSteps);
  for (int k = 0; k < kMeasuredSteps; ++k) {
    y[k] = 1.0 + 0.3 * std::sin(0.01 * k) + 0.2 * std::sin(1.7 * k);
    if (k % 37 == 36) y[k] = std::numeric_limits<double>::quiet_NaN();
  }
  y[5000] = std::numeric_limits<double>::infinity();
  return y;
}

TEST(NoAllocation, CounterSeesAllocations) {
  // The check below could not fail if the interposer were not linked in.
  realtime_testing::arm_allocation_counter();
  auto* volatile block = new std::vector<double>(100);
  delete block;
  EXPECT_GE(realtime_testing::disarm_allocation_counter(), 1);
}

TEST(NoAllocation, EveryStepFunction) {
  const std::vector<double> y = measurements();
  const ChannelPreset<double> surge = surge_preset<double>();
  const ChannelPreset<double> heading = heading_preset<double>();
  AieSettings<double> large = surge.aie;
  large.ne = kMaxNe;
  large.nf = kMaxNf;
  large.lambda = 0.999;
  large.forgetting = AieForgetting::kVariable;
  large.Rtheta = AieSettings<double>::ThetaMatrix::Identity(kMaxThetaSize, kMaxThetaSize);
  // A runaway bound that will be hit, so the fault path and the monitor's resets run too.
  AieSettings<double> tight = heading.aie;
  tight.max_abs_input = 1e-6;

  SurgePaperAie surge_aie(surge.model(), surge.noise, surge.aie);
  HeadingPaperAie heading_aie(heading.model(), heading.noise, heading.aie);
  RuntimeAie runtime_aie(surge.model(), surge.noise, large);
  RuntimeAie runaway_aie(heading.model(), heading.noise, tight);
  KalmanFilter<double> kf(surge.model(), surge.noise);
  AugmentedKalmanFilter<double> augkf(surge.model(), surge.noise, surge.augkf);

  std::uint32_t all_bits = 0;
  double sink = 0.0;
  realtime_testing::arm_allocation_counter();
  for (int k = 0; k < kMeasuredSteps; ++k) {
    all_bits |= surge_aie.step(y[k]).bits | heading_aie.step(0.02 * y[k]).bits |
                runtime_aie.step(y[k]).bits | runaway_aie.step(y[k]).bits |
                kf.step(y[k], surge.nominal_input).bits | augkf.step(y[k]).bits;
    sink += surge_aie.output() + heading_aie.input() + runtime_aie.coefficients()(0) + kf.output() +
            augkf.input();
  }
  surge_aie.reset();
  kf.reset();
  augkf.reset();
  const long allocations = realtime_testing::disarm_allocation_counter();

  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_NE(all_bits & kNoMeasurement, 0u);
  EXPECT_NE(all_bits & kInputRunaway, 0u);
  EXPECT_NE(all_bits & kInputReset, 0u);
}

// The navigation filter (with and without its optional biases and yaw-noise schedule) and the
// RTS smoother: every fuse, including missing samples, bad variances, gate rejections, resets, a
// frozen compass, a backwards time and a long gap, then the backward pass over records stored
// before arming.
void navigation_steps(InputSource source, bool biases, std::uint32_t& all_bits, double& sink) {
  using Filter = NavigationFilter<double>;
  NavigationSettings<double> settings = default_navigation_settings<double>(source);
  settings.gps_bias = settings.compass_bias = biases;
  settings.yaw_noise_schedule = {biases, 0.02, 0.3, 50.0};  // scheduled with the biases
  std::optional<Filter> created = Filter::create(settings);
  ASSERT_TRUE(created.has_value());
  Filter& f = *created;
  constexpr int kEvents = 4000;
  std::vector<typename Filter::Record> records(kEvents);
  std::vector<SmoothedEstimate<double, Filter::kStates>> smoothed(kEvents);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  realtime_testing::arm_allocation_counter();
  for (int k = 0; k < kEvents; ++k) {
    const double t = 0.1 * k + (k == 2000 ? 500.0 : 0.0) + (k > 2000 ? 500.0 : 0.0);
    all_bits |= f.predict_to(t).bits;
    const double psi = wrap_pi(0.02 * t);
    const bool frozen = k > 1000 && k < 1100;
    if (k % 10 == 0) {
      all_bits |= f.set_inputs(0.7, 0.18).bits;
      all_bits |= f.set_yaw_command(60.0 * std::sin(0.05 * t)).bits;
      all_bits |= f.set_speed_command(40.0 + 40.0 * std::sin(0.03 * t)).bits;
      const double jump = (k > 3000 && k < 3300) ? 40.0 : 0.0;  // rejected, then reset
      const double north = 75.0 * std::sin(psi) + 0.5 * std::sin(1.7 * k) + jump;
      all_bits |= f.fuse_gps(k % 370 == 0 ? nan : north, -75.0 * std::cos(psi), 2.25, 2.25).bits;
      all_bits |= f.fuse_speed_over_ground(1.5 + 0.02 * std::sin(2.3 * k), 0.0025).bits;
      all_bits |= f.fuse_course_over_ground(psi + 0.01 * std::sin(3.1 * k), 1e-3).bits;
      all_bits |= f.fuse_ground_velocity(1.5 * std::cos(psi), 1.5 * std::sin(psi), 0.0025).bits;
    } else {
      all_bits |= f.fuse_heading(frozen ? 0.3 : psi + 0.01 * std::sin(1.3 * k), 3e-4).bits;
    }
    if (k == 1500) all_bits |= f.fuse_gps(0.0, 0.0, -1.0, 1.0).bits | f.predict_to(0.0).bits;
    records[k] = f.record();
    sink += f.state()(kNavNorth) + f.nis(kSensorGps) + f.innovation(kSensorHeading)(0);
  }
  all_bits |= rts_smooth(records.data(), records.size(), smoothed.data()).bits;
  sink += smoothed[0].state(kNavEast);
  f.reset();
  const long allocations = realtime_testing::disarm_allocation_counter();
  EXPECT_EQ(allocations, 0);
}

TEST(NoAllocation, NavigationFilterAndSmoother) {
  std::uint32_t all_bits = 0;
  double sink = 0.0;
  navigation_steps(InputSource::kAie, false, all_bits, sink);
  navigation_steps(InputSource::kNone, true, all_bits, sink);
  EXPECT_TRUE(std::isfinite(sink));
  // Guards against a run that missed the paths it is meant to cover.
  for (StatusBit bit : {kNoMeasurement, kGpsRejected, kGpsReset, kHeadingRejected,
                        kInvalidMeasurementVariance, kTimeWentBackwards})
    EXPECT_NE(all_bits & bit, 0u) << bit;
}

TEST(NoAllocation, IncrementBuilderPushAndPop) {
  // 2000 s of samples: fixes by latitude/longitude (the plane's origin set by the first), a
  // compass drop-out longer than max_gap_s, a pause of every sensor (a gap), refused samples.
  auto builder = IncrementBuilder<64>::create(IncrementBuilderSettings{});
  ASSERT_TRUE(builder.has_value());
  GridIncrements step;
  double sink = 0.0;
  long long steps = 0, refused = 0, without_dtheta = 0;
  realtime_testing::arm_allocation_counter();
  for (int i = 0; i < 20000; ++i) {
    const double t = 0.1 * i + (i >= 15000 ? 30.0 : 0.0);
    if (i % 2 == 0) {
      builder->push_fix(t, 42.0 + 1e-6 * i, -71.0);
      builder->push_sog(t, 1.0 + 0.001 * (i % 7));
    }
    if (!(i > 5000 && i < 5100)) builder->push_heading(t, 0.05 * i);
    if (!builder->push_heading(t - 1.0, 0.0)) ++refused;  // backwards: refused
    builder->advance_to(t);
    while (builder->pop(step)) {
      if (std::isnan(step.dtheta_rad)) ++without_dtheta;
      if (std::isfinite(step.dS_m + step.dtheta_rad)) sink += step.dS_m + step.dtheta_rad;
      ++steps;
    }
  }
  builder->finish();
  while (builder->pop(step)) ++steps;
  EXPECT_EQ(realtime_testing::disarm_allocation_counter(), 0);
  EXPECT_FALSE(builder->overflowed());
  EXPECT_EQ(builder->gaps(), 1);
  EXPECT_EQ(refused, 20000);
  EXPECT_GT(steps, 3600);
  EXPECT_TRUE(std::isfinite(sink));
  // k = 0, the compass drop-out (10 s: ~14 steps) and the first step after the gap.
  EXPECT_GT(without_dtheta, 10);
}

}  // namespace
