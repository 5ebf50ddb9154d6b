#pragma once
// The simulated vehicle: 3-DOF surface rigid-body dynamics (Fossen), the motor and rudder, and
// the small-signal values the linear filter models should see.
#include "sim/scenario.hpp"

namespace jaia_aie::sim {

/// North-east-down kinematics; heading clockwise from north; body velocities relative to water.
struct VehicleState {
  double north_m = 0.0;
  double east_m = 0.0;
  double heading_rad = 0.0;
  double surge_mps = 0.0;       ///< u
  double sway_mps = 0.0;        ///< v (positive to starboard)
  double yaw_rate_rad_s = 0.0;  ///< r (positive clockwise seen from above)
};

/// Forces and moment acting on the body besides drag and Coriolis (thrust, rudder, wind).
struct BodyForces {
  double surge_n = 0.0;
  double sway_n = 0.0;
  double yaw_n_m = 0.0;
};

struct WaterCurrent {
  double north_mps = 0.0;
  double east_mps = 0.0;
};

/// Time derivative of the state:
///   m11 u̇ =  m22 v r − (X_u + X_u|u| |u|) u + τ_u
///   m22 v̇ = −m11 u r − (Y_v + Y_v|v| |v|) v + τ_v
///   m33 ṙ = −(m22 − m11) u v − (N_r + N_r|r| |r|) r + τ_r
///   ṅ = u cos ψ − v sin ψ + c_n,   ė = u sin ψ + v cos ψ + c_e,   ψ̇ = r
VehicleState state_derivative(const VehicleParameters& vehicle, const VehicleState& state,
                              const BodyForces& forces, const WaterCurrent& current);

/// One classical Runge–Kutta step of `step_s` with the forces held constant.
VehicleState rk4_step(const VehicleParameters& vehicle, const VehicleState& state,
                      const BodyForces& forces, const WaterCurrent& current, double step_s);

/// Thrust produced at motor level `motor_pct` (after the controller's ramp): zero inside the ESC
/// dead band (|PWM − 1500| = 4 |motor| < dead_band_half_width_us), else
/// gain · thrust_n_per_pct · motor, saturated at ±max_thrust_n.
double thrust_from_motor(const ActuatorParameters& actuators, double motor_pct);

/// Yaw torque of rudder command `rudder_pct` at surge speed u:
/// gain · rudder_torque_n_m_per_speed2 · (rudder / 100) · (u² + rudder_min_speed²).
double rudder_torque(const ActuatorParameters& actuators, double rudder_pct, double surge_mps);

/// Surge drag (X_u + X_u|u| |u|) u.
double surge_drag(const VehicleParameters& vehicle, double surge_mps);

/// Steady surge speed for a constant thrust on a straight course without current or wind:
/// the root of X_u|u| u² + X_u u = thrust (signed).
double steady_surge_speed(const VehicleParameters& vehicle, double thrust_n);

/// Small-signal surge exponent a = d(drag)/du / m11 = (X_u + 2 X_u|u| |u0|) / m11 at u0.
double surge_small_signal_a(const VehicleParameters& vehicle, double surge_mps);

/// Small-signal heading exponent at surge speed u0 on a straight course: the `a` of the
/// first-order yaw model whose heading ramp (constant rudder) lags like that of the linearised
/// sway–yaw pair (which includes the Munk moment): a = 1 / (1/p1 + 1/p2 − 1/z). Requires a
/// stable linearisation (det > 0).
double yaw_small_signal_a(const VehicleParameters& vehicle, double surge_mps);

}  // namespace jaia_aie::sim
