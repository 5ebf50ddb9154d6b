#include "replay/navigation_feed.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config/config_sections.hpp"
#include "jaia_aie/angles.hpp"

namespace jaia_aie {

NavigationSettings<double> navigation_settings(const Config& config) {
  NavigationSettings<double> s =
      default_navigation_settings<double>(config.navigation.input_source.surge);
  s.yaw = default_navigation_settings<double>(config.navigation.input_source.heading).yaw;
  s.speed.a = config.surge.model.a;
  s.speed.b = config.surge.model.b;
  s.speed.gain = config.surge.model.gain;
  s.yaw.a = config.heading.model.a;
  s.yaw.b = config.heading.model.b;
  s.yaw.gain = config.heading.model.gain;
  const NavigationConfig& n = config.navigation;
  if (n.process_noise.speed) s.speed.process_noise = *n.process_noise.speed;
  if (n.process_noise.yaw) s.yaw.process_noise = *n.process_noise.yaw;
  if (n.process_noise.heading) s.heading_noise = *n.process_noise.heading;
  if (n.process_noise.current) s.current_noise = *n.process_noise.current;
  if (n.process_noise.sway) s.sway_noise = *n.process_noise.sway;
  s.gps_bias = n.gps_bias.enabled;
  s.gps_bias_sd = n.gps_bias.sd_m;
  s.gps_bias_time_constant = n.gps_bias.time_constant_s;
  s.P0_diagonal(kNavGpsBiasNorth) = s.P0_diagonal(kNavGpsBiasEast) = s.gps_bias_sd * s.gps_bias_sd;
  s.compass_bias = n.compass_bias;
  const double bias_sd = n.compass_bias_sd_deg * kRadiansPerDegree;
  s.P0_diagonal(kNavCompassBias) = bias_sd * bias_sd;
  YawNoiseSchedule<double>& schedule = s.yaw_noise_schedule;
  const YawNoiseScheduleConfig& given = n.yaw_noise_schedule;
  schedule.enabled = given.enabled.value_or(
      default_navigation_settings<double>(n.input_source.heading).yaw_noise_schedule.enabled);
  if (given.quiet_noise) schedule.quiet_noise = *given.quiet_noise;
  if (given.full_noise) schedule.full_noise = *given.full_noise;
  if (given.full_command_pct) schedule.full_command = *given.full_command_pct;
  if (given.compass_window_s) schedule.compass_window = *given.compass_window_s;
  if (given.compass_full_nis) schedule.compass_full_nis = *given.compass_full_nis;
  if (given.compass_quiet_fraction) schedule.compass_quiet_fraction = *given.compass_quiet_fraction;
  SpeedNoiseSchedule<double>& speed = s.speed_noise_schedule;
  const SpeedNoiseScheduleConfig& speed_given = n.speed_noise_schedule;
  speed.enabled = speed_given.enabled.value_or(
      default_navigation_settings<double>(n.input_source.surge).speed_noise_schedule.enabled);
  if (speed_given.full_noise) speed.full_noise = *speed_given.full_noise;
  if (speed_given.full_change_pct) speed.full_change = *speed_given.full_change_pct;
  if (speed_given.window_s) speed.window = *speed_given.window_s;
  return s;
}

namespace {

/// Sets `value` at the declared `key` of the navigation block, nested as the configuration nests
/// it ("process_noise.speed": {"process_noise": {"speed": value}}).
void put_at_key(nlohmann::json& out, const std::string& key, nlohmann::json value) {
  std::string pointer = "/" + key;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  out[nlohmann::json::json_pointer(pointer)] = std::move(value);
}

}  // namespace

nlohmann::json navigation_noise_json(const NavigationConfig& config,
                                     const NavigationSettings<double>& s) {
  using config_sections::navigation_key;
  using N = NavigationConfig;
  using Q = ProcessNoiseConfig;
  using Y = YawNoiseScheduleConfig;
  nlohmann::json out = nlohmann::json::object();
  put_at_key(out, navigation_key(&N::gps_sd_m), fix_sd_m(config));
  put_at_key(out, navigation_key(&N::heading_sd_deg), compass_sd_deg(config));
  put_at_key(out, navigation_key(&N::sog_sd_mps), config.sog_sd_mps);
  put_at_key(out, navigation_key(&N::crab_sd_deg), config.crab_sd_deg);
  put_at_key(out, navigation_key(&N::process_noise, &Q::speed), s.speed.process_noise);
  put_at_key(out, navigation_key(&N::process_noise, &Q::yaw), s.yaw.process_noise);
  put_at_key(out, navigation_key(&N::process_noise, &Q::heading), s.heading_noise);
  put_at_key(out, navigation_key(&N::process_noise, &Q::current), s.current_noise);
  put_at_key(out, navigation_key(&N::process_noise, &Q::sway), s.sway_noise);
  const YawNoiseSchedule<double>& schedule = s.yaw_noise_schedule;
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::enabled), schedule.enabled);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::quiet_noise), schedule.quiet_noise);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::full_noise), schedule.full_noise);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::full_command_pct),
             schedule.full_command);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::compass_window_s),
             schedule.compass_window);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::compass_full_nis),
             schedule.compass_full_nis);
  put_at_key(out, navigation_key(&N::yaw_noise_schedule, &Y::compass_quiet_fraction),
             schedule.compass_quiet_fraction);
  using V = SpeedNoiseScheduleConfig;
  const SpeedNoiseSchedule<double>& speed = s.speed_noise_schedule;
  put_at_key(out, navigation_key(&N::speed_noise_schedule, &V::enabled), speed.enabled);
  put_at_key(out, navigation_key(&N::speed_noise_schedule, &V::full_noise), speed.full_noise);
  put_at_key(out, navigation_key(&N::speed_noise_schedule, &V::full_change_pct), speed.full_change);
  put_at_key(out, navigation_key(&N::speed_noise_schedule, &V::window_s), speed.window);
  return out;
}

