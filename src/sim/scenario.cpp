#include "sim/scenario.hpp"

#include <cmath>
#include <utility>

#include "common/errors.hpp"

namespace jaia_aie::sim {

namespace {

constexpr std::pair<Mission, const char*> kMissionNames[] = {
    {Mission::kTurns, "turns"},        {Mission::kStraight, "straight"},
    {Mission::kZigzag, "zigzag"},      {Mission::kSurvey, "survey"},
    {Mission::kTankStep, "tank_step"}, {Mission::kYawRamp, "yaw_ramp"},
    {Mission::kLegs, "legs"},
};

std::string known_missions() {
  std::string names;
  for (const auto& [mission, name] : kMissionNames) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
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
    case Mission::kLegs:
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
  if (s.mission == Mission::kLegs && s.mission_settings.legs.empty()) {
    fail(
        "mission 'legs' needs mission_settings.legs (a list of {duration_s, heading_deg, "
        "throttle_pct})");
  }
  const auto& changes = s.gps.fix_quality_changes;
  for (std::size_t i = 1; i < changes.size(); ++i) {
    if (!(changes[i].from_s > changes[i - 1].from_s)) {
      fail("gps.fix_quality_changes: from_s must increase from one change to the next (entry " +
           std::to_string(i) + ")");
    }
  }
}

}  // namespace jaia_aie::sim
