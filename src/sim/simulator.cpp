#include "sim/simulator.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "sim/mission.hpp"
#include "sim/plant.hpp"
#include "sim/random_streams.hpp"
#include "sim/sensors.hpp"

namespace jaia_aie::sim {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

/// Builds rows: the truth of the plant at an instant, and the local frame ↔ latitude/longitude.
class Recorder {
 public:
  Recorder(const Scenario& scenario, const Plant& plant)
      : plant_(plant),
        geodesy_(scenario.origin.lat_deg, scenario.origin.lon_deg, scenario.origin.height_m) {}

  LogRow truth_row(RowKind kind, double time_s) const {
    const VehicleState& state = plant_.state();
    LogRow row;
    row.kind = kind;
    row.time_s = time_s;
    row.true_north_m = state.north_m;
    row.true_east_m = state.east_m;
    to_lat_lon(state.north_m, state.east_m, row.true_lat_deg, row.true_lon_deg);
    row.true_heading_deg = wrap_360(state.heading_rad * kDegreesPerRadian);
    // Signed: negative when the boat moves astern (its ground velocity against the heading).
    const double north = plant_.ground_north_mps();
    const double east = plant_.ground_east_mps();
    const double ahead = north * std::cos(state.heading_rad) + east * std::sin(state.heading_rad);
    row.true_speed_mps = ahead < 0.0 ? -std::hypot(north, east) : std::hypot(north, east);
    row.true_surge_mps = state.surge_mps;
    row.true_yaw_rate_rad_s = state.yaw_rate_rad_s;
    row.true_distance_m = std::hypot(state.north_m, state.east_m);
    return row;
  }

  /// Commands and actuator truth, taken after the controller acted at this instant.
  void finish(LogRow& row) const {
    row.throttle_pct = plant_.throttle_pct();
    row.rudder_pct = plant_.rudder_pct();
    row.true_thrust_n = plant_.thrust_n();
    row.true_yaw_torque_nm = plant_.yaw_torque_n_m();
  }

  void to_lat_lon(double north_m, double east_m, double& lat_deg, double& lon_deg) const {
    double height = 0.0;
    geodesy_.Reverse(east_m, north_m, 0.0, lat_deg, lon_deg, height);
  }

 private:
  const Plant& plant_;
  GeographicLib::LocalCartesian geodesy_;
};

/// One run: the event loop over the sensors' sample instants and the open-loop switch.
class Simulation {
 public:
  Simulation(const Scenario& scenario, const RowSink& sink)
      : s_(scenario),
        sink_(sink),
        plant_(scenario),
        recorder_(scenario, plant_),
        plan_(scenario),
        pid_(scenario.controller),
        gps_(scenario),
        compass_(scenario),
        tank_(scenario),
        closed_loop_(is_closed_loop(scenario.mission)),
        uses_gps_(closed_loop_),
        uses_compass_(scenario.mission != Mission::kTankStep),
        uses_tank_(scenario.mission == Mission::kTankStep),
        gps_clock_(s_.gps.rate_hz, s_.gps.timestamp_jitter_s, s_.seed, kGpsJitterStream),
        compass_clock_(s_.compass.rate_hz, s_.compass.timestamp_jitter_s, s_.seed,
                       kCompassJitterStream),
        tank_clock_(s_.mission_settings.tank_sample_rate_hz, 0.0, s_.seed, kTankClockStream) {
    start_commands();
  }

  void run() {
    while (true) {
      const double gps_s = uses_gps_ ? gps_clock_.next_s() : kNever;
      const double compass_s = uses_compass_ ? compass_clock_.next_s() : kNever;
      const double tank_s = uses_tank_ ? tank_clock_.next_s() : kNever;
      const double next_s = std::min({switch_s_, gps_s, compass_s, tank_s});
      if (!(next_s <= s_.duration_s)) break;
      plant_.advance_to(next_s);
      check_state(next_s);
      if (next_s == switch_s_) {
        switch_commands();
      } else if (next_s == gps_s) {
        gps_sample(next_s);
      } else if (next_s == compass_s) {
        compass_sample(next_s);
      } else {
        tank_sample(next_s);
      }
    }
  }

 private:
  /// Closed-loop missions start at the table throttle; open-loop ones switch their commands
  /// once, at a known instant.
  void start_commands() {
    const MissionParameters& m = s_.mission_settings;
    if (closed_loop_) {
      plant_.set_commands(plan_.throttle_pct(0.0), 0.0);
    } else if (s_.mission == Mission::kTankStep) {
      plant_.set_commands(0.0, 0.0);
      switch_s_ = m.step_time_s;
    } else {
      plant_.start_at_steady_speed(m.ramp_throttle_pct);
      plant_.set_commands(m.ramp_throttle_pct, 0.0);
      switch_s_ = m.ramp_start_s;
    }
  }

