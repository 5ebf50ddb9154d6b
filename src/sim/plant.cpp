#include "sim/plant.hpp"

#include <algorithm>
#include <cmath>

#include "jaia_aie/angles.hpp"
#include "sim/random_streams.hpp"

namespace jaia_aie::sim {

Plant::Plant(const Scenario& scenario)
    : s_(scenario),
      disturbance_random_(scenario.seed, kDisturbanceStream),
      surge_disturbance_(scenario.environment.disturbance_surge_std_n,
                         scenario.environment.disturbance_time_constant_s),
      sway_disturbance_(scenario.environment.disturbance_sway_std_n,
                        scenario.environment.disturbance_time_constant_s),
      yaw_disturbance_(scenario.environment.disturbance_yaw_std_n_m,
                       scenario.environment.disturbance_time_constant_s) {
  const double toward = scenario.environment.current_toward_deg / kDegreesPerRadian;
  current_.north_mps = scenario.environment.current_speed_mps * std::cos(toward);
  current_.east_mps = scenario.environment.current_speed_mps * std::sin(toward);
  surge_disturbance_.start(disturbance_random_);
  sway_disturbance_.start(disturbance_random_);
  yaw_disturbance_.start(disturbance_random_);
  state_.heading_rad = scenario.mission_settings.initial_heading_deg / kDegreesPerRadian;
}

void Plant::start_at_steady_speed(double throttle_pct) {
  motor_pct_ = throttle_pct;
  state_.surge_mps = steady_surge_speed(s_.vehicle, thrust_from_motor(s_.actuators, motor_pct_));
}

void Plant::advance_to(double target_s) {
  const double step = s_.integration_step_s;
  while (time_s_ < target_s) {
    const double next_grid = static_cast<double>(grid_index_ + 1) * step;
    const double end = std::min(next_grid, target_s);
    integrate(end - time_s_);
    time_s_ = end;
    if (end == next_grid) {
      ++grid_index_;
      // The disturbance is held over each grid interval so that its realisation does not
      // depend on where the sample instants split the steps.
      surge_disturbance_.step(disturbance_random_, step);
      sway_disturbance_.step(disturbance_random_, step);
      yaw_disturbance_.step(disturbance_random_, step);
    }
  }
}

double Plant::ground_north_mps() const {
  return state_.surge_mps * std::cos(state_.heading_rad) -
         state_.sway_mps * std::sin(state_.heading_rad) + current_.north_mps;
}

double Plant::ground_east_mps() const {
  return state_.surge_mps * std::sin(state_.heading_rad) +
         state_.sway_mps * std::cos(state_.heading_rad) + current_.east_mps;
}

void Plant::integrate(double h) {
  if (!(h > 0.0)) return;
  // Motor controller ramp: the motor follows the throttle at a limited rate (held per step).
  const double max_change = s_.actuators.motor_rate_pct_per_s * h;
  motor_pct_ += std::clamp(throttle_pct_ - motor_pct_, -max_change, max_change);
  BodyForces forces;
  forces.surge_n = thrust_n() + surge_disturbance_.value();
  forces.sway_n = sway_disturbance_.value();
  forces.yaw_n_m = yaw_torque_n_m() + yaw_disturbance_.value();
  // The effects below are added only when set, so that a scenario without them keeps its bits.
  if (s_.vehicle.crab_deg != 0.0) add_crab_forces(forces);
  if (s_.environment.wind_force_n != 0.0) {
    const double relative = s_.environment.wind_toward_deg / kDegreesPerRadian - state_.heading_rad;
    forces.surge_n += s_.environment.wind_force_n * std::cos(relative);
    forces.sway_n += s_.environment.wind_force_n * std::sin(relative);
  }
  state_ = rk4_step(s_.vehicle, state_, forces, current_, h);
}

void Plant::add_crab_forces(BodyForces& forces) const {
  // The sway force whose drag balance is the sway v* = u·tan(crab), and the yaw moment that
  // cancels the Munk moment −(m22 − m11)·u·v* it would raise: a steady crab without rudder trim.
  const VehicleParameters& p = s_.vehicle;
  const double u = state_.surge_mps;
  const double sway = u * std::tan(p.crab_deg / kDegreesPerRadian);
  forces.sway_n +=
      (p.sway_linear_drag_n_s_per_m + p.sway_quadratic_drag_n_s2_per_m2 * std::abs(sway)) * sway;
  forces.yaw_n_m += (p.sway_mass_kg - p.surge_mass_kg) * u * sway;
}

}  // namespace jaia_aie::sim
