// The throttle command in replay's navigation filter (docs/navigation.md, "The speed-noise
// schedule"): each change is held from its own time, as a firmware loop holds it; with the
// schedule off, or without throttle_pct, the filter is the unscheduled one; the configuration
// keys and their defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace jaia_aie::test::speed_command {
namespace {

constexpr double kNoRudder = std::numeric_limits<double>::quiet_NaN();

/// A boat heading north that stops and starts (compass 10 Hz, fixes 5 Hz); with `commands`, the
/// throttle that did it, 100 % and 0 % in turns every 10 s, at times between the sensors'.
std::vector<LogSample> stop_and_go_samples(bool commands) {
  const LocalPlane plane(kCommandOriginLat, kCommandOriginLon);
  std::vector<LogSample> samples;
  double north = 0.0;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    const bool going = static_cast<int>(t / 10.0) % 2 == 0;
    samples.push_back(HeadingSample{t, 0.0});
    if (i % 2 == 0) {
      double lat = 0.0, lon = 0.0;
      plane.reverse(north, 0.0, lat, lon);
      samples.push_back(FixSample{t, lat, lon, 4.0F});  // RTK fixed: 2 cm
    }
    if (commands && i % 100 == 0)
      samples.push_back(CommandSample{t + 0.05, kNoRudder, going ? 100.0 : 0.0});
    north += (going ? 1.5 : 0.2) * 0.1;
  }
  std::stable_sort(samples.begin(), samples.end(), [](const LogSample& a, const LogSample& b) {
    return sample_time(a) < sample_time(b);
  });
  return samples;
}

// The reference is the library filter driven by hand: predict to each sample's time, then hold
// the throttle or fuse the measurement; predict to each grid time. A command without a rudder
// (NaN) leaves the yaw rate's schedule alone.
TEST(SpeedCommand, IsHeldFromItsOwnTimeAsAFirmwareLoopHoldsIt) {
  const Config config = default_config();
  const std::vector<LogSample> samples = stop_and_go_samples(true);
  const std::vector<NavigationPoint> points = command_track_points(config, samples);
  NavigationFilter<double> reference(navigation_settings(config));
  ASSERT_TRUE(reference.settings().speed_noise_schedule.enabled);  // on for source "none"
  const int commands = drive_by_hand(
      reference, config, samples,
      [](NavigationFilter<double>& f, const CommandSample& command) {
        ASSERT_TRUE(f.set_speed_command(command.throttle_pct).ok());
      },
      [&](int k) {
        EXPECT_EQ(points[k].north_m, reference.state()(kNavNorth)) << k;
        EXPECT_EQ(points[k].speed_mps, reference.state()(kNavSpeed)) << k;
        EXPECT_EQ(points[k].sd_speed_mps, std::sqrt(reference.covariance()(kNavSpeed, kNavSpeed)))
            << k;
      });
  EXPECT_EQ(commands, 6);
}

// Off, the throttle changes nothing; on, a log without throttle_pct is the unscheduled filter
// bit for bit, and after each step the speed's interval widens and its estimate follows the
// boat sooner (fixes of RTK quality, whose 2 cm make the speed's lag plain).
TEST(SpeedCommand, WithoutCommandsOrOffTheFilterIsUnscheduled) {
  const Config on = default_config(),
               off = config_with_navigation("speed_noise_schedule", R"({"enabled": false})");
  const auto unscheduled = command_track_points(off, stop_and_go_samples(false));
  const auto off_with = command_track_points(off, stop_and_go_samples(true));
  const auto without = command_track_points(on, stop_and_go_samples(false));
  const auto with = command_track_points(on, stop_and_go_samples(true));
  double max_ratio = 0.0, error_with = 0.0, error_without = 0.0;
  for (std::size_t k = 0; k < unscheduled.size(); ++k) {
    EXPECT_EQ(without[k].north_m, unscheduled[k].north_m) << k;
    EXPECT_EQ(without[k].sd_speed_mps, unscheduled[k].sd_speed_mps) << k;
    EXPECT_EQ(off_with[k].sd_speed_mps, unscheduled[k].sd_speed_mps) << k;
    max_ratio = std::max(max_ratio, with[k].sd_speed_mps / unscheduled[k].sd_speed_mps);
    const double t = command_grid_step(static_cast<int>(k)).t_s;
    const double truth = static_cast<int>(t / 10.0) % 2 == 0 ? 1.5 : 0.2;
    if (t > 10.0) {
      error_with += std::pow(with[k].speed_mps - truth, 2);
      error_without += std::pow(unscheduled[k].speed_mps - truth, 2);
    }
  }
  // Deterministic samples: with the schedule the speed's σ widens by 27 % after a step and its
  // error after the first step is 19 % lower (measured); the bounds keep about half of each.
  EXPECT_GT(max_ratio, 1.12);
  EXPECT_LT(std::sqrt(error_with / error_without), 0.9);
}

TEST(Config, SpeedNoiseScheduleKeys) {
  const Config defaults = default_config();
  EXPECT_FALSE(defaults.navigation.speed_noise_schedule.enabled.has_value());
  const NavigationSettings<double> library = default_navigation_settings<double>();
  const NavigationSettings<double> resolved = navigation_settings(defaults);
  EXPECT_TRUE(resolved.speed_noise_schedule.enabled);
  EXPECT_EQ(resolved.speed_noise_schedule.full_noise, library.speed_noise_schedule.full_noise);
  EXPECT_EQ(resolved.speed_noise_schedule.full_change, library.speed_noise_schedule.full_change);
  EXPECT_EQ(resolved.speed_noise_schedule.window, library.speed_noise_schedule.window);
  Config driven = defaults;
  driven.navigation.input_source.surge = InputSource::kAie;
  EXPECT_FALSE(navigation_settings(driven).speed_noise_schedule.enabled);

  const Config set = parse_config(nlohmann::json::parse(R"({"navigation": {"input_source":
      {"surge": "aie"}, "speed_noise_schedule": {"enabled": true, "full_noise": 0.8,
      "full_change_pct": 50, "window_s": 3}}})"),
                                  "test.json");
  const NavigationSettings<double> s = navigation_settings(set);
  EXPECT_TRUE(s.speed_noise_schedule.enabled);
  EXPECT_EQ(s.speed_noise_schedule.full_noise, 0.8);
  EXPECT_EQ(s.speed_noise_schedule.full_change, 50.0);
  EXPECT_EQ(s.speed_noise_schedule.window, 3.0);
  const Config again = parse_config(to_json(set), "round trip");
  EXPECT_EQ(again.navigation.speed_noise_schedule.enabled,
            set.navigation.speed_noise_schedule.enabled);
  EXPECT_EQ(again.navigation.speed_noise_schedule.window_s, 3.0);

  for (const char* bad : {R"({"enabled": 1})", R"({"full_change_pct": 0})", R"({"full_noise": -1})",
                          R"({"window_s": 0})", R"({"window": 1})"})
    expect_navigation_value_refused("speed_noise_schedule", bad,
                                    "navigation.speed_noise_schedule.");
}

}  // namespace
}  // namespace jaia_aie::test::speed_command