  /// Stops with an error (exit 1) rather than write a log of infinities or empty truth cells
  /// when the scenario's values make the integration diverge.
  void check_state(double time_s) const {
    constexpr double kMaxSpeedMps = 100.0;     // beyond any small surface vehicle
    constexpr double kMaxYawRateRadS = 100.0;  // ~16 turns a second
    constexpr double kMaxDistanceM = 1e7;      // beyond the tangent plane's useful extent
    const VehicleState& x = plant_.state();
    const double speed = std::hypot(x.surge_mps, x.sway_mps);
    if (speed <= kMaxSpeedMps && std::fabs(x.yaw_rate_rad_s) <= kMaxYawRateRadS &&
        std::fabs(x.north_m) <= kMaxDistanceM && std::fabs(x.east_m) <= kMaxDistanceM &&
        std::isfinite(x.heading_rad))
      return;
    throw InputError("simulate: the vehicle's state diverged at t = " + shortest(time_s) +
                     " s (speed " + shortest(speed) + " m/s, yaw rate " +
                     shortest(x.yaw_rate_rad_s) +
                     " rad/s, limits 100 m/s and 100 rad/s): the scenario's vehicle, actuator "
                     "and environment values do not make a stable vehicle (docs/simulator.md)");
  }

  void switch_commands() {
    const MissionParameters& m = s_.mission_settings;
    if (s_.mission == Mission::kTankStep) {
      plant_.set_commands(m.step_throttle_pct, 0.0);
    } else {
      plant_.set_commands(m.ramp_throttle_pct, m.ramp_rudder_pct);
    }
    switch_s_ = kNever;
  }

  void gps_sample(double time_s) {
    LogRow row = recorder_.truth_row(RowKind::kGps, time_s);
    if (gps_.measure(row, plant_.ground_north_mps(), plant_.ground_east_mps())) {
      recorder_.to_lat_lon(row.gps_north_m, row.gps_east_m, row.lat_deg, row.lon_deg);
      row.lat_deg = quantize(row.lat_deg, s_.gps.quantization_deg);
      row.lon_deg = quantize(row.lon_deg, s_.gps.quantization_deg);
      believed_north_m_ = row.gps_north_m;
      believed_east_m_ = row.gps_east_m;
      recorder_.finish(row);
      sink_(row);
    }
    gps_clock_.advance();
  }

  /// The heading PID acts on each compass sample.
  void compass_sample(double time_s) {
    LogRow row = recorder_.truth_row(RowKind::kCompass, time_s);
    compass_.measure(row);
    if (closed_loop_) {
      const double desired = plan_.desired_heading_deg(time_s, believed_north_m_, believed_east_m_);
      plant_.set_commands(plan_.throttle_pct(time_s),
                          pid_.update(desired, row.heading_deg, time_s));
    }
    recorder_.finish(row);
    sink_(row);
    compass_clock_.advance();
  }

  void tank_sample(double time_s) {
    LogRow row = recorder_.truth_row(RowKind::kTank, time_s);
    tank_.measure(row);
    recorder_.finish(row);
    sink_(row);
    tank_clock_.advance();
  }

  const Scenario& s_;
  const RowSink& sink_;
  Plant plant_;
  Recorder recorder_;
  MissionPlan plan_;
  HeadingPid pid_;
  GpsModel gps_;
  CompassModel compass_;
  TankInstruments tank_;
  bool closed_loop_;
  bool uses_gps_;
  bool uses_compass_;
  bool uses_tank_;
  SampleClock gps_clock_;
  SampleClock compass_clock_;
  SampleClock tank_clock_;
  double switch_s_ = kNever;
  double believed_north_m_ = 0.0;  // the vehicle's own position: its latest GPS fix
  double believed_east_m_ = 0.0;
};

}  // namespace

void simulate(const Scenario& scenario, const RowSink& sink) {
  validate_scenario(scenario, "scenario");
  Simulation(scenario, sink).run();
}

SimulationResult simulate(const Scenario& scenario) {
  SimulationResult result;
  result.scenario = scenario;
  simulate(scenario, [&result](const LogRow& row) { result.rows.push_back(row); });
  return result;
}

}  // namespace jaia_aie::sim
