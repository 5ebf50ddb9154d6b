#pragma once
// Set-up shared by the tests of the commands in replay's navigation filter (yaw_command_test,
// speed_command_test): a 60 s grid of 0.5 s steps on a fixed origin, the track NavigationTrack
// gives on it, and the library filter driven by hand over the same samples as a firmware loop.
#include <gtest/gtest.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "common/geodesy.hpp"
#include "config/config.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "replay/navigation_track.hpp"

namespace jaia_aie::test {

inline constexpr double kCommandOriginLat = 42.0, kCommandOriginLon = -71.0;
inline constexpr int kCommandGridSteps = 120;  ///< k = 0 … 120: 60 s

inline GridStep command_grid_step(int k) {
  GridStep g;
  g.k = k;
  g.t_s = 0.5 * k;
  g.origin_lat_deg = kCommandOriginLat;
  g.origin_lon_deg = kCommandOriginLon;
  return g;
}

/// The track's forward estimate at each grid step.
inline std::vector<NavigationPoint> command_track_points(const Config& config,
                                                         const std::vector<LogSample>& samples) {
  NavigationTrack track(config, false);
  std::vector<NavigationPoint> out;
  std::size_t next = 0;
  for (int k = 0; k <= kCommandGridSteps; ++k) {
    const GridStep g = command_grid_step(k);
    for (; next < samples.size() && sample_time(samples[next]) <= g.t_s; ++next)
      track.add_sample(samples[next]);
    out.push_back(track.step(g));
  }
  return out;
}

/// {"navigation": {KEY: SCHEDULE}} (SCHEDULE as JSON text).
inline Config config_with_navigation(const std::string& key, const std::string& schedule) {
  return parse_config(
      nlohmann::json::parse(R"({"navigation": {")" + key + "\": " + schedule + "}}"), "test.json");
}

/// The reference a track is held to: `filter` driven by hand as a firmware loop would. Predict
/// to each sample's time, then `hold(filter, command)` a command or fuse the measurement as
/// replay does; predict to each grid time, then `check(k)`. Returns the commands held.
template <class Hold, class Check>
int drive_by_hand(NavigationFilter<double>& filter, const Config& config,
                  const std::vector<LogSample>& samples, Hold hold, Check check) {
  const LocalPlane plane(kCommandOriginLat, kCommandOriginLon);
  std::size_t next = 0;
  int commands = 0;
  for (int k = 0; k <= kCommandGridSteps; ++k) {
    const double t = command_grid_step(k).t_s;
    for (; next < samples.size() && sample_time(samples[next]) <= t; ++next) {
      const LogSample& s = samples[next];
      filter.predict_to(sample_time(s));
      if (const CommandSample* command = std::get_if<CommandSample>(&s)) {
        hold(filter, *command);
        ++commands;
      } else {
        fuse_sample(filter, config.navigation, plane, s);
      }
    }
    filter.predict_to(t);
    check(k);
  }
  return commands;
}

}  // namespace jaia_aie::test
