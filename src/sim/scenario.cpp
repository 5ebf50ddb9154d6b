#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "common/errors.hpp"
#include "common/json_text.hpp"

namespace jaia_aie::sim {

namespace {

using nlohmann::json;

constexpr std::pair<Mission, const char*> kMissionNames[] = {
    {Mission::kTurns, "turns"},        {Mission::kStraight, "straight"},
    {Mission::kZigzag, "zigzag"},      {Mission::kSurvey, "survey"},
    {Mission::kTankStep, "tank_step"}, {Mission::kYawRamp, "yaw_ramp"},
};

std::string known_missions() {
  std::string names;
  for (const auto& [mission, name] : kMissionNames) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

enum class Range { kFinite, kPositive, kNonNegative, kProbability };

const char* describe(Range range) {
  switch (range) {
    case Range::kFinite:
      return "a number";
    case Range::kPositive:
      return "a number > 0";
    case Range::kNonNegative:
      return "a number >= 0";
    case Range::kProbability:
      return "a number in [0, 1]";
  }
  return "a number";
}

bool in_range(double value, Range range) {
  if (!std::isfinite(value)) return false;
  switch (range) {
    case Range::kFinite:
      return true;
    case Range::kPositive:
      return value > 0.0;
    case Range::kNonNegative:
      return value >= 0.0;
    case Range::kProbability:
      return value >= 0.0 && value <= 1.0;
  }
  return false;
}

/// Where a value came from, for messages: "scenario.json: key 'gps.rate_hz'".
struct KeyContext {
  const std::string& file;
  std::string path;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file + ": key '" + path + "': " + what);
  }
  KeyContext child(const std::string& key) const {
    return {file, path.empty() ? key : path + "." + key};
  }
};

using Setter = std::function<void(const json&, const KeyContext&)>;
using Section = std::vector<std::pair<std::string, Setter>>;

Setter number(double& target, Range range) {
  return [&target, range](const json& value, const KeyContext& context) {
    if (!value.is_number() || !in_range(value.get<double>(), range)) {
      context.fail(std::string("expected ") + describe(range) + ", got " + value.dump());
    }
    target = value.get<double>();
  };
}

Setter section(Section fields) {
  return [fields = std::move(fields)](const json& value, const KeyContext& context) {
    if (!value.is_object()) context.fail("expected an object, got " + value.dump());
    for (const auto& [key, member] : value.items()) {
      const auto field =
          std::find_if(fields.begin(), fields.end(),
                       [&key = key](const auto& entry) { return entry.first == key; });
      if (field == fields.end()) {
        std::string known;
        for (const auto& entry : fields) known += (known.empty() ? "" : ", ") + entry.first;
        context.child(key).fail("unknown key (known here: " + known + ")");
      }
      field->second(member, context.child(key));
    }
  };
}

Setter scenario_setter(Scenario& s) {
  auto& v = s.vehicle;
  auto& a = s.actuators;
  auto& c = s.controller;
  auto& m = s.mission_settings;
  auto& e = s.environment;
  auto& g = s.gps;
  auto& k = s.compass;
  auto& o = s.origin;
  using R = Range;
  return section({
      {"mission",
       [](const json& value, const KeyContext& context) {
         // Read first (it selects the defaults); checked here even when --mission overrides it.
         if (!value.is_string()) {
           context.fail("expected a mission name string, got " + value.dump());
         }
         parse_mission(value.get<std::string>(), context.file + ": key '" + context.path + "'");
       }},
      {"duration_s", number(s.duration_s, R::kPositive)},
      {"seed",
       [&s](const json& value, const KeyContext& context) {
         // nlohmann-json stores every non-negative integer as unsigned.
         if (!value.is_number_unsigned()) {
           context.fail("expected an integer >= 0, got " + value.dump());
         }
         s.seed = value.get<std::uint64_t>();
       }},
      {"integration_step_s", number(s.integration_step_s, R::kPositive)},
      {"start_time_s", number(s.start_time_s, R::kFinite)},
      {"start_unix_time_us",
       [&s](const json& value, const KeyContext& context) {
         if (!value.is_number_unsigned() ||
             value.get<std::uint64_t>() >
                 static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
           context.fail("expected an integer >= 0 (µs since the Unix epoch), got " + value.dump());
         }
         s.start_unix_time_us = value.get<std::int64_t>();
       }},
      {"vehicle",
       section({
           {"surge_mass_kg", number(v.surge_mass_kg, R::kPositive)},
           {"sway_mass_kg", number(v.sway_mass_kg, R::kPositive)},
           {"yaw_inertia_kg_m2", number(v.yaw_inertia_kg_m2, R::kPositive)},
           {"surge_linear_drag_n_s_per_m", number(v.surge_linear_drag_n_s_per_m, R::kNonNegative)},
           {"surge_quadratic_drag_n_s2_per_m2",
            number(v.surge_quadratic_drag_n_s2_per_m2, R::kNonNegative)},
           {"sway_linear_drag_n_s_per_m", number(v.sway_linear_drag_n_s_per_m, R::kNonNegative)},
           {"sway_quadratic_drag_n_s2_per_m2",
            number(v.sway_quadratic_drag_n_s2_per_m2, R::kNonNegative)},
           {"yaw_linear_drag_n_m_s", number(v.yaw_linear_drag_n_m_s, R::kNonNegative)},
           {"yaw_quadratic_drag_n_m_s2", number(v.yaw_quadratic_drag_n_m_s2, R::kNonNegative)},
       })},
      {"actuators",
       section({
           {"thrust_n_per_pct", number(a.thrust_n_per_pct, R::kNonNegative)},
           {"thrust_gain", number(a.thrust_gain, R::kNonNegative)},
           {"max_thrust_n", number(a.max_thrust_n, R::kPositive)},
           {"dead_band_half_width_us", number(a.dead_band_half_width_us, R::kNonNegative)},
           {"motor_rate_pct_per_s", number(a.motor_rate_pct_per_s, R::kPositive)},
           {"rudder_torque_n_m_per_speed2",
            number(a.rudder_torque_n_m_per_speed2, R::kNonNegative)},
           {"rudder_min_speed_mps", number(a.rudder_min_speed_mps, R::kNonNegative)},
           {"rudder_gain", number(a.rudder_gain, R::kNonNegative)},
       })},
      {"controller", section({
                         {"heading_kp", number(c.heading_kp, R::kNonNegative)},
                         {"heading_ki", number(c.heading_ki, R::kNonNegative)},
                         {"heading_kd", number(c.heading_kd, R::kNonNegative)},
                         {"integral_limit_pct", number(c.integral_limit_pct, R::kNonNegative)},
                         {"throttle_pct_per_mps", number(c.throttle_pct_per_mps, R::kNonNegative)},
                         {"max_speed_mps", number(c.max_speed_mps, R::kPositive)},
                     })},
      {"mission_settings",
       section({
           {"speed_mps", number(m.speed_mps, R::kNonNegative)},
           {"initial_heading_deg", number(m.initial_heading_deg, R::kFinite)},
           {"leg_min_s", number(m.leg_min_s, R::kPositive)},
           {"leg_max_s", number(m.leg_max_s, R::kPositive)},
           {"turn_min_deg", number(m.turn_min_deg, R::kNonNegative)},
           {"turn_max_deg", number(m.turn_max_deg, R::kNonNegative)},
           {"zigzag_amplitude_deg", number(m.zigzag_amplitude_deg, R::kNonNegative)},
           {"zigzag_half_period_s", number(m.zigzag_half_period_s, R::kPositive)},
           {"survey_line_length_m", number(m.survey_line_length_m, R::kPositive)},
           {"survey_line_spacing_m", number(m.survey_line_spacing_m, R::kPositive)},
           {"waypoint_radius_m", number(m.waypoint_radius_m, R::kPositive)},
           {"step_throttle_pct", number(m.step_throttle_pct, R::kFinite)},
           {"step_time_s", number(m.step_time_s, R::kNonNegative)},
           {"tank_sample_rate_hz", number(m.tank_sample_rate_hz, R::kPositive)},
           {"tank_distance_noise_m", number(m.tank_distance_noise_m, R::kNonNegative)},
           {"tank_speed_noise_mps", number(m.tank_speed_noise_mps, R::kNonNegative)},
           {"ramp_throttle_pct", number(m.ramp_throttle_pct, R::kFinite)},
           {"ramp_rudder_pct", number(m.ramp_rudder_pct, R::kFinite)},
           {"ramp_start_s", number(m.ramp_start_s, R::kNonNegative)},
       })},
      {"environment",
       section({
           {"current_speed_mps", number(e.current_speed_mps, R::kNonNegative)},
           {"current_toward_deg", number(e.current_toward_deg, R::kFinite)},
           {"disturbance_surge_std_n", number(e.disturbance_surge_std_n, R::kNonNegative)},
           {"disturbance_sway_std_n", number(e.disturbance_sway_std_n, R::kNonNegative)},
           {"disturbance_yaw_std_n_m", number(e.disturbance_yaw_std_n_m, R::kNonNegative)},
           {"disturbance_time_constant_s", number(e.disturbance_time_constant_s, R::kPositive)},
       })},
      {"gps", section({
                  {"rate_hz", number(g.rate_hz, R::kPositive)},
                  {"noise_variance_m2", number(g.noise_variance_m2, R::kNonNegative)},
                  {"bias_std_m", number(g.bias_std_m, R::kNonNegative)},
                  {"bias_time_constant_s", number(g.bias_time_constant_s, R::kPositive)},
                  {"quantization_deg", number(g.quantization_deg, R::kNonNegative)},
                  {"dropouts_per_hour", number(g.dropouts_per_hour, R::kNonNegative)},
                  {"dropout_mean_s", number(g.dropout_mean_s, R::kPositive)},
                  {"outlier_probability", number(g.outlier_probability, R::kProbability)},
                  {"outlier_std_m", number(g.outlier_std_m, R::kNonNegative)},
                  {"sog_noise_std_mps", number(g.sog_noise_std_mps, R::kNonNegative)},
                  {"hdop_mean", number(g.hdop_mean, R::kPositive)},
                  {"hdop_std", number(g.hdop_std, R::kNonNegative)},
                  {"timestamp_jitter_s", number(g.timestamp_jitter_s, R::kNonNegative)},
              })},
      {"compass", section({
                      {"rate_hz", number(k.rate_hz, R::kPositive)},
                      {"noise_std_deg", number(k.noise_std_deg, R::kNonNegative)},
                      {"bias_deg", number(k.bias_deg, R::kFinite)},
                      {"quantization_deg", number(k.quantization_deg, R::kNonNegative)},
                      {"timestamp_jitter_s", number(k.timestamp_jitter_s, R::kNonNegative)},
                  })},
      {"origin", section({
                     {"lat_deg", number(o.lat_deg, R::kFinite)},
                     {"lon_deg", number(o.lon_deg, R::kFinite)},
                     {"height_m", number(o.height_m, R::kFinite)},
                 })},
  });
}

void apply_overrides(Scenario& scenario, const ScenarioOverrides& overrides) {
  if (overrides.has_seed) scenario.seed = overrides.seed;
  if (overrides.has_duration) scenario.duration_s = overrides.duration_s;
}

}  // namespace

