// The speed's process noise scheduled by the throttle command (navigation_settings.hpp,
// SpeedNoiseSchedule): q_U = q₀ + (q₁ − q₀) min(1, (d / d₁)²), d the command less its
// exponential mean, decaying as e^(−t / window) after a step. Without a measurement the
// kinematic speed's variance grows by exactly ∫ q_U dt, summed over the sub-steps at their
// middles, so each expectation below is that sum written out.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "jaia_aie/navigation_filter.hpp"

namespace jaia_aie::speed_schedule_test {
namespace {

constexpr double kQuiet = 0.04, kFull = 0.3, kFullChange = 100.0, kWindow = 1.5;
// Variances of O(0.1) differenced: round-off ~1e-16.
constexpr double kTolerance = 1e-14;

NavigationSettings<double> scheduled() {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.speed.process_noise = kQuiet;
  s.speed_noise_schedule = {true, kFull, kFullChange, kWindow};
  return s;
}

double speed_variance(const NavigationFilter<double>& f) {
  return f.covariance()(kNavSpeed, kNavSpeed);
}

/// The growth of the speed's variance from the filter's time to t (one sub-step, h <= 0.25 s).
double growth_to(NavigationFilter<double>& f, double t) {
  const double before = speed_variance(f);
  EXPECT_TRUE(f.predict_to(t).ok());
  return speed_variance(f) - before;
}

/// q_U at departure d.
double noise(double d) {
  const double ratio = d / kFullChange;
  return kQuiet + (kFull - kQuiet) * std::fmin(1.0, ratio * ratio);
}

TEST(NavigationSpeedNoiseSchedule, DefaultsFollowTheSurgeModel) {
  const NavigationSettings<double> kinematic =
      default_navigation_settings<double>(InputSource::kNone);
  EXPECT_TRUE(kinematic.speed_noise_schedule.enabled);
  EXPECT_EQ(kinematic.speed_noise_schedule.full_noise, 0.3);
  EXPECT_EQ(kinematic.speed_noise_schedule.full_change, 100.0);
  EXPECT_DOUBLE_EQ(kinematic.speed_noise_schedule.window, 1.0 / surge_preset<double>().a);
  // A driven speed has the model for its acceleration: no schedule.
  EXPECT_FALSE(default_navigation_settings<double>(InputSource::kAie).speed_noise_schedule.enabled);
}

TEST(NavigationSpeedNoiseSchedule, VarianceGrowsByTheScheduledIntensity) {
  NavigationFilter<double> f(scheduled());
  f.predict_to(0.0);
  EXPECT_NEAR(growth_to(f, 0.1), kQuiet * 0.1, kTolerance);  // no command: q₀
  // The first command has no past: no departure.
  EXPECT_TRUE(f.set_speed_command(40.0).ok());
  EXPECT_NEAR(growth_to(f, 0.2), kQuiet * 0.1, kTolerance);
  // A step from 40 to 90 % after the mean settled on 40: d = 50 at the step, q at the sub-step's
  // middle.
  EXPECT_NEAR(growth_to(f, 10.0), kQuiet * 9.8, 1e-12);  // 40 sub-steps of q₀
  EXPECT_TRUE(f.set_speed_command(90.0).ok());
  EXPECT_NEAR(growth_to(f, 10.2), noise(50.0 * std::exp(-0.1 / kWindow)) * 0.2, kTolerance);
  EXPECT_NEAR(growth_to(f, 10.4), noise(50.0 * std::exp(-0.3 / kWindow)) * 0.2, kTolerance);
  // The mean moved towards 90 meanwhile: 90 − 50 e^(−0.4 / τ). A step back to 40 departs from it.
  const double mean = 90.0 - 50.0 * std::exp(-0.4 / kWindow);
  EXPECT_TRUE(f.set_speed_command(40.0).ok());
  EXPECT_NEAR(growth_to(f, 10.6), noise((40.0 - mean) * std::exp(-0.1 / kWindow)) * 0.2,
              kTolerance);
  // A full reversal saturates: q₁.
  EXPECT_TRUE(f.set_speed_command(-100.0).ok());
  EXPECT_NEAR(growth_to(f, 10.7), kFull * 0.1, kTolerance);
  // Long after, q₀ again (the departure, ~140 % e^(−59.3 / 1.5), adds ~1e-35).
  f.predict_to(70.0);
  EXPECT_NEAR(growth_to(f, 70.1), kQuiet * 0.1, kTolerance);
}

TEST(NavigationSpeedNoiseSchedule, OffOrBadCommandsChangeNothing) {
  NavigationSettings<double> off = scheduled();
  off.speed_noise_schedule.enabled = false;
  NavigationFilter<double> f(off);
  f.predict_to(0.0);
  EXPECT_TRUE(f.set_speed_command(0.0).ok());
  f.predict_to(1.0);
  EXPECT_TRUE(f.set_speed_command(100.0).ok());
  EXPECT_NEAR(growth_to(f, 1.1), kQuiet * 0.1, kTolerance);

  // A non-finite command is reported and not taken: the held one stays, so does its departure.
  NavigationFilter<double> g(scheduled());
  g.predict_to(0.0);
  EXPECT_TRUE(g.set_speed_command(0.0).ok());
  g.predict_to(5.0);
  EXPECT_TRUE(g.set_speed_command(100.0).ok());
  EXPECT_TRUE(g.set_speed_command(std::numeric_limits<double>::quiet_NaN()).has(kNonFiniteInput));
  EXPECT_NEAR(growth_to(g, 5.1), noise(100.0 * std::exp(-0.05 / kWindow)) * 0.1, kTolerance);
  // reset() forgets the commands.
  g.reset();
  g.predict_to(0.0);
  EXPECT_NEAR(growth_to(g, 0.1), kQuiet * 0.1, kTolerance);
  // Nor does the schedule lower a q₀ tuned above q₁.
  NavigationSettings<double> stiff = scheduled();
  stiff.speed.process_noise = 0.5;
  NavigationFilter<double> h(stiff);
  h.predict_to(0.0);
  EXPECT_TRUE(h.set_speed_command(0.0).ok());
  h.predict_to(1.0);
  EXPECT_TRUE(h.set_speed_command(100.0).ok());
  EXPECT_NEAR(growth_to(h, 1.1), 0.5 * 0.1, kTolerance);
}

TEST(NavigationSpeedNoiseSchedule, SettingsAreValidated) {
  for (auto bad : {&SpeedNoiseSchedule<double>::full_change, &SpeedNoiseSchedule<double>::window}) {
    NavigationSettings<double> s = scheduled();
    s.speed_noise_schedule.*bad = 0.0;
    const Validation v = NavigationFilter<double>::validate(s);
    ASSERT_FALSE(v.ok());
    EXPECT_NE(std::string(v.error).find("speed_noise_schedule"), std::string::npos);
  }
  NavigationSettings<double> s = scheduled();
  s.speed_noise_schedule.full_noise = -1.0;
  EXPECT_FALSE(NavigationFilter<double>::validate(s).ok());
  s.speed_noise_schedule.enabled = false;  // not checked when off
  EXPECT_TRUE(NavigationFilter<double>::validate(s).ok());
}

}  // namespace
}  // namespace jaia_aie::speed_schedule_test
