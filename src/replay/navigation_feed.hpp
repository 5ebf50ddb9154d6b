#pragma once
// What the navigation filter is fed, shared by replay (replay/navigation_track.hpp) and `tune`'s
// navigation objective (tune/nav_objective.cpp): the filter's settings for a configuration, how
// each raw sample (log/log_sample.hpp) becomes a filter update, and the sample schedule
// (NavigationFeed: which samples go to which update, at which time). Nothing here keeps a
// spill file or a smoother.
#include <cmath>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <type_traits>
#include <variant>

#include "common/geodesy.hpp"
#include "config/config.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "log/log_sample.hpp"
#include "replay/pipeline.hpp"  // StepEstimates

namespace jaia_aie {

/// The navigation filter's settings for `config` (the documented defaults for each channel's
/// input source, the channel models, the configured process noise): the one place replay and
/// `tune` build them.
NavigationSettings<double> navigation_settings(const Config& config);

/// The gates are 99.9 % quantiles: a consistent filter rejects 0.1 % of its innovations, a
/// receiver's outliers add a few tenths of a percent (the simulator's 0.2 %). Ten times the
/// gate's share, and at least 10 rejections (a short log's few), is a model that does not fit:
/// replay warns (navigation_report.cpp) and `tune` does not choose settings that do it
/// (nav_tuner.cpp).
inline constexpr double kRejectedShareHigh = 0.01;
inline constexpr long long kRejectedCountHigh = 10;
inline bool too_many_rejections(long long rejected, long long tested) {
  return rejected >= kRejectedCountHigh &&
         static_cast<double>(rejected) > kRejectedShareHigh * static_cast<double>(tested);
}

/// The sensor σs and process noise a navigation filter of `settings` runs with under `config`,
/// the configuration's nulls resolved, each under its declared key (navigation_parameters.cpp):
/// summary.json's `navigation.noise` and `tune`'s chosen values.
nlohmann::json navigation_noise_json(const NavigationConfig& config,
                                     const NavigationSettings<double>& settings);

/// The input a channel of source `source` holds after a grid step (replay's hold_inputs):
/// "nominal" is the known-input KF's (kf.nominal_input, or the logged command with kf.input
/// "command").
double navigation_input(InputSource source, const StepEstimates::Channel& channel);

/// The inputs the increment filters leave at a grid step, held by the navigation filter until
/// the next one (NaN: none yet; the previous inputs stay).
struct NavigationInputs {
  double surge = 0.0, yaw = 0.0;
};

/// The inputs of `config`'s sources in `e` (navigation_input of each channel): what replay's
/// navigation filter and tune's navigation objective hold after a grid step.
inline NavigationInputs navigation_inputs(const NavigationConfig& config, const StepEstimates& e) {
  return {navigation_input(config.input_source.surge, e.surge),
          navigation_input(config.input_source.heading, e.heading)};
}

/// Fuses one raw sample into `filter` with `config`'s sensor variances (a fix projected onto
/// `plane`), or holds its commands, as replay does; kNoMeasurement (a course or speed too
/// slow to fuse) is cleared.
Status fuse_sample(NavigationFilter<double>& filter, const NavigationConfig& config,
                   const LocalPlane& plane, const LogSample& sample);

/// SOG `a` and COG `b` of one time: with config.velocity_vector they are fused as one
/// ground-velocity vector (fuse_velocity_pair) instead of two scalars, by replay and tune alike.
inline bool is_velocity_pair(const NavigationConfig& config, const LogSample& a,
                             const LogSample& b) {
  return config.velocity_vector && std::holds_alternative<SogSample>(a) &&
         std::holds_alternative<CogSample>(b) && sample_time(a) == sample_time(b);
}

/// Fuses SOG and COG of one time as the ground-velocity vector SOG (cos COG, sin COG), σ
/// config.sog_sd_mps per axis; kNoMeasurement is cleared as in fuse_sample.
Status fuse_velocity_pair(NavigationFilter<double>& filter, const NavigationConfig& config,
                          const SogSample& sog, const CogSample& cog);

/// How the filter takes `fix` under `config` (fix_use of its quality, σ and HDOP).
inline FixUse fix_use_of(const NavigationConfig& config, const FixSample& fix) {
  return fix_use(config, static_cast<double>(fix.gps_quality), static_cast<double>(fix.fix_sd_m),
                 static_cast<double>(fix.hdop));
}

static_assert(
    std::is_same_v<std::variant_alternative_t<kSensorGps, LogSample>, FixSample> &&
        std::is_same_v<std::variant_alternative_t<kSensorHeading, LogSample>, HeadingSample> &&
        std::is_same_v<std::variant_alternative_t<kSensorSog, LogSample>, SogSample> &&
        std::is_same_v<std::variant_alternative_t<kSensorCog, LogSample>, CogSample>,
    "LogSample's sensors come first, in NavigationSensor's order");

/// The sensor a measurement is for; a command is none.
inline std::optional<NavigationSensor> sensor_of(const LogSample& sample) {
  return std::visit(
      Overloaded{
          [](const FixSample&) -> std::optional<NavigationSensor> { return kSensorGps; },
          [](const HeadingSample&) -> std::optional<NavigationSensor> { return kSensorHeading; },
          [](const SogSample&) -> std::optional<NavigationSensor> { return kSensorSog; },
          [](const CogSample&) -> std::optional<NavigationSensor> { return kSensorCog; },
          [](const CommandSample&) -> std::optional<NavigationSensor> { return std::nullopt; }},
      sample);
}

/// Whether a filter of `settings` needs `sample`: every measurement; a command only when it
/// holds a rudder for the yaw-noise schedule or a throttle for the speed-noise schedule
/// (otherwise it changes nothing, and advancing the filter to its time would still split a
/// prediction's sub-steps). Replay and `tune` drop the others alike.
inline bool navigation_needs(const NavigationSettings<double>& settings, const LogSample& sample) {
  const CommandSample* command = std::get_if<CommandSample>(&sample);
  return command == nullptr ||
         (settings.yaw_noise_schedule.enabled && std::isfinite(command->rudder_pct)) ||
         (settings.speed_noise_schedule.enabled && std::isfinite(command->throttle_pct));
}

/// The sample schedule, the one home of the order in which replay and `tune` update the filter.
/// Up to a grid time t: each sample with t_s <= t, in order, the filter first predicted to its
/// time; a sample the filter does not need (navigation_needs) is skipped without a prediction;
/// SOG and COG of one time are one update when is_velocity_pair; last the prediction to t. (The
/// inputs the increment filters computed at t are then held from t: the caller's.)
class NavigationFeed {
 public:
  NavigationFeed(const NavigationConfig& config, const NavigationSettings<double>& settings)
      : config_(config), settings_(settings) {}

