#pragma once
// What the vehicle is told to do: the missions' heading setpoints, Jaiabot's heading PID and its
// open-loop throttle table.
#include <utility>
#include <vector>

#include "sim/scenario.hpp"

namespace jaia_aie::sim {

/// Missions that steer on the compass and the GPS (the others are open-loop tests).
bool is_closed_loop(Mission mission);

/// Jaiabot's throttle table: throttle = throttle_pct_per_mps · min(speed, max_speed), ±100 %.
double table_throttle_pct(const ControllerParameters& controller, double speed_mps);

/// Jaiabot's heading PID: error in degrees (wrapped to ±180), derivative on the error.
class HeadingPid {
 public:
  explicit HeadingPid(const ControllerParameters& parameters) : p_(parameters) {}

  /// Rudder % for the heading error at `time_s`.
  double update(double desired_deg, double measured_deg, double time_s);

 private:
  ControllerParameters p_;
  bool has_previous_ = false;
  double previous_error_ = 0.0;
  double previous_time_s_ = 0.0;
  double integral_ = 0.0;
};

/// Heading setpoints of the closed-loop missions.
class MissionPlan {
 public:
  explicit MissionPlan(const Scenario& scenario);

  /// `north_m`, `east_m`: the vehicle's own idea of where it is (its latest GPS fix).
  double desired_heading_deg(double time_s, double north_m, double east_m);

  /// The throttle at `time_s`: the leg's in the `legs` mission, else the throttle table's.
  double throttle_pct(double time_s) const;

 private:
  struct Leg {
    double start_s;
    double heading_deg;
  };

  /// Lawn-mower corners: line j runs at offset j·spacing to starboard, alternately out and back.
  std::pair<double, double> waypoint(long long index) const;

  /// The `legs` mission's leg in force at `time_s` (the last one after the end).
  const MissionLeg& scripted_leg(double time_s) const;

  const Scenario& scenario_;
  const MissionParameters& settings_;
  std::vector<Leg> legs_;
  std::vector<double> scripted_starts_s_;  // legs mission: when each leg starts
  long long waypoint_index_ = 0;
};

}  // namespace jaia_aie::sim
