#pragma once
// The JSON configuration of jaia-aie: one document configures the grid step, the log reader
// and, per channel (surge, heading), the model, the noise, the adaptive input estimator, the
// nominal-input Kalman filter and the random-walk augmented Kalman filter. Every key has a
// default (the paper's values where it gives them), so no file is needed.
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/filter_names.hpp"
#include "jaia_aie/grid_defaults.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "jaia_aie/settings.hpp"
#include "jaia_aie/surge_source.hpp"

namespace jaia_aie {

enum class Channel { kSurge, kHeading };

/// The surge increment ΔS̄ measured from GPS: the distance between consecutive fixes (the
/// paper's), or T × the mean speed over ground over the step.
using SurgeMeasurement = SurgeSource;

/// The known-input KF's input: the constant kf.nominal_input, or the logged command
/// (throttle_pct for surge, rudder_pct for heading) through kf.command_* (docs/configuration.md).
enum class KfInput { kNominal, kCommand };

struct ModelConfig {
  // The effective continuous model (from a, b directly or from inertia and drag).
  double a = 0.0;
  double b = 1.0;
  double gain = 1.0;
  /// Set when the model was given physically (surge m, d; heading I, c): a = d/m, b = 1/m.
  std::optional<double> inertia;
  std::optional<double> drag;
};

/// <channel>.kf: the known-input KF's input.
struct KfConfig {
  double nominal_input = 1.0;  ///< the constant input (the paper's u = 1)
  KfInput input = KfInput::kNominal;
  /// command_scale, command_offset [%], command_dead_band [%]: with input = "command" the input is
  /// scale (c + offset) for a command |c| above the dead band, else 0. `identify log -o` fits the
  /// model for scale 1 (its k is inside b) and writes its offset.
  double command_scale = 1.0, command_offset = 0.0, command_dead_band = 0.0;

  /// The known-input KF's input for a command of `command_pct` (NaN: none yet, taken as 0).
  double command_input(double command_pct) const {
    const double c = command_pct == command_pct ? command_pct : 0.0;
    return (c < 0.0 ? -c : c) <= command_dead_band ? 0.0 : command_scale * (c + command_offset);
  }
};

struct ChannelConfig {
  Channel channel = Channel::kSurge;
  ModelConfig model;
  NoiseSettings<double> noise;
  AieSettings<double> aie;
  KfConfig kf;
  AugmentedKfSettings<double> augkf;
  SurgeMeasurement measurement = SurgeMeasurement::kGpsAlongHeading;  ///< surge only
  /// surge.measurement "auto" (the default): the log chooses "sog" or "gps_along_heading" at its
  /// first surge increment (SurgeMeasurementChoice, log/grid_step.hpp); until then `measurement`
  /// is "gps_along_heading". Every explicit value, and with_surge_measurement, clears it.
  bool measurement_from_log = true;
  bool V2_given = false;  ///< noise.V2 set by the user (else it follows the measurement)
  /// aie.max_abs_input set by the user (else it follows the model: steady_input_bound of
  /// kMaxSteadySpeedMps or kMaxSteadyYawRateRadPerS, jaia_aie/presets.hpp)
  bool max_abs_input_given = false;