std::string mission_name(Mission mission) {
  for (const auto& [candidate, name] : kMissionNames) {
    if (candidate == mission) return name;
  }
  return "unknown";
}

Mission parse_mission(const std::string& name, const std::string& what) {
  for (const auto& [mission, candidate] : kMissionNames) {
    if (name == candidate) return mission;
  }
  throw InputError(what + ": unknown mission '" + name + "' (known: " + known_missions() + ")");
}

Scenario default_scenario(Mission mission) {
  Scenario scenario;
  scenario.mission = mission;
  switch (mission) {
    case Mission::kTurns:
    case Mission::kSurvey:
      scenario.duration_s = 600.0;
      break;
    case Mission::kZigzag:
      scenario.duration_s = 300.0;
      break;
    case Mission::kStraight:
      scenario.duration_s = 15.0;
      break;
    case Mission::kTankStep:
    case Mission::kYawRamp:
      scenario.duration_s = mission == Mission::kTankStep ? 15.0 : 40.0;
      scenario.environment.current_speed_mps = 0.0;
      scenario.environment.disturbance_surge_std_n = 0.0;
      scenario.environment.disturbance_sway_std_n = 0.0;
      scenario.environment.disturbance_yaw_std_n_m = 0.0;
      break;
  }
  return scenario;
}

