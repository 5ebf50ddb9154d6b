#pragma once
// The plant: the vehicle (sim/vehicle.hpp), its motor controller and the environment (current,
// wind-like disturbance), integrated in time.
#include "common/random.hpp"
#include "sim/scenario.hpp"
#include "sim/vehicle.hpp"

namespace jaia_aie::sim {

/// The vehicle, its actuators and the environment, advanced on a fixed RK4 grid; sample
/// instants between grid points split the step so that truth is exact at the sample time.
class Plant {
 public:
  explicit Plant(const Scenario& scenario);

  /// Starts at the steady straight-line speed of a constant throttle (motor already ramped).
  void start_at_steady_speed(double throttle_pct);

  void set_commands(double throttle_pct, double rudder_pct) {
    throttle_pct_ = throttle_pct;
    rudder_pct_ = rudder_pct;
  }

  /// Integrates up to `target_s` (never backwards).
  void advance_to(double target_s);

  const VehicleState& state() const { return state_; }
  double throttle_pct() const { return throttle_pct_; }
  double rudder_pct() const { return rudder_pct_; }
  double thrust_n() const { return thrust_from_motor(s_.actuators, motor_pct_); }
  double yaw_torque_n_m() const {
    return rudder_torque(s_.actuators, rudder_pct_, state_.surge_mps);
  }
  /// Velocity over ground (through the water plus the current), north and east.
  double ground_north_mps() const;
  double ground_east_mps() const;

 private:
  void integrate(double h);
  /// vehicle.crab_deg's hull asymmetry, added to `forces` at the current surge speed.
  void add_crab_forces(BodyForces& forces) const;

  const Scenario& s_;
  VehicleState state_;
  WaterCurrent current_;
  RandomStream disturbance_random_;
  GaussMarkov surge_disturbance_;
  GaussMarkov sway_disturbance_;
  GaussMarkov yaw_disturbance_;
  double time_s_ = 0.0;
  long long grid_index_ = 0;
  double motor_pct_ = 0.0;
  double throttle_pct_ = 0.0;
  double rudder_pct_ = 0.0;
};

}  // namespace jaia_aie::sim
