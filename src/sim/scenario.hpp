#pragma once
// Every parameter of a simulation run, with its documented default, and the scenario JSON that
// overrides them. Units are in the names (SI unless a suffix says otherwise).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace jaia_aie::sim {

enum class Mission { kTurns, kStraight, kZigzag, kSurvey, kTankStep, kYawRamp, kLegs };

/// "turns", "straight", "zigzag", "survey", "tank_step", "yaw_ramp", "legs".
std::string mission_name(Mission mission);
/// Throws InputError naming `what` (e.g. "--mission") for an unknown name.
Mission parse_mission(const std::string& name, const std::string& what);

/// 3-DOF surface rigid body (Fossen): masses include added mass, so the Coriolis/centripetal
/// terms couple surge, sway and yaw; drag is linear + quadratic in each axis.
struct VehicleParameters {
  double surge_mass_kg = 3.0;                      ///< m11 = m - X_u̇
  double sway_mass_kg = 3.6;                       ///< m22 = m - Y_v̇
  double yaw_inertia_kg_m2 = 0.35;                 ///< m33 = I_z - N_ṙ
  double surge_linear_drag_n_s_per_m = 1.811;      ///< X_u
  double surge_quadratic_drag_n_s2_per_m2 = 0.05;  ///< X_u|u|
  double sway_linear_drag_n_s_per_m = 40.0;        ///< Y_v
  double sway_quadratic_drag_n_s2_per_m2 = 10.0;   ///< Y_v|v|
  double yaw_linear_drag_n_m_s = 0.809;            ///< N_r [N·m·s/rad]
  double yaw_quadratic_drag_n_m_s2 = 0.05;         ///< N_r|r| [N·m·s²/rad²]
  /// Hull or thrust-line asymmetry: on a straight course in still water the boat moves at this
  /// angle to starboard of its heading (a sway velocity u·tan(crab)), without rudder trim.
  double crab_deg = 0.0;
};

/// Motor and rudder: what the vehicle produces is not what is commanded.
struct ActuatorParameters {
  double thrust_n_per_pct = 0.0955;        ///< nominal thrust per % motor outside the dead band
  double thrust_gain = 0.9;                ///< the "unknown" gain on the nominal thrust
  double max_thrust_n = 6.0;               ///< saturation of the motor
  double dead_band_half_width_us = 100.0;  ///< PWM = 1500 + 4·motor µs; no thrust inside ±this
  double motor_rate_pct_per_s = 500.0;     ///< motor controller ramp
  double rudder_torque_n_m_per_speed2 = 0.2;  ///< yaw torque at 100 % rudder per (m/s)²
  double rudder_min_speed_mps = 0.3;  ///< torque ∝ (u² + this²): the vehicle turns slowly at rest
  double rudder_gain = 1.0;           ///< the "unknown" gain on the rudder torque
};

/// Jaiabot's heading PID (heading error in degrees → rudder %) and open-loop throttle table.
struct ControllerParameters {
  double heading_kp = 0.7;
  double heading_ki = 0.005;
  double heading_kd = 0.2;
  double integral_limit_pct = 20.0;    ///< anti-windup: |Ki·∫e| is clamped to this
  double throttle_pct_per_mps = 20.0;  ///< throttle table: throttle = this · target speed
  double max_speed_mps = 3.0;          ///< target speeds are clamped to this
};

/// One leg of the `legs` mission: the heading PID holds `heading_deg` at a fixed throttle
/// (negative: astern; inside the motor's dead band, e.g. 0: the boat drifts).
struct MissionLeg {
  double duration_s = 60.0;
  double heading_deg = 0.0;
  double throttle_pct = 40.0;
};

/// What each mission does. Only the fields of the selected mission are used.
struct MissionParameters {
  double speed_mps = 2.0;            ///< target speed (turns, straight, zigzag, survey)
  double initial_heading_deg = 0.0;  ///< starting heading, true, clockwise from north
  double leg_min_s = 20.0;           ///< turns: leg length drawn uniformly in [min, max]
  double leg_max_s = 40.0;
  double turn_min_deg = 45.0;            ///< turns: heading change drawn uniformly in [min, max]
  double turn_max_deg = 180.0;           ///<        with a random direction
  double zigzag_amplitude_deg = 30.0;    ///< zigzag: heading alternates ±this about the initial
  double zigzag_half_period_s = 15.0;    ///< zigzag: time on each side
  double survey_line_length_m = 100.0;   ///< survey: lines along the initial heading
  double survey_line_spacing_m = 20.0;   ///< survey: offset to starboard between lines
  double waypoint_radius_m = 5.0;        ///< survey: a waypoint counts as reached within this
  double step_throttle_pct = 40.0;       ///< tank_step: throttle after the step
  double step_time_s = 1.0;              ///< tank_step: when the step happens
  double tank_sample_rate_hz = 10.0;     ///< tank_step: speed/distance sensor rate
  double tank_distance_noise_m = 0.005;  ///< tank_step: white noise on distance_m
  double tank_speed_noise_mps = 0.02;    ///< tank_step: white noise on speed_mps
  double ramp_throttle_pct = 40.0;       ///< yaw_ramp: constant throttle (starts at steady speed)
  double ramp_rudder_pct = 15.0;         ///< yaw_ramp: fixed rudder after ramp_start_s
  double ramp_start_s = 10.0;            ///< yaw_ramp: rudder is 0 before this
  std::vector<MissionLeg> legs;          ///< legs: in order; the last one holds to the end
};