  IncrementModel<double> make_model(double step_s) const {
    return IncrementModel<double>(model.a, model.b, model.gain, step_s);
  }
};

/// The compass bias's prior σ: the BNO080 data sheet's static heading error, 3.0° (Hillcrest
/// Labs 1000-3927). Without turns the bias is held near this prior (it cannot be told from a
/// cross-track current), so the library's generic 5° let a straight run's heading wander
/// further than the raw compass (docs/navigation.md, "The compass bias's prior").
inline constexpr double kCompassBiasSdDeg = 3.0;

/// How the navigation filter takes a fix of one GGA quality (navigation.fix_quality): used or
/// rejected, its σ per axis (unset: gps_sd_m's), and whether the GPS-bias state applies to it.
struct FixQualityRule {
  bool use = true;
  std::optional<double> sd_m;
  bool gps_bias = true;
};

/// GGA's fix qualities 0-8 and their names in the configuration.
inline constexpr int kFixQualities = 9;
inline constexpr const char* kFixQualityNames[kFixQualities] = {
    "invalid",   "autonomous",     "dgps",   "pps",       "rtk_fixed",
    "rtk_float", "dead_reckoning", "manual", "simulation"};

/// RTK fixed: a survey receiver's 0.01 m + 1 ppm CEP (u-blox ZED-F9P data sheet) is 0.0085 m σ
/// per axis at the base and 0.017 m at 10 km; 0.02 m covers baselines to ~12 km. Its error is
/// white at that level (no multi-minute drift to carry), so the GPS-bias state is off for it.
inline constexpr double kRtkFixedSdM = 0.02;
/// RTK float: decimetres while the ambiguities converge; 0.5 m σ is the upper part of what
/// receivers report for it (not measured here), again without the metre-level bias state.
inline constexpr double kRtkFloatSdM = 0.5;

/// The default rules: invalid, dead reckoning, manual and simulated positions rejected;
/// autonomous, DGPS and PPS fixes as the u-blox M8 budget (gps_sd_m, GPS-bias state on); RTK
/// fixed and float at their own σ, white.
inline std::array<FixQualityRule, kFixQualities> default_fix_quality() {
  std::array<FixQualityRule, kFixQualities> rules{};
  for (const int q : {0, 6, 7, 8}) rules[static_cast<std::size_t>(q)].use = false;
  rules[4] = {true, kRtkFixedSdM, false};
  rules[5] = {true, kRtkFloatSdM, false};
  return rules;
}

/// navigation.input_source: where each channel's input u comes from. "none" by default, as the
/// library: jaia_aie/navigation_settings.hpp says why.
struct InputSourceConfig {
  InputSource surge = kDefaultInputSource;
  InputSource heading = kDefaultInputSource;
};

/// navigation.gps_bias: the GPS-bias states (first-order Gauss–Markov per axis): on, σ 1.5 m,
/// τ 120 s.
struct GpsBiasConfig {
  bool enabled = true;
  double sd_m = 1.5;
  double time_constant_s = 120.0;
};

/// navigation.process_noise: the filter's process noise (NavigationSettings' speed.process_noise,
/// yaw.process_noise, heading_noise, current_noise, sway_noise); unset (null) = the library's
/// default for the input source. `jaia-aie tune --channels nav` sets them (docs/tuning.md).
struct ProcessNoiseConfig {
  std::optional<double> speed, yaw, heading, current, sway;
};

/// navigation.yaw_noise_schedule: the yaw-rate noise scheduled by the rudder command (the
/// library's YawNoiseSchedule; its full_command is full_command_pct here). Unset (null) = the
/// library's values, and enabled for the kinematic yaw rate (input_source.heading "none") only,
/// the source they were measured with (docs/navigation.md). A log without rudder_pct is
/// scheduled by the compass's innovations (compass_window_s).
struct YawNoiseScheduleConfig {
  std::optional<bool> enabled;
  std::optional<double> quiet_noise, full_noise, full_command_pct, compass_window_s,
      compass_full_nis, compass_quiet_fraction;
};

/// navigation.speed_noise_schedule: the speed's process noise scheduled by the throttle command
/// (the library's SpeedNoiseSchedule; full_change_pct and window_s are its full_change and
/// window). Unset (null) = the library's values, enabled for the kinematic speed
/// (input_source.surge "none") only. A log without throttle_pct keeps process_noise.speed.
struct SpeedNoiseScheduleConfig {
  std::optional<bool> enabled;
  std::optional<double> full_noise, full_change_pct, window_s;
};

/// The navigation filter of replay (docs/configuration.md, "navigation"): where each channel's
/// input comes from and the sensors' standard deviations, each member named as its key
/// (navigation.process_noise.speed is process_noise.speed). The filter's own defaults are
/// default_navigation_settings (jaia_aie/navigation_settings.hpp).
struct NavigationConfig {
  InputSourceConfig input_source;
  /// Per axis, the σ of a fix's error the filter assumes; unset (null): fix_sd_m() below.
  std::optional<double> gps_sd_m;
  /// Per GGA quality (gps_quality column): used or not, its σ, the GPS-bias state or not.
  std::array<FixQualityRule, kFixQualities> fix_quality = default_fix_quality();
  /// A fix's own σ (fix_sd_m column, NMEA GST) replaces its quality's σ.
  bool fix_sd_from_log = true;
  /// With a value h0: a fix's σ (not its own) is scaled by max(1, HDOP / h0); unset: HDOP unused.
  std::optional<double> hdop_reference;
  GpsBiasConfig gps_bias;
  /// The compass-bias state (a random walk): off, as in the library. A real boat crabs, so the
  /// course cannot tell the compass's bias from the crab and the state takes up course minus
  /// heading (docs/navigation.md, "Real boats"); on suits a boat known not to crab.
  bool compass_bias = false;
  /// The compass bias's prior σ (its P0), kCompassBiasSdDeg by default.
  double compass_bias_sd_deg = kCompassBiasSdDeg;
  /// The compass's mounting offset [deg]: added to every logged heading as it is read, before
  /// the grid, the increments and the navigation filter (a compass or dual-antenna baseline not
  /// along the keel). The constant part of heading − course; the crab is the varying part.
  double heading_offset_deg = 0.0;
  /// SOG and COG of one epoch fused as one ground-velocity vector (σ sog_sd_mps per axis);
  /// false: as two scalars, COG only above the filter's minimum course speed.
  bool velocity_vector = true;
  /// The σ of a compass heading's error the filter assumes; unset (null): compass_sd_deg().
  std::optional<double> heading_sd_deg;
  /// Doppler speed over ground (u-blox M8: 0.05 m/s); the course's σ is this over the speed.
  double sog_sd_mps = 0.05;
  /// A crab the filter does not estimate (course = heading + β, β white, σ this): the
  /// ground-velocity vector's σ across the heading grows by σ_β U. A few degrees: real hulls
  /// crab with the waves and the steering (docs/navigation.md, "The heading goals").
  double crab_sd_deg = 3.0;
  ProcessNoiseConfig process_noise;
  YawNoiseScheduleConfig yaw_noise_schedule;
  SpeedNoiseScheduleConfig speed_noise_schedule;
};

/// A u-blox M8's CEP of 2.5 m is σ = 2.12 m per axis in all, split as the simulator documents it
/// into white √2.23 = 1.49 m and a correlated part. With the GPS-bias states (gps_bias) the
/// correlated part is theirs and a fix's σ is the white part; without them the white part must
/// carry it all.
inline constexpr double kFixWhiteSdM = 1.49, kFixWholeSdM = 2.12;
/// A BNO08x-class AHRS's ~2.1° split the same way: white 1°, a constant 1.5° and a drift of σ 1°
/// over τ 600 s. With the compass-bias state the bias is the state's, and counting it in the
/// heading's σ as well would count it twice: with 2° the compass's mean NIS was 0.33 and the
/// filter leaned on COG and the fixes for fast heading (docs/navigation.md, "The compass
/// variance").
inline constexpr double kCompassWhiteSdDeg = 1.0, kCompassWholeSdDeg = 2.1;

/// The fix's σ per axis the filter uses: gps_sd_m if set, else the white or the whole error as
/// gps_bias is on or off.
inline double fix_sd_m(const NavigationConfig& n) {
  return n.gps_sd_m ? *n.gps_sd_m : n.gps_bias.enabled ? kFixWhiteSdM : kFixWholeSdM;
}
/// How the filter takes one fix: rejected (use false), or its σ per axis [m] and whether the
/// GPS-bias state applies. quality, own_sd_m, hdop: the log's gps_quality, fix_sd_m and hdop
/// columns (NaN: not in the log; a fix without a quality is autonomous).
struct FixUse {
  bool use = true;
  double sd_m = 0.0;
  bool gps_bias = true;
};
inline FixUse fix_use(const NavigationConfig& n, double quality, double own_sd_m, double hdop) {
  const int q = quality >= 0.0 && quality < kFixQualities ? static_cast<int>(quality) : 1;
  const FixQualityRule& rule = n.fix_quality[static_cast<std::size_t>(q)];
  FixUse out;
  out.use = rule.use;
  out.gps_bias = n.gps_bias.enabled && rule.gps_bias;
  if (n.fix_sd_from_log && own_sd_m > 0.0) {  // NaN fails the test
    out.sd_m = own_sd_m;
    return out;
  }
  out.sd_m = rule.sd_m      ? *rule.sd_m
             : n.gps_sd_m   ? *n.gps_sd_m
             : out.gps_bias ? kFixWhiteSdM
                            : kFixWholeSdM;
  if (n.hdop_reference && hdop > *n.hdop_reference) out.sd_m *= hdop / *n.hdop_reference;
  return out;
}

/// The compass heading's σ the filter uses: heading_sd_deg if set, else the white or the whole
/// error as compass_bias is on or off.
inline double compass_sd_deg(const NavigationConfig& n) {
  return n.heading_sd_deg ? *n.heading_sd_deg
         : n.compass_bias ? kCompassWhiteSdDeg
                          : kCompassWholeSdDeg;
}

/// Where an HDF5 log (goby_log_tool --format HDF5; docs/hdf5.md) keeps each canonical column.
enum class Hdf5Heading { kNodeStatus, kImu };

struct Hdf5Config {
  /// canonical column -> dataset path "/<group>/<type>/<field...>", overriding the defaults.
  std::map<std::string, std::string> paths;
  /// The heading: NodeStatus pose/heading (true) or the IMU's euler_angles/heading (magnetic).
  Hdf5Heading heading = Hdf5Heading::kNodeStatus;
  /// true = magnetic + declination (east positive); required with heading "imu".
  std::optional<double> magnetic_declination_deg;
};

/// A command logged as a servo pulse width: percent = ±(pwm − neutral_us) / span_us × 100.
struct PwmCommand {
  std::string pwm;  ///< the log's column of pulse widths [µs]
  double neutral_us = 1500.0, span_us = 400.0;
  bool reversed = false;  ///< a pulse above neutral means a negative command
};

/// Two thrusters (skid steer): throttle = the mean of the two commands, rudder = half their
/// difference (left − right: more thrust on the left turns the heading up), each as PwmCommand.
struct SkidSteer {
  std::string left, right;
  double neutral_us = 1500.0, span_us = 400.0;
  bool left_reversed = false, right_reversed = false;
  bool rudder_reversed = false;  ///< rudder = (right − left) / 2 instead
};

/// The commands of a CSV log whose commands are not throttle_pct / rudder_pct (`commands`).
struct CommandMapping {
  std::optional<PwmCommand> throttle, rudder;
  std::optional<SkidSteer> skid_steer;
  bool any() const { return throttle || rudder || skid_steer; }
};

/// The PX4 ULog reader's choices (docs/formats.md, "PX4 ULog").
struct ULogConfig {
  int instance = 0;  ///< the multi_id of every topic read (multi-instance topics)
  /// actuator_motors.control[] or actuator_outputs.output[] index of the throttle.
  int throttle_channel = 0;
  /// actuator_servos.control[] or actuator_outputs.output[] index of the rudder; unset: 0 for
  /// actuator_servos, 1 for actuator_outputs.
  std::optional<int> rudder_channel;
  /// actuator_outputs (PWM): percent = 100 (value - neutral) / span.
  double pwm_neutral_us = 1500.0, pwm_span_us = 500.0;
};

/// The DataFlash reader's heading source (docs/formats.md, "ArduPilot DataFlash").
enum class DataFlashHeading { kAtt, kAhr2, kMag };

/// dataflash.channels: overriding the log's own SERVOn_FUNCTION parameters, which RCOU output
/// channel (1-14; 0: from the log) has which role.
struct DataFlashChannels {
  int throttle = 0, steering = 0;
  int throttle_left = 0, throttle_right = 0;  ///< skid steer
};

/// How an ArduPilot DataFlash log (.bin) is read: the heading's source and the channels' roles.
struct DataFlashConfig {
  DataFlashHeading heading = DataFlashHeading::kAtt;
  /// true = magnetic + declination (east positive); required with heading "mag".
  std::optional<double> magnetic_declination_deg;
  DataFlashChannels channels;
};

struct Config {
  double step_s = kDefaultStepS;  ///< grid step T [s]
  /// longest gap between bracketing samples that is interpolated
  double max_gap_s = kDefaultMaxGapS;
  /// Column name mapping: canonical column (e.g. "lat_deg") -> the log's column name.
  std::map<std::string, std::string> columns;
  /// A CSV column's unit when it is not the canonical one: canonical column -> unit
  /// (log/units.hpp).
  std::map<std::string, std::string> units;
  CommandMapping commands;  ///< commands from PWM or skid-steer columns (CSV logs)
  /// A fix whose latitude and longitude equal the previous fix's is a held copy: drop it.
  bool drop_repeated_fixes = false;
  Hdf5Config hdf5;            ///< the HDF5 reader's dataset paths and heading source
  ULogConfig ulog;            ///< the PX4 ULog reader's instance and output channels
  DataFlashConfig dataflash;  ///< the DataFlash reader's heading source and channel roles
  ChannelConfig surge;
  ChannelConfig heading;
  NavigationConfig navigation;
  /// Provenance, not a setting: the configuration files applied, in order (load_configs; a
  /// Python dict is "<config>"); empty: the built-in defaults. summary.json's config_files.
  std::vector<std::string> files;