  /// Hands samples[next], samples[next + 1], ... with t_s <= t to `updates`:
  /// `advance(time)` before each update, then `fuse(sample)` or `fuse_velocity(sog, cog)` (a
  /// SogSample, a CogSample), and `advance(t)` at the end. `Samples` is indexable by position and
  /// has size() (a vector, a spill); returns the position of the first sample after t.
  template <class Samples, class Updates>
  std::int64_t feed_to(double t, Samples& samples, std::int64_t next, Updates& updates) const {
    const auto size = static_cast<std::int64_t>(samples.size());
    while (next < size) {
      const LogSample sample = samples[static_cast<Index<Samples>>(next)];
      const double sample_t = sample_time(sample);
      if (sample_t > t) break;
      ++next;
      if (!navigation_needs(settings_, sample)) continue;
      updates.advance(sample_t);
      if (next < size) {
        const LogSample following = samples[static_cast<Index<Samples>>(next)];
        if (is_velocity_pair(config_, sample, following)) {
          updates.fuse_velocity(std::get<SogSample>(sample), std::get<CogSample>(following));
          ++next;
          continue;
        }
      }
      updates.fuse(sample);
    }
    updates.advance(t);
    return next;
  }

 private:
  template <class Samples>
  using Index = decltype(std::declval<Samples&>().size());

  const NavigationConfig& config_;
  const NavigationSettings<double>& settings_;
};

}  // namespace jaia_aie