struct EnvironmentParameters {
  double current_speed_mps = 0.1;         ///< constant current
  double current_toward_deg = 45.0;       ///< direction the current flows toward, true
  double disturbance_surge_std_n = 0.2;   ///< wind-like Gauss–Markov force, body x
  double disturbance_sway_std_n = 0.2;    ///< body y
  double disturbance_yaw_std_n_m = 0.01;  ///< torque
  double disturbance_time_constant_s = 30.0;
  /// Steady wind force on the hull, fixed in the earth frame: it pushes the boat sideways (a
  /// crab that changes with heading and speed) and makes a stopped boat drift downwind.
  double wind_force_n = 0.0;
  double wind_toward_deg = 0.0;  ///< direction the wind pushes toward, true
};

/// From `from_s` on, the receiver's fixes have this GGA quality and error (gps.fix_quality_changes:
/// RTK fixed → float → autonomous → no fix and back). Unset values keep the gps section's.
struct FixQualityChange {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double from_s = 0.0;
  int quality = 1;                ///< GGA quality written to gps_quality; 0: no fix (no GPS row)
  double noise_sd_m = kUnset;     ///< white error per axis (unset: √noise_variance_m2)
  double bias_scale = 1.0;        ///< fraction of the correlated error the fixes carry
  double hdop_mean = kUnset;      ///< unset: hdop_mean of the gps section
  double reported_sd_m = kUnset;  ///< written to fix_sd_m (NMEA GST's σ); unset: empty cell
};

/// A u-blox NEO-M8-class receiver (docs/simulator.md says where each default comes from).
struct GpsParameters {
  double rate_hz = 5.0;
  double noise_variance_m2 = 2.23;  ///< white noise per axis (north, east): the paper's V_GPS
  /// Correlated error ("bias") per axis, first-order Gauss–Markov: stationary std and time
  /// constant. With the white part the horizontal error has CEP ≈ 2.5 m, the NEO-M8's figure.
  double bias_std_m = 1.5;
  double bias_time_constant_s = 120.0;
  double quantization_deg = 1e-7;      ///< lat/lon resolution (0: none)
  double dropouts_per_hour = 6.0;      ///< rate at which gaps start
  double dropout_mean_s = 3.0;         ///< mean gap length (exponential)
  double outlier_probability = 0.002;  ///< per fix
  double outlier_std_m = 15.0;         ///< per axis, added to an outlier fix
  double sog_noise_std_mps = 0.05;     ///< per axis on the ground velocity → sog, cog
  double hdop_mean = 0.9;
  double hdop_std = 0.05;
  double timestamp_jitter_s = 0.003;  ///< uniform in ±this
  /// Empty: every fix autonomous (the M8 budget above) and no gps_quality, fix_sd_m columns.
  std::vector<FixQualityChange> fix_quality_changes;
};

/// A magnetic AHRS heading (BNO055/BNO08x class; docs/simulator.md).
struct CompassParameters {
  double rate_hz = 10.0;
  double noise_std_deg = 1.0;
  double bias_deg = 1.5;  ///< constant part of the bias (a calibration residual)
  /// Slowly drifting part of the bias, first-order Gauss–Markov: stationary std and time
  /// constant (the magnetic environment and the calibration change over minutes).
  double bias_drift_std_deg = 1.0;
  double bias_drift_time_constant_s = 600.0;
  double quantization_deg = 0.1;      ///< 0: none
  double timestamp_jitter_s = 0.003;  ///< uniform in ±this
};

struct Origin {
  double lat_deg = 35.4306;  ///< Lake Lure, North Carolina (a Lake Allure-like site)
  double lon_deg = -82.2046;
  double height_m = 0.0;
};

struct Scenario {
  Mission mission = Mission::kTurns;
  double duration_s = 600.0;
  std::uint64_t seed = 1;
  double integration_step_s = 0.01;                    ///< RK4 step
  double start_time_s = 0.0;                           ///< time_s of the first instant
  std::int64_t start_unix_time_us = 1718452800000000;  ///< time_us of the first instant
  VehicleParameters vehicle;
  ActuatorParameters actuators;
  ControllerParameters controller;
  MissionParameters mission_settings;
  EnvironmentParameters environment;
  GpsParameters gps;
  CompassParameters compass;
  Origin origin;
};

/// The defaults for `mission`: identification tests run in calm water (no current or
/// disturbance) and have shorter durations.
Scenario default_scenario(Mission mission);

/// Options given on the command line; they override the file.
struct ScenarioOverrides {
  bool has_seed = false;
  std::uint64_t seed = 0;
  bool has_mission = false;
  Mission mission = Mission::kTurns;
  bool has_duration = false;
  double duration_s = 0.0;
};

/// Builds the scenario from JSON text (`file` names it in messages): the mission is taken from
/// the overrides, else the text, else "turns"; its defaults are then overridden by the text and
/// finally by the other overrides. Throws InputError naming the file and the key path.
Scenario scenario_from_json_text(const std::string& text, const std::string& file,
                                 const ScenarioOverrides& overrides);

/// Reads the file and calls scenario_from_json_text.
Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides);

/// Defaults for the mission of `overrides` (or turns), then the overrides.
Scenario scenario_without_file(const ScenarioOverrides& overrides);

/// Throws InputError ("`where`: ...") if parameters contradict each other or are out of range.
void validate_scenario(const Scenario& scenario, const std::string& where);

}  // namespace jaia_aie::sim
