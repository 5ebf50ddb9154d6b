// The rudder command in replay's navigation filter (docs/navigation.md, "The yaw-rate noise
// schedule"): each command is held from its own time, as a firmware loop holds it; a log
// without commands is scheduled by the compass's innovations (with compass_window_s 0, the
// unscheduled filter); the configuration keys and their defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_testing.hpp"
#include "common/geodesy.hpp"
#include "config/config.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "replay/navigation_track.hpp"
#include "replay_testing.hpp"

namespace jaia_aie::test {
namespace {

/// A turning vehicle's samples (compass 10 Hz, fixes 5 Hz) and, with `commands`, a rudder
/// command every second at times between the sensors' (t = 0.05 + j), in time order.
std::vector<LogSample> turning_samples(bool commands) {
  const LocalPlane plane(kCommandOriginLat, kCommandOriginLon);
  std::vector<LogSample> samples;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    const double psi = 0.3 * std::sin(0.1 * t);  // weaving about north
    const double north = 1.5 * t, east = 15.0 * (1.0 - std::cos(0.1 * t));
    samples.push_back(HeadingSample{t, wrap_360(psi * kDegreesPerRadian)});
    if (i % 2 == 0) {
      double lat = 0.0, lon = 0.0;
      plane.reverse(north, east, lat, lon);
      samples.push_back(FixSample{t, lat, lon});
    }
    if (commands && i % 10 == 0)
      samples.push_back(CommandSample{t + 0.05, 70.0 * std::cos(0.1 * t)});
  }
  std::stable_sort(samples.begin(), samples.end(), [](const LogSample& a, const LogSample& b) {
    return sample_time(a) < sample_time(b);
  });
  return samples;
}

// The reference is the library filter driven by hand as a firmware loop would: predict to each
// sample's time, then hold the command or fuse the measurement; predict to each grid time.
TEST(YawCommand, IsHeldFromItsOwnTimeAsAFirmwareLoopHoldsIt) {
  const Config config = default_config();
  const std::vector<LogSample> samples = turning_samples(true);
  const std::vector<NavigationPoint> points = command_track_points(config, samples);
  NavigationFilter<double> reference(navigation_settings(config));
  ASSERT_TRUE(reference.settings().yaw_noise_schedule.enabled);  // on for source "none"
  const int commands = drive_by_hand(
      reference, config, samples,
      [](NavigationFilter<double>& f, const CommandSample& command) {
        ASSERT_TRUE(f.set_yaw_command(command.rudder_pct).ok());
      },
      [&](int k) {
        // The same operations on the same numbers: equal to the last bit.
        EXPECT_EQ(points[k].north_m, reference.state()(kNavNorth)) << k;
        EXPECT_EQ(points[k].heading_rad, wrap_pi(reference.state()(kNavHeading))) << k;
        // Its σ with the unestimated compass bias's σ_b² J² (docs/navigation.md, "The
        // heading's interval"): the same numbers in another order, so to a few ulp.
        const double bias_variance =
            (kCompassWholeSdDeg * kCompassWholeSdDeg - kCompassWhiteSdDeg * kCompassWhiteSdDeg);
        const double j = reference.compass_bias_sensitivity()(kNavHeading);
        EXPECT_DOUBLE_EQ(points[k].sd_heading_deg,
                         std::sqrt(reference.covariance()(kNavHeading, kNavHeading) *
                                       kDegreesPerRadian * kDegreesPerRadian +
                                   bias_variance * j * j))
            << k;
      });
  EXPECT_EQ(commands, 60);
}

// Without commands (a log without rudder_pct) and compass_window_s 0 the schedule has nothing
// to follow and the filter is the unscheduled one, bit for bit; with the default window the
// compass's innovations schedule it, and with commands the commands do.
TEST(YawCommand, ALogWithoutCommandsIsScheduledByTheCompassOrNotAtAll) {
  const Config on = default_config(),
               off = config_with_navigation("yaw_noise_schedule", R"({"enabled": false})");
  const Config no_window =
      config_with_navigation("yaw_noise_schedule", R"({"compass_window_s": 0})");
  ASSERT_FALSE(off.navigation.yaw_noise_schedule.enabled.value_or(true));
  const auto without = command_track_points(on, turning_samples(false));
  const auto unscheduled = command_track_points(off, turning_samples(false));
  const auto without_window = command_track_points(no_window, turning_samples(false));
  const auto with = command_track_points(on, turning_samples(true));
  const auto off_with = command_track_points(off, turning_samples(true));
  int compass_differs = 0, commands_differ = 0;
  for (std::size_t k = 0; k < without.size(); ++k) {
    EXPECT_EQ(without_window[k].heading_rad, unscheduled[k].heading_rad) << k;
    EXPECT_EQ(without_window[k].sd_heading_deg, unscheduled[k].sd_heading_deg) << k;
    // The schedule off, commands are ignored.
    EXPECT_EQ(off_with[k].sd_heading_deg, unscheduled[k].sd_heading_deg) << k;
    if (without[k].sd_heading_deg != unscheduled[k].sd_heading_deg) ++compass_differs;
    if (with[k].sd_heading_deg != without[k].sd_heading_deg) ++commands_differ;
  }
  EXPECT_GT(compass_differs, 100);  // all but the first steps
  EXPECT_GT(commands_differ, 100);  // all but the steps before the first command
}

TEST(Config, YawNoiseScheduleKeys) {
  // null: the library's values, on for a kinematic yaw rate only.
  const Config defaults = default_config();
  EXPECT_FALSE(defaults.navigation.yaw_noise_schedule.enabled.has_value());
  const NavigationSettings<double> library = default_navigation_settings<double>();
  const NavigationSettings<double> resolved = navigation_settings(defaults);
  EXPECT_TRUE(resolved.yaw_noise_schedule.enabled);
  EXPECT_EQ(resolved.yaw_noise_schedule.quiet_noise, library.yaw_noise_schedule.quiet_noise);
  EXPECT_EQ(resolved.yaw_noise_schedule.full_noise, library.yaw_noise_schedule.full_noise);
  EXPECT_EQ(resolved.yaw_noise_schedule.full_command, library.yaw_noise_schedule.full_command);
  EXPECT_EQ(resolved.yaw_noise_schedule.compass_window, library.yaw_noise_schedule.compass_window);
  EXPECT_EQ(resolved.yaw_noise_schedule.compass_full_nis,
            library.yaw_noise_schedule.compass_full_nis);
  EXPECT_EQ(resolved.yaw_noise_schedule.compass_quiet_fraction,
            library.yaw_noise_schedule.compass_quiet_fraction);
  Config driven = defaults;
  driven.navigation.input_source.heading = InputSource::kAie;
  EXPECT_FALSE(navigation_settings(driven).yaw_noise_schedule.enabled);

  const Config set = parse_config(nlohmann::json::parse(R"({"navigation": {"input_source":
      {"heading": "aie"}, "yaw_noise_schedule": {"enabled": true, "quiet_noise": 0.01,
      "full_noise": 0.5, "full_command_pct": 25, "compass_window_s": 1.5, "compass_full_nis": 9,
      "compass_quiet_fraction": 0.25}}})"),
                                  "test.json");
  const NavigationSettings<double> s = navigation_settings(set);
  EXPECT_TRUE(s.yaw_noise_schedule.enabled);
  EXPECT_EQ(s.yaw_noise_schedule.quiet_noise, 0.01);
  EXPECT_EQ(s.yaw_noise_schedule.full_noise, 0.5);
  EXPECT_EQ(s.yaw_noise_schedule.full_command, 25.0);
  EXPECT_EQ(s.yaw_noise_schedule.compass_window, 1.5);
  EXPECT_EQ(s.yaw_noise_schedule.compass_full_nis, 9.0);
  EXPECT_EQ(s.yaw_noise_schedule.compass_quiet_fraction, 0.25);
  const Config again = parse_config(to_json(set), "round trip");
  EXPECT_EQ(again.navigation.yaw_noise_schedule.enabled, set.navigation.yaw_noise_schedule.enabled);
  EXPECT_EQ(again.navigation.yaw_noise_schedule.full_command_pct, 25.0);
  EXPECT_EQ(again.navigation.yaw_noise_schedule.compass_quiet_fraction, 0.25);
  EXPECT_FALSE(parse_config(to_json(defaults), "round trip").navigation.yaw_noise_schedule.enabled);

  for (const char* bad : {R"({"enabled": "yes"})", R"({"full_command_pct": 0})",
                          R"({"quiet_noise": -1})", R"({"full": 1})", R"({"compass_window_s": -1})",
                          R"({"compass_full_nis": 1})", R"({"compass_quiet_fraction": 0})"})
    expect_navigation_value_refused("yaw_noise_schedule", bad, "navigation.yaw_noise_schedule.");
}

}  // namespace
}  // namespace jaia_aie::test
