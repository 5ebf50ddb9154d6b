#include "sim/mission.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <tuple>

#include "common/random.hpp"
#include "jaia_aie/angles.hpp"
#include "sim/random_streams.hpp"

namespace jaia_aie::sim {

bool is_closed_loop(Mission mission) {
  return mission != Mission::kTankStep && mission != Mission::kYawRamp;
}

double table_throttle_pct(const ControllerParameters& controller, double speed_mps) {
  const double speed = std::min(speed_mps, controller.max_speed_mps);
  return std::clamp(controller.throttle_pct_per_mps * speed, -100.0, 100.0);
}

double HeadingPid::update(double desired_deg, double measured_deg, double time_s) {
  const double error = wrap_180(desired_deg - measured_deg);
  double derivative = 0.0;
  if (has_previous_) {
    const double dt = time_s - previous_time_s_;
    if (dt > 0.0) {
      integral_ += error * dt;
      derivative = wrap_180(error - previous_error_) / dt;
    }
  }
  if (p_.heading_ki > 0.0) {
    const double limit = p_.integral_limit_pct / p_.heading_ki;
    integral_ = std::clamp(integral_, -limit, limit);
  }
  has_previous_ = true;
  previous_error_ = error;
  previous_time_s_ = time_s;
  const double output =
      p_.heading_kp * error + p_.heading_ki * integral_ + p_.heading_kd * derivative;
  return std::clamp(output, -100.0, 100.0);
}

MissionPlan::MissionPlan(const Scenario& scenario)
    : scenario_(scenario), settings_(scenario.mission_settings) {
  if (scenario.mission == Mission::kTurns) {
    RandomStream random(scenario.seed, kMissionStream);
    double start = 0.0;
    double heading = settings_.initial_heading_deg;
    while (start <= scenario.duration_s) {
      legs_.push_back({start, wrap_360(heading)});
      start += random.uniform(settings_.leg_min_s, settings_.leg_max_s);
      const double turn = random.uniform(settings_.turn_min_deg, settings_.turn_max_deg);
      heading += random.uniform() < 0.5 ? -turn : turn;
    }
  }
  double start = 0.0;
  for (const MissionLeg& leg : settings_.legs) {
    scripted_starts_s_.push_back(start);
    start += leg.duration_s;
  }
}

const MissionLeg& MissionPlan::scripted_leg(double time_s) const {
  const auto after = std::upper_bound(scripted_starts_s_.begin(), scripted_starts_s_.end(), time_s);
  const auto index =
      after == scripted_starts_s_.begin() ? 0 : after - scripted_starts_s_.begin() - 1;
  return settings_.legs[static_cast<std::size_t>(index)];
}

double MissionPlan::throttle_pct(double time_s) const {
  if (scenario_.mission == Mission::kLegs) return scripted_leg(time_s).throttle_pct;
  return table_throttle_pct(scenario_.controller, settings_.speed_mps);
}

double MissionPlan::desired_heading_deg(double time_s, double north_m, double east_m) {
  switch (scenario_.mission) {
    case Mission::kTurns: {
      const auto after = std::upper_bound(legs_.begin(), legs_.end(), time_s,
                                          [](double t, const Leg& leg) { return t < leg.start_s; });
      return after == legs_.begin() ? legs_.front().heading_deg : std::prev(after)->heading_deg;
    }
    case Mission::kZigzag: {
      const auto half_periods =
          static_cast<long long>(std::floor(time_s / settings_.zigzag_half_period_s));
      const double side = half_periods % 2 == 0 ? 1.0 : -1.0;
      return wrap_360(settings_.initial_heading_deg + side * settings_.zigzag_amplitude_deg);
    }
    case Mission::kSurvey: {
      auto [north, east] = waypoint(waypoint_index_);
      while (std::hypot(north - north_m, east - east_m) < settings_.waypoint_radius_m) {
        ++waypoint_index_;
        std::tie(north, east) = waypoint(waypoint_index_);
      }
      return wrap_360(std::atan2(east - east_m, north - north_m) * kDegreesPerRadian);
    }
    case Mission::kLegs:
      return wrap_360(scripted_leg(time_s).heading_deg);
    default:
      return wrap_360(settings_.initial_heading_deg);
  }
}

std::pair<double, double> MissionPlan::waypoint(long long index) const {
  const long long line = index / 2;
  const double along = line % 2 == 0 ? settings_.survey_line_length_m : 0.0;
  const double across = static_cast<double>(line + index % 2) * settings_.survey_line_spacing_m;
  const double heading = settings_.initial_heading_deg / kDegreesPerRadian;
  const double north = along * std::cos(heading) - across * std::sin(heading);
  const double east = along * std::sin(heading) + across * std::cos(heading);
  return {north, east};
}

}  // namespace jaia_aie::sim