Scenario scenario_without_file(const ScenarioOverrides& overrides) {
  Scenario scenario = default_scenario(overrides.has_mission ? overrides.mission : Mission::kTurns);
  apply_overrides(scenario, overrides);
  validate_scenario(scenario, "command line");
  return scenario;
}

Scenario scenario_from_json_text(const std::string& text, const std::string& file,
                                 const ScenarioOverrides& overrides) {
  const json document = parse_json_text(text, file);
  if (!document.is_object()) {
    throw InputError(file + ": expected a JSON object at the top level, got " +
                     document.type_name());
  }

  Mission mission = Mission::kTurns;
  if (overrides.has_mission) {
    mission = overrides.mission;
  } else if (const auto found = document.find("mission"); found != document.end()) {
    if (!found->is_string()) {
      throw InputError(file + ": key 'mission': expected a mission name string, got " +
                       found->dump());
    }
    mission = parse_mission(found->get<std::string>(), file + ": key 'mission'");
  }

  Scenario scenario = default_scenario(mission);
  scenario_setter(scenario)(document, KeyContext{file, ""});
  apply_overrides(scenario, overrides);
  validate_scenario(scenario, file);
  return scenario;
}

Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path + ": cannot open the scenario file");
  std::ostringstream contents;
  contents << stream.rdbuf();
  return scenario_from_json_text(contents.str(), path, overrides);
}

