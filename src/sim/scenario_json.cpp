// The scenario JSON: one key per parameter, in the shape of the Scenario struct; unknown keys and
// out-of-range values are rejected with the key path (common/json_binding.hpp).
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "common/json_binding.hpp"
#include "common/json_text.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::sim {

namespace {

using nlohmann::json;
namespace rule = number_rule;

// Every value has a plausible range (docs/simulator.md): generous for a small surface vehicle,
// but bounded so that no value can make the integration diverge silently or run for ever (the
// run also stops with an error if the state diverges: simulator.cpp). Sample rates: 0.01 Hz to
// 1 kHz (and at most 1 / integration_step_s, checked in validate_scenario).
const NumberRule kSampleRate = number_rule::range(0.01, 1000.0);

/// A binder for a list of objects, each bound by the table `fields_of` makes for it; messages
/// name the entry, e.g. "key 'mission_settings.legs[2].throttle_pct'".
template <typename Item>
JsonBinder bind_list(std::vector<Item>& target, JsonFields (*fields_of)(Item&),
                     const char* expectation) {
  return [&target, fields_of, expectation](const JsonValue& value) {
    if (!value.json().is_array()) value.fail_expected(expectation);
    target.clear();
    for (std::size_t i = 0; i < value.json().size(); ++i) {
      Item item;
      const JsonObject entry(value.json()[i], value.source(),
                             value.path() + "[" + std::to_string(i) + "]");
      entry.bind(fields_of(item));
      target.push_back(item);
    }
  };
}

JsonFields leg_fields(MissionLeg& leg) {
  return {
      {"duration_s", bind_number(leg.duration_s, rule::range(1e-3, 604800.0))},
      {"heading_deg", bind_number(leg.heading_deg, rule::range(-3600.0, 3600.0))},
      {"throttle_pct", bind_number(leg.throttle_pct, rule::range(-100.0, 100.0))},
  };
}

JsonFields fix_quality_change_fields(FixQualityChange& c) {
  return {
      {"from_s", bind_number(c.from_s, rule::range(0.0, 604800.0))},
      {"quality",
       [&c](const JsonValue& value) { c.quality = static_cast<int>(value.integer(0, 8)); }},
      {"noise_sd_m", bind_number(c.noise_sd_m, rule::range(0.0, 1e4))},
      {"bias_scale", bind_number(c.bias_scale, rule::range(0.0, 10.0))},
      {"hdop_mean", bind_number(c.hdop_mean, rule::range(1e-2, 100.0))},
      {"reported_sd_m", bind_number(c.reported_sd_m, rule::range(0.0, 1e4))},
  };
}

JsonFields vehicle_fields(VehicleParameters& v) {
  return {
      {"surge_mass_kg", bind_number(v.surge_mass_kg, rule::range(0.1, 1e5))},
      {"sway_mass_kg", bind_number(v.sway_mass_kg, rule::range(0.1, 1e5))},
      {"yaw_inertia_kg_m2", bind_number(v.yaw_inertia_kg_m2, rule::range(1e-3, 1e5))},
      {"surge_linear_drag_n_s_per_m",
       bind_number(v.surge_linear_drag_n_s_per_m, rule::range(0.0, 1e5))},
      {"surge_quadratic_drag_n_s2_per_m2",
       bind_number(v.surge_quadratic_drag_n_s2_per_m2, rule::range(0.0, 1e5))},
      {"sway_linear_drag_n_s_per_m",
       bind_number(v.sway_linear_drag_n_s_per_m, rule::range(0.0, 1e5))},
      {"sway_quadratic_drag_n_s2_per_m2",
       bind_number(v.sway_quadratic_drag_n_s2_per_m2, rule::range(0.0, 1e5))},
      {"yaw_linear_drag_n_m_s", bind_number(v.yaw_linear_drag_n_m_s, rule::range(0.0, 1e5))},
      {"yaw_quadratic_drag_n_m_s2",
       bind_number(v.yaw_quadratic_drag_n_m_s2, rule::range(0.0, 1e5))},
      {"crab_deg", bind_number(v.crab_deg, rule::range(-45.0, 45.0))},
  };
}

JsonFields actuator_fields(ActuatorParameters& a) {
  return {
      {"thrust_n_per_pct", bind_number(a.thrust_n_per_pct, rule::range(0.0, 1e3))},
      {"thrust_gain", bind_number(a.thrust_gain, rule::range(0.0, 100.0))},
      {"max_thrust_n", bind_number(a.max_thrust_n, rule::range(1e-3, 1e5))},
      {"dead_band_half_width_us", bind_number(a.dead_band_half_width_us, rule::range(0.0, 1000.0))},
      {"motor_rate_pct_per_s", bind_number(a.motor_rate_pct_per_s, rule::range(1e-2, 1e6))},
      {"rudder_torque_n_m_per_speed2",
       bind_number(a.rudder_torque_n_m_per_speed2, rule::range(0.0, 1e3))},
      {"rudder_min_speed_mps", bind_number(a.rudder_min_speed_mps, rule::range(0.0, 100.0))},
      {"rudder_gain", bind_number(a.rudder_gain, rule::range(0.0, 100.0))},
  };
}

JsonFields controller_fields(ControllerParameters& c) {
  return {
      {"heading_kp", bind_number(c.heading_kp, rule::range(0.0, 1e4))},
      {"heading_ki", bind_number(c.heading_ki, rule::range(0.0, 1e4))},
      {"heading_kd", bind_number(c.heading_kd, rule::range(0.0, 1e4))},
      {"integral_limit_pct", bind_number(c.integral_limit_pct, rule::range(0.0, 100.0))},
      {"throttle_pct_per_mps", bind_number(c.throttle_pct_per_mps, rule::range(0.0, 1e3))},
      {"max_speed_mps", bind_number(c.max_speed_mps, rule::range(1e-3, 100.0))},
  };
}

JsonFields mission_fields(MissionParameters& m) {
  return {
      {"speed_mps", bind_number(m.speed_mps, rule::range(0.0, 100.0))},
      {"initial_heading_deg", bind_number(m.initial_heading_deg, rule::range(-3600.0, 3600.0))},
      {"leg_min_s", bind_number(m.leg_min_s, rule::range(1e-3, 1e6))},
      {"leg_max_s", bind_number(m.leg_max_s, rule::range(1e-3, 1e6))},
      {"turn_min_deg", bind_number(m.turn_min_deg, rule::range(0.0, 3600.0))},
      {"turn_max_deg", bind_number(m.turn_max_deg, rule::range(0.0, 3600.0))},
      {"zigzag_amplitude_deg", bind_number(m.zigzag_amplitude_deg, rule::range(0.0, 180.0))},
      {"zigzag_half_period_s", bind_number(m.zigzag_half_period_s, rule::range(1e-2, 1e6))},
      {"survey_line_length_m", bind_number(m.survey_line_length_m, rule::range(1e-2, 1e6))},
      {"survey_line_spacing_m", bind_number(m.survey_line_spacing_m, rule::range(1e-2, 1e6))},
      {"waypoint_radius_m", bind_number(m.waypoint_radius_m, rule::range(1e-2, 1e5))},
      {"step_throttle_pct", bind_number(m.step_throttle_pct, rule::range(-100.0, 100.0))},
      {"step_time_s", bind_number(m.step_time_s, rule::range(0.0, 1e6))},
      {"tank_sample_rate_hz", bind_number(m.tank_sample_rate_hz, kSampleRate)},
      {"tank_distance_noise_m", bind_number(m.tank_distance_noise_m, rule::range(0.0, 100.0))},
      {"tank_speed_noise_mps", bind_number(m.tank_speed_noise_mps, rule::range(0.0, 100.0))},
      {"ramp_throttle_pct", bind_number(m.ramp_throttle_pct, rule::range(-100.0, 100.0))},
      {"ramp_rudder_pct", bind_number(m.ramp_rudder_pct, rule::range(-100.0, 100.0))},
      {"ramp_start_s", bind_number(m.ramp_start_s, rule::range(0.0, 1e6))},
      {"legs", bind_list(m.legs, leg_fields,
                         "a list of legs {\"duration_s\", \"heading_deg\", \"throttle_pct\"}")},
  };
}

JsonFields environment_fields(EnvironmentParameters& e) {
  return {
      {"current_speed_mps", bind_number(e.current_speed_mps, rule::range(0.0, 10.0))},
      {"current_toward_deg", bind_number(e.current_toward_deg, rule::range(-3600.0, 3600.0))},
      {"disturbance_surge_std_n", bind_number(e.disturbance_surge_std_n, rule::range(0.0, 1e4))},
      {"disturbance_sway_std_n", bind_number(e.disturbance_sway_std_n, rule::range(0.0, 1e4))},
      {"disturbance_yaw_std_n_m", bind_number(e.disturbance_yaw_std_n_m, rule::range(0.0, 1e4))},
      {"disturbance_time_constant_s",
       bind_number(e.disturbance_time_constant_s, rule::range(1e-2, 1e7))},
      {"wind_force_n", bind_number(e.wind_force_n, rule::range(0.0, 1e4))},
      {"wind_toward_deg", bind_number(e.wind_toward_deg, rule::range(-3600.0, 3600.0))},
  };
}

JsonFields gps_fields(GpsParameters& g) {
  return {
      {"rate_hz", bind_number(g.rate_hz, kSampleRate)},
      {"noise_variance_m2", bind_number(g.noise_variance_m2, rule::range(0.0, 1e6))},
      {"bias_std_m", bind_number(g.bias_std_m, rule::range(0.0, 1e4))},
      {"bias_time_constant_s", bind_number(g.bias_time_constant_s, rule::range(1e-2, 1e7))},
      {"quantization_deg", bind_number(g.quantization_deg, rule::zero_or_range(1e-9, 1.0))},
      {"dropouts_per_hour", bind_number(g.dropouts_per_hour, rule::range(0.0, 3600.0))},
      {"dropout_mean_s", bind_number(g.dropout_mean_s, rule::range(1e-2, 1e5))},
      {"outlier_probability", bind_number(g.outlier_probability, rule::probability())},
      {"outlier_std_m", bind_number(g.outlier_std_m, rule::range(0.0, 1e5))},
      {"sog_noise_std_mps", bind_number(g.sog_noise_std_mps, rule::range(0.0, 100.0))},
      {"hdop_mean", bind_number(g.hdop_mean, rule::range(1e-2, 100.0))},
      {"hdop_std", bind_number(g.hdop_std, rule::range(0.0, 100.0))},
      {"timestamp_jitter_s", bind_number(g.timestamp_jitter_s, rule::range(0.0, 10.0))},
      {"fix_quality_changes",
       bind_list(g.fix_quality_changes, fix_quality_change_fields,
                 "a list of changes {\"from_s\", \"quality\", ...} (docs/simulator.md)")},
  };
}

JsonFields compass_fields(CompassParameters& k) {
  return {
      {"rate_hz", bind_number(k.rate_hz, kSampleRate)},
      {"noise_std_deg", bind_number(k.noise_std_deg, rule::range(0.0, 180.0))},
      {"bias_deg", bind_number(k.bias_deg, rule::range(-360.0, 360.0))},
      {"bias_drift_std_deg", bind_number(k.bias_drift_std_deg, rule::range(0.0, 180.0))},
      {"bias_drift_time_constant_s",
       bind_number(k.bias_drift_time_constant_s, rule::range(1e-2, 1e7))},
      {"quantization_deg", bind_number(k.quantization_deg, rule::zero_or_range(1e-6, 90.0))},
      {"timestamp_jitter_s", bind_number(k.timestamp_jitter_s, rule::range(0.0, 10.0))},
  };
}

JsonFields origin_fields(Origin& o) {
  return {
      {"lat_deg", bind_number(o.lat_deg, rule::range(-90.0, 90.0))},
      {"lon_deg", bind_number(o.lon_deg, rule::range(-180.0, 180.0))},
      {"height_m", bind_number(o.height_m, rule::range(-1e4, 1e5))},
  };
}

const char* const kMissionExpectation = "a mission name string";

JsonFields scenario_fields(Scenario& s) {
  return {
      {"mission",
       [](const JsonValue& value) {
         // Read first (it selects the defaults); checked here even when --mission overrides it.
         parse_mission(value.text(kMissionExpectation), value.where());
       }},
      {"duration_s", bind_number(s.duration_s, rule::range(1e-3, 604800.0))},
      {"seed",
       [&s](const JsonValue& value) {
         s.seed =
             value.unsigned_integer(std::numeric_limits<std::uint64_t>::max(), "an integer >= 0");
       }},
      {"integration_step_s", bind_number(s.integration_step_s, rule::range(1e-4, 0.05))},
      {"start_time_s", bind_number(s.start_time_s, rule::range(-1e11, 1e11))},
      {"start_unix_time_us",
       [&s](const JsonValue& value) {
         s.start_unix_time_us = static_cast<std::int64_t>(value.unsigned_integer(
             static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()),
             "an integer >= 0 (µs since the Unix epoch)"));
       }},
      {"vehicle", bind_object(vehicle_fields(s.vehicle))},
      {"actuators", bind_object(actuator_fields(s.actuators))},
      {"controller", bind_object(controller_fields(s.controller))},
      {"mission_settings", bind_object(mission_fields(s.mission_settings))},
      {"environment", bind_object(environment_fields(s.environment))},
      {"gps", bind_object(gps_fields(s.gps))},
      {"compass", bind_object(compass_fields(s.compass))},
      {"origin", bind_object(origin_fields(s.origin))},
  };
}

void apply_overrides(Scenario& scenario, const ScenarioOverrides& overrides) {
  if (overrides.has_seed) scenario.seed = overrides.seed;
  if (overrides.has_duration) scenario.duration_s = overrides.duration_s;
}

}  // namespace

Scenario scenario_without_file(const ScenarioOverrides& overrides) {
  Scenario scenario = default_scenario(overrides.has_mission ? overrides.mission : Mission::kTurns);
  apply_overrides(scenario, overrides);
  validate_scenario(scenario, "command line");
  return scenario;
}

Scenario scenario_from_json_text(const std::string& text, const std::string& file,
                                 const ScenarioOverrides& overrides) {
  const json document = parse_json_text(text, file);
  const JsonObject root(document, file);

  Mission mission = Mission::kTurns;
  if (overrides.has_mission) {
    mission = overrides.mission;
  } else if (root.has("mission")) {
    const JsonValue value = root.member("mission");
    mission = parse_mission(value.text(kMissionExpectation), value.where());
  }

  Scenario scenario = default_scenario(mission);
  root.bind(scenario_fields(scenario));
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

}  // namespace jaia_aie::sim