  const ChannelConfig& channel(Channel c) const { return c == Channel::kSurge ? surge : heading; }
};

/// `config` with the surge measurement switched; V2 follows the measurement's default unless
/// the user set it.
Config with_surge_measurement(Config config, SurgeMeasurement measurement);

/// The built-in configuration: the paper's models and hyperparameters, documented noise.
Config default_config();

/// Applies `document` on top of the defaults. `source` names the document in error messages
/// (a file name). Unknown keys and invalid values throw InputError naming the key's path.
Config parse_config(const nlohmann::json& document, const std::string& source);

/// Applies `document` on top of `base` (key by key: a key the document leaves out keeps
/// `base`'s value). Errors name `source` and the key, as above.
Config parse_config(const nlohmann::json& document, const std::string& source, Config base);

/// Reads and parses a JSON file (syntax errors name file:line:column).
Config load_config(const std::string& path);

/// Reads several files, each applied on top of the ones before it (later files override earlier
/// ones key by key; none: the defaults). Errors name the file they are in. A key that a later
/// file sets to another value than an earlier file did is a warning on stderr
/// ("jaia-aie: warning: LATER: key 'K' = V overrides W from EARLIER ...").
Config load_configs(const std::vector<std::string>& paths);

/// As above, with those warnings appended to `overrides` instead of printed.
Config load_configs(const std::vector<std::string>& paths, std::vector<std::string>& overrides);

/// The effective configuration, every key, in the same shape as the config file.
nlohmann::json to_json(const Config& config);

/// The root key of a written file's record of its inputs ({"written_by": "jaia-aie tune", "log":
/// ..., "config_files": [...]}): accepted by parse_config and ignored, never a setting.
inline constexpr const char* kProvenanceKey = "provenance";

/// The keys of `changed` whose values differ from `base`'s, in the config file's shape (a matrix
/// is one value): applied on top of `base` by parse_config, they give `changed` again.
nlohmann::json config_difference(const Config& base, const Config& changed);

/// {"surge": {"A": 3×3, "B": 3, "C": 3}, "heading": {...}} for the configuration's step.
nlohmann::json models_json(const Config& config);

/// The markdown table of a section's declared parameters (key, default, unit, valid, meaning),
/// as docs/configuration.md shows it: "navigation". Other sections: InputError.
std::string config_table(const std::string& section);

/// The canonical column names the log reader knows (keys allowed under "columns").
const std::vector<std::string>& canonical_columns();

const char* channel_name(Channel channel);
const char* surge_measurement_name(SurgeMeasurement measurement);
/// The surge measurement as configured: "auto" while the log is to choose it, else its name.
const char* configured_surge_measurement_name(const ChannelConfig& surge);

}  // namespace jaia_aie