void validate_scenario(const Scenario& s, const std::string& where) {
  const auto fail = [&where](const std::string& what) { throw InputError(where + ": " + what); };
  if (!(s.duration_s > 0.0) || s.duration_s > 7.0 * 24 * 3600) {
    fail("duration_s must be in (0, 604800] s, got " + std::to_string(s.duration_s));
  }
  if (s.integration_step_s > 0.05) fail("integration_step_s must be <= 0.05 s for RK4 accuracy");
  if (s.mission_settings.leg_min_s > s.mission_settings.leg_max_s) {
    fail("mission_settings.leg_min_s must not exceed mission_settings.leg_max_s");
  }
  if (s.mission_settings.turn_min_deg > s.mission_settings.turn_max_deg) {
    fail("mission_settings.turn_min_deg must not exceed mission_settings.turn_max_deg");
  }
  if (std::abs(s.origin.lat_deg) > 90.0) fail("origin.lat_deg must be in [-90, 90]");
  if (std::abs(s.origin.lon_deg) > 180.0) fail("origin.lon_deg must be in [-180, 180]");
  const double max_rate_hz = 1.0 / s.integration_step_s;
  if (s.gps.rate_hz > max_rate_hz || s.compass.rate_hz > max_rate_hz ||
      s.mission_settings.tank_sample_rate_hz > max_rate_hz) {
    fail("sensor rates must not exceed 1 / integration_step_s");
  }
  if (2.0 * s.gps.timestamp_jitter_s >= 1.0 / s.gps.rate_hz ||
      2.0 * s.compass.timestamp_jitter_s >= 1.0 / s.compass.rate_hz) {
    fail("timestamp_jitter_s must be less than half the sample period");
  }
  for (const double pct :
       {s.mission_settings.step_throttle_pct, s.mission_settings.ramp_throttle_pct,
        s.mission_settings.ramp_rudder_pct}) {
    if (std::abs(pct) > 100.0)
      fail("mission_settings throttle and rudder levels must be in [-100, 100]");
  }
}

}  // namespace jaia_aie::sim
