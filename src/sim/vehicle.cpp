#include "sim/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace jaia_aie::sim {

VehicleState state_derivative(const VehicleParameters& p, const VehicleState& s,
                              const BodyForces& forces, const WaterCurrent& current) {
  const double u = s.surge_mps;
  const double v = s.sway_mps;
  const double r = s.yaw_rate_rad_s;
  const double cos_heading = std::cos(s.heading_rad);
  const double sin_heading = std::sin(s.heading_rad);
  VehicleState d;
  d.north_m = u * cos_heading - v * sin_heading + current.north_mps;
  d.east_m = u * sin_heading + v * cos_heading + current.east_mps;
  d.heading_rad = r;
  d.surge_mps = (p.sway_mass_kg * v * r - surge_drag(p, u) + forces.surge_n) / p.surge_mass_kg;
  d.sway_mps =
      (-p.surge_mass_kg * u * r -
       (p.sway_linear_drag_n_s_per_m + p.sway_quadratic_drag_n_s2_per_m2 * std::abs(v)) * v +
       forces.sway_n) /
      p.sway_mass_kg;
  d.yaw_rate_rad_s =
      (-(p.sway_mass_kg - p.surge_mass_kg) * u * v -
       (p.yaw_linear_drag_n_m_s + p.yaw_quadratic_drag_n_m_s2 * std::abs(r)) * r + forces.yaw_n_m) /
      p.yaw_inertia_kg_m2;
  return d;
}

namespace {

VehicleState add_scaled(const VehicleState& s, const VehicleState& d, double h) {
  return {s.north_m + h * d.north_m,         s.east_m + h * d.east_m,
          s.heading_rad + h * d.heading_rad, s.surge_mps + h * d.surge_mps,
          s.sway_mps + h * d.sway_mps,       s.yaw_rate_rad_s + h * d.yaw_rate_rad_s};
}

}  // namespace

VehicleState rk4_step(const VehicleParameters& vehicle, const VehicleState& state,
                      const BodyForces& forces, const WaterCurrent& current, double step_s) {
  const VehicleState k1 = state_derivative(vehicle, state, forces, current);
  const VehicleState k2 =
      state_derivative(vehicle, add_scaled(state, k1, 0.5 * step_s), forces, current);
  const VehicleState k3 =
      state_derivative(vehicle, add_scaled(state, k2, 0.5 * step_s), forces, current);
  const VehicleState k4 = state_derivative(vehicle, add_scaled(state, k3, step_s), forces, current);
  VehicleState sum = k1;
  sum = add_scaled(sum, k2, 2.0);
  sum = add_scaled(sum, k3, 2.0);
  sum = add_scaled(sum, k4, 1.0);
  return add_scaled(state, sum, step_s / 6.0);
}

double thrust_from_motor(const ActuatorParameters& a, double motor_pct) {
  constexpr double kPwmPerPct = 4.0;  // Jaiabot: PWM = 1500 + 4 · motor µs
  if (kPwmPerPct * std::abs(motor_pct) < a.dead_band_half_width_us) return 0.0;
  const double thrust = a.thrust_gain * a.thrust_n_per_pct * motor_pct;
  return std::clamp(thrust, -a.max_thrust_n, a.max_thrust_n);
}

double rudder_torque(const ActuatorParameters& a, double rudder_pct, double surge_mps) {
  const double speed_squared =
      surge_mps * surge_mps + a.rudder_min_speed_mps * a.rudder_min_speed_mps;
  return a.rudder_gain * a.rudder_torque_n_m_per_speed2 * (rudder_pct / 100.0) * speed_squared;
}

double surge_drag(const VehicleParameters& p, double u) {
  return (p.surge_linear_drag_n_s_per_m + p.surge_quadratic_drag_n_s2_per_m2 * std::abs(u)) * u;
}

double steady_surge_speed(const VehicleParameters& p, double thrust_n) {
  const double linear = p.surge_linear_drag_n_s_per_m;
  const double quadratic = p.surge_quadratic_drag_n_s2_per_m2;
  const double magnitude = std::abs(thrust_n);
  double speed = 0.0;
  if (quadratic == 0.0) {
    speed = linear > 0.0 ? magnitude / linear : 0.0;
  } else {
    // Root of q u² + l u − T = 0 in the cancellation-free form 2T / (l + √(l² + 4qT)).
    speed = 2.0 * magnitude / (linear + std::sqrt(linear * linear + 4.0 * quadratic * magnitude));
  }
  return thrust_n < 0.0 ? -speed : speed;
}

double surge_small_signal_a(const VehicleParameters& p, double u) {
  return (p.surge_linear_drag_n_s_per_m + 2.0 * p.surge_quadratic_drag_n_s2_per_m2 * std::abs(u)) /
         p.surge_mass_kg;
}

double yaw_small_signal_a(const VehicleParameters& p, double u) {
  // Linearisation of the sway and yaw equations about (u, v = 0, r = 0); the torque enters the
  // yaw row, so r/τ = (s − a11) / (m33 (s − λ1)(s − λ2)). A heading ramp under constant torque
  // lags its asymptote by 1/p1 + 1/p2 − 1/z = −trace/det + 1/a11, the lag of a first-order
  // model with a = 1/lag: that is the a a ramp fit recovers.
  const double a11 = -p.sway_linear_drag_n_s_per_m / p.sway_mass_kg;
  const double a12 = -p.surge_mass_kg * u / p.sway_mass_kg;
  const double a21 = -(p.sway_mass_kg - p.surge_mass_kg) * u / p.yaw_inertia_kg_m2;
  const double a22 = -p.yaw_linear_drag_n_m_s / p.yaw_inertia_kg_m2;
  if (a11 == 0.0) return -a22;  // no sway damping: treat yaw alone
  const double trace = a11 + a22;
  const double determinant = a11 * a22 - a12 * a21;
  return 1.0 / (-trace / determinant + 1.0 / a11);
}

}  // namespace jaia_aie::sim