double navigation_input(InputSource source, const StepEstimates::Channel& channel) {
  switch (source) {
    case InputSource::kAie:
      return channel.input[kAie];
    case InputSource::kAugkf:
      return channel.input[kAugkf];
    case InputSource::kNominal:  // the known-input KF's: kf.nominal_input, or the command
      return channel.input[kKf];
    default:
      return 0.0;
  }
}

Status fuse_sample(NavigationFilter<double>& filter, const NavigationConfig& config,
                   const LocalPlane& plane, const LogSample& sample) {
  Status status =
      std::visit(Overloaded{[&](const FixSample& fix) {
                              double north = 0.0, east = 0.0;
                              plane.forward(fix.latitude_deg, fix.longitude_deg, north, east);
                              const FixUse use = fix_use_of(config, fix);
                              const double variance = use.sd_m * use.sd_m;
                              return filter.fuse_gps(north, east, variance, variance, use.gps_bias);
                            },
                            [&](const HeadingSample& heading) {
                              const double sd = compass_sd_deg(config) * kRadiansPerDegree;
                              return filter.fuse_heading(
                                  wrap_pi(heading.heading_deg * kRadiansPerDegree), sd * sd);
                            },
                            [&](const SogSample& sog) {
                              return filter.fuse_speed_over_ground(
                                  sog.sog_mps, config.sog_sd_mps * config.sog_sd_mps);
                            },
                            [&](const CogSample& cog) {
                              // σ_course = σ_v / V, with V not below the filter's minimum course
                              // speed.
                              const double speed = std::fmax(filter.ground_velocity().norm(),
                                                             filter.settings().min_course_speed);
                              const double sd = config.sog_sd_mps / speed;
                              return filter.fuse_course_over_ground(
                                  wrap_pi(cog.cog_deg * kRadiansPerDegree), sd * sd);
                            },
                            [&](const CommandSample& command) {
                              Status held;  // a command not in the log (NaN) is no fault
                              if (std::isfinite(command.rudder_pct))
                                held = filter.set_yaw_command(command.rudder_pct);
                              if (std::isfinite(command.throttle_pct))
                                held.bits |= filter.set_speed_command(command.throttle_pct).bits;
                              return held;
                            }},
                 sample);
  status.bits &= ~static_cast<std::uint32_t>(
      kNoMeasurement);  // a course or speed too slow to fuse is not a fault
  return status;
}

Status fuse_velocity_pair(NavigationFilter<double>& filter, const NavigationConfig& config,
                          const SogSample& sog, const CogSample& cog) {
  const double course = cog.cog_deg * kRadiansPerDegree;
  const double crab = config.crab_sd_deg * kRadiansPerDegree;
  Status status =
      filter.fuse_ground_velocity(sog.sog_mps * std::cos(course), sog.sog_mps * std::sin(course),
                                  config.sog_sd_mps * config.sog_sd_mps, crab * crab);
  status.bits &= ~static_cast<std::uint32_t>(kNoMeasurement);
  return status;
}

}  // namespace jaia_aie
