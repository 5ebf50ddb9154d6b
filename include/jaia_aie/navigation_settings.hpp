#pragma once
// Settings of the navigation filter (navigation_filter.hpp) and the indices of its state. Every
// default is derived in docs/navigation.md from a plausible vehicle and sensor, not tuned on
// evaluation logs.
#include <Eigen/Core>
#include <cmath>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/presets.hpp"
#include "jaia_aie/validation.hpp"

namespace jaia_aie {

/// Indices of the navigation state x = [N, E, ψ, U, r, cN, cE, bN, bE, bψ]: position north and
/// east [m], heading [rad, clockwise from north], speed through the water [m/s], yaw rate
/// [rad/s], water current north and east [m/s], the GPS fixes' correlated error north and east
/// [m] and the compass bias [rad]. The state always has all ten; a bias that is switched off
/// (NavigationSettings::gps_bias, compass_bias) stays 0 with its P0 variance and no
/// correlation, so it changes nothing else (one instantiation per scalar).
enum NavigationIndex : int {
  kNavNorth = 0,
  kNavEast = 1,
  kNavHeading = 2,
  kNavSpeed = 3,
  kNavYawRate = 4,
  kNavCurrentNorth = 5,
  kNavCurrentEast = 6,
  kNavGpsBiasNorth = 7,
  kNavGpsBiasEast = 8,
  kNavCompassBias = 9,
};
inline constexpr int kNavMaxStates = 10;

/// Where a channel's input u comes from. The filter only distinguishes "none" (a random walk:
/// a = 0 and no input term, the generic kinematic filter) from the others (the caller passes u
/// with set_inputs); the names are for the configuration of replay.
enum class InputSource { kAie, kAugkf, kNominal, kNone };

/// The input source of the library, the Python package and replay (`navigation.input_source`)
/// alike: none, the generic kinematic filter. With the paper's hyperparameters the AIE's surge
/// input is shrunk to ~0, and an AIE-driven filter was 1.5–3× worse than the raw GPS on unseen
/// simulated logs (docs/evaluation.md, "Navigation goals"); a driven source stays selectable.
inline constexpr InputSource kDefaultInputSource = InputSource::kNone;

/// The channel model x' = -a x + γ b u (x = U with γ_s, or r with γ_h) and its process noise.
template <class Scalar>
struct NavigationChannel {
  Scalar a{};     ///< drag over inertia [1/s], >= 0 (ignored for kNone)
  Scalar b{};     ///< input gain (ignored for kNone)
  Scalar gain{};  ///< output gain γ of the increment model
  InputSource source = kDefaultInputSource;
  Scalar process_noise{};  ///< white-noise intensity q on x' [unit²/s³]
  bool driven() const noexcept { return source != InputSource::kNone; }
};

/// The yaw-rate noise scheduled by the rudder command (default_navigation_settings: on for
/// InputSource::kNone, off for a driven yaw rate). The vehicle turns when
/// its rudder is over, so its yaw rate may change fast then and slowly on a steady leg:
/// q_r(c) = quiet_noise + (full_noise − quiet_noise) · min(1, (c / full_command)²), with c the
/// command last given to set_yaw_command. Before the first command (and after reset()) the
/// compass's innovations schedule it instead, when compass_window > 0: a turn the kinematic
/// model does not predict shows as a run of large innovations (the "adjustable level" of
/// process noise in target tracking), so q_r goes from compass_quiet_fraction of
/// yaw.process_noise (the hardest turn) up to all of it as the compass's running mean NIS m
/// (time constant compass_window, each NIS capped at the gate) goes from 1 to compass_full_nis:
/// q_r (f + (1 − f) clamp((m − 1) / (full − 1), 0, 1)). With compass_window 0 a filter without
/// commands uses yaw.process_noise. Only the process noise follows, never the dynamics
/// (docs/navigation.md, "The yaw-rate noise schedule").
template <class Scalar>
struct YawNoiseSchedule {
  bool enabled = false;
  Scalar quiet_noise{};       ///< q_r at c = 0 [rad²/s³]
  Scalar full_noise{};        ///< q_r at |c| >= full_command [rad²/s³]
  Scalar full_command{};      ///< the command of full noise, in the command's unit (% of rudder)
  Scalar compass_window{};    ///< without commands: the running mean NIS's time constant [s]
  Scalar compass_full_nis{};  ///< without commands: the mean NIS of q_r = yaw.process_noise
  Scalar compass_quiet_fraction{};  ///< without commands: q_r's fraction at a mean NIS <= 1
};

/// The speed's process noise scheduled by the throttle command (default_navigation_settings: on
/// for InputSource::kNone, off for a driven speed). A boat accelerates after its throttle moves
/// and holds its speed while the throttle holds, so the unexplained acceleration goes with the
/// command's departure from its recent past, d = c − c̄ (c̄ the command's exponential mean over
/// `window`, about the surge time constant: after a step d decays as the acceleration does):
/// q_U = q₀ + max(0, full_noise − q₀) · min(1, (d / full_change)²), q₀ = speed.process_noise.
/// Without commands (set_speed_command) q_U = q₀ (docs/navigation.md, "The speed-noise
/// schedule").
template <class Scalar>
struct SpeedNoiseSchedule {
  bool enabled = false;
  Scalar full_noise{};   ///< q_U at |d| >= full_change [m²/s³]
  Scalar full_change{};  ///< the departure of full noise, in the command's unit (% of throttle)
  Scalar window{};       ///< c̄'s time constant [s]
};

/// The χ² gate and the recovery rule of one sensor: an innovation whose NIS exceeds `threshold`
/// is rejected; after at least `reset_rejections` consecutive rejections spanning at least
/// `reset_seconds` (a jump, not an outlier) the measured states are reset (reset_rejections = 0:
/// never).
template <class Scalar>
struct MeasurementGate {
  Scalar threshold{};
  int reset_rejections = 5;
  Scalar reset_seconds = Scalar(3.0);
};

/// 99.9 % quantiles of χ² with 2 and 1 degrees of freedom.
inline constexpr double kChiSquare999TwoDof = 13.82;
inline constexpr double kChiSquare999OneDof = 10.83;

template <class Scalar>
struct NavigationSettings {
  using StateVector = Eigen::Matrix<Scalar, kNavMaxStates, 1>;
  NavigationChannel<Scalar> speed;                  ///< U' = -a_s U + γ_s b_s u_s
  NavigationChannel<Scalar> yaw;                    ///< r' = -a_h r + γ_h b_h u_h
  YawNoiseSchedule<Scalar> yaw_noise_schedule;      ///< yaw.process_noise scheduled by the command
  SpeedNoiseSchedule<Scalar> speed_noise_schedule;  ///< speed.process_noise by the throttle
  Scalar heading_noise{};                           ///< q_ψ [rad²/s]
  Scalar current_noise{};                           ///< q_c per axis [m²/s³] (random walk)
  /// q_v [m²/s³]: white acceleration of the ground velocity across the heading (sway, leeway,
  /// waves), added to the current states along (−sin ψ, cos ψ); the current is then "the ground
  /// velocity not along the heading" (docs/navigation.md, "Sway noise").
  Scalar sway_noise{};
  Scalar compass_bias_noise{};  ///< q_b [rad²/s] (random walk; with compass_bias only)
  /// The fix is position + b_gps + white noise, b_gps per axis a first-order Gauss–Markov
  /// process b' = −b / τ + w of stationary std gps_bias_sd (off: the fix is position + white).
  bool gps_bias = true;
  Scalar gps_bias_sd{};             ///< σ of b_gps per axis [m]
  Scalar gps_bias_time_constant{};  ///< τ of b_gps [s]
  bool compass_bias = false;        ///< the compass reads ψ + bψ (bψ a random walk)
  StateVector x0 = StateVector::Zero();
  StateVector P0_diagonal = StateVector::Ones();  ///< initial variances (diagonal P0)
  MeasurementGate<Scalar> gps, heading, sog, cog;
  MeasurementGate<Scalar> velocity;  ///< the ground velocity vector (fuse_ground_velocity), 2 dof
  Scalar min_sog_speed{};            ///< predicted ground speed below which SOG is not fused [m/s]
  Scalar min_course_speed{};         ///< predicted ground speed below which COG is not fused [m/s]
  /// SOG and COG need a predicted ground speed of at least this many standard deviations of the
  /// predicted ground velocity (the linearisation must not be about a reversed velocity).
  Scalar velocity_significance{};
  /// A compass reading repeated bit for bit over this long is a frozen sensor [s] (0: no check).
  Scalar compass_stuck_seconds{};
  /// A yaw rate beyond this is divergence, not motion [rad/s] (0: no check): the heading and the
  /// yaw rate start again, the heading from the next compass reading (kNavigationDiverged).
  Scalar max_yaw_rate{};
  Scalar max_substep_s{};  ///< longest integration sub-step [s]
  int max_substeps = 40;   ///< most sub-steps per prediction (a longer gap uses this many)
};

/// The documented defaults (docs/navigation.md, "Defaults"): the paper's channel models, and
/// process noise from a plausible small-vehicle manoeuvre. With an input source the model
/// explains most of the acceleration and q covers the input estimate's error; with kNone q
/// covers the whole manoeuvre.
template <class Scalar = double>
NavigationSettings<Scalar> default_navigation_settings(InputSource source = kDefaultInputSource) {
  NavigationSettings<Scalar> s;
  const ChannelPreset<Scalar> surge = surge_preset<Scalar>();
  const ChannelPreset<Scalar> heading = heading_preset<Scalar>();
  const bool driven = source != InputSource::kNone;
  // Speed: a manoeuvre changes U by ~0.2 m/s within 1 s → q = (0.2 m/s²)² · 1 s; the residual
  // of a driven model is taken as half of that acceleration.
  s.speed = {surge.a, surge.b, surge.gain, source, Scalar(driven ? 0.01 : 0.04)};
  // Yaw rate: the heading PID's turn puts the rudder hard over, which takes r from 0 to the
  // full-rudder rate r_max ≈ 0.96 rad/s within ~1 s (the default vehicle: 0.82 N·m over
  // I = 0.35 kg·m², N_r = 0.81 N·m·s); as a 3σ change of the random walk over 1 s,
  // q = (0.96 / 3 rad/s²)² · 1 s ≈ 0.1 (docs/navigation.md, "Defaults"). The earlier 0.01 took
  // 0.1 rad/s per second, 10σ below a hard turn, and the filter lagged every turn.
  s.yaw = {heading.a, heading.b, heading.gain, source, Scalar(driven ? 0.025 : 0.1)};
  // The schedule, on for a kinematic yaw rate (kNone) in the library, Python and replay alike:
  // without commands (set_yaw_command) it changes nothing. The rudder's share of the yaw
  // acceleration is b c, so its variance goes as c². Full rudder takes r to r_max ≈ 0.96 rad/s
  // within the yaw time constant I / N_r ≈ 0.43 s: a 3σ change over it gives q₁ = (0.96 / 3)² /
  // 0.43 ≈ 0.24 at c₁ = 100 %. With the rudder centred q₀ covers what no command explains (a wave,
  // a gust): 0.045 rad/s² over 1 s, 0.002 (docs/navigation.md, "The yaw-rate noise schedule").
  // Without commands the compass schedules it: a window of 0.5 s, about the yaw time constant,
  // over which a turn's onset builds up; full noise at a mean NIS of 4, innovations of 2σ RMS,
  // which three readings of a fitting model exceed with probability 0.007 (χ²₃ / 3 > 4); quiet,
  // a decade below the hardest turn, so that a turn's first half-second, before the mean has
  // seen it, is followed in part (q₀'s 0.002 lagged the simulated hard turns: "The yaw-rate
  // noise schedule").
  s.yaw_noise_schedule = {!driven,     Scalar(0.002), Scalar(0.24), Scalar(100.0),
                          Scalar(0.5), Scalar(4.0),   Scalar(0.1)};
  // Speed: a full throttle step takes U from rest to the default vehicle's top speed (~2 m/s)
  // within its surge time constant 1/a ≈ 1.5 s: a 3σ change over it gives q₁ = (2 / 3)² / 1.5
  // ≈ 0.3 at a departure of 100 %; c̄ over that time constant (docs/navigation.md, "The
  // speed-noise schedule"). A steady throttle keeps q₀, the random walk above.
  s.speed_noise_schedule = {!driven, Scalar(0.3), Scalar(100.0), Scalar(1.0) / surge.a};
  s.heading_noise = Scalar(1e-6);    // 0.06°/√s: keeps P positive definite when r ≈ 0
  s.current_noise = Scalar(2.5e-5);  // 0.05 m/s over 100 s
  // Sway noise off: through the currents it frees the velocity across the heading (RTK fixes
  // no longer gated on a real boat) but blurs U from the current, so a drifting boat's U
  // wanders (docs/navigation.md, "Sway noise"). 0.02 is the measured opt-in value.
  s.sway_noise = Scalar(0);
  s.compass_bias_noise = Scalar(5e-7);  // 1° over 10 min
  // A u-blox NEO-M8's 2.5 m CEP split as the simulator documents it (docs/simulator.md, "GPS"):
  // white 2.23 m² per axis, correlated σ 1.5 m with τ 120 s (docs/navigation.md, "Defaults").
  s.gps_bias = true;
  s.gps_bias_sd = Scalar(1.5);
  s.gps_bias_time_constant = Scalar(120.0);
  s.compass_bias = false;
  s.P0_diagonal << Scalar(100.0), Scalar(100.0), kPi<Scalar> * kPi<Scalar>,  //
      Scalar(1.0), Scalar(0.01), Scalar(0.25), Scalar(0.25),                 //
      s.gps_bias_sd * s.gps_bias_sd, s.gps_bias_sd * s.gps_bias_sd,          // stationary
      Scalar(kRadiansPerDegree * kRadiansPerDegree * 25.0);                  // bias σ 5°
  s.gps = {Scalar(kChiSquare999TwoDof), 5, Scalar(3.0)};
  s.heading = {Scalar(kChiSquare999OneDof), 5, Scalar(3.0)};
  s.sog = {Scalar(kChiSquare999OneDof), 5, Scalar(3.0)};
  s.cog = {Scalar(kChiSquare999OneDof), 5, Scalar(3.0)};
  s.velocity = {Scalar(kChiSquare999TwoDof), 5, Scalar(3.0)};
  s.min_sog_speed = Scalar(0.1);     // twice a Doppler speed error of 0.05 m/s
  s.min_course_speed = Scalar(0.5);  // course error σ_v / V ≈ 0.1 / 0.5 rad = 11° at the limit
  s.velocity_significance = Scalar(3.0);  // a reversed prediction is then a 3σ event
  s.compass_stuck_seconds = Scalar(2.0);  // 20 identical readings at 10 Hz
  s.max_substep_s = Scalar(0.25);
  s.max_substeps = 40;
  // 3× the default vehicle's full-rudder yaw rate (0.96 rad/s): ~165°/s, far above a small
  // boat's turn or a spin on the spot and far below a runaway (~300°/s and more).
  s.max_yaw_rate = Scalar(3.0 * 0.96);
  return s;
}

namespace detail {
/// Finite and > 0: what a setting's time constant or variance and a measurement's variance must
/// be (NaN fails both tests).
template <class Scalar>
bool finite_positive(const Scalar& v) noexcept {
  using std::isfinite;
  return isfinite(v) && v > Scalar(0);
}

/// The yaw rate's process-noise intensity under a held command (YawNoiseSchedule).
template <class Scalar>
Scalar scheduled_yaw_noise(const NavigationSettings<Scalar>& s, const Scalar& command) noexcept {
  const YawNoiseSchedule<Scalar>& schedule = s.yaw_noise_schedule;
  if (!schedule.enabled) return s.yaw.process_noise;
  const Scalar ratio = command / schedule.full_command;
  const Scalar weight = ratio * ratio < Scalar(1) ? ratio * ratio : Scalar(1);
  return schedule.quiet_noise + (schedule.full_noise - schedule.quiet_noise) * weight;
}

}  // namespace detail

/// The check behind NavigationFilter::validate and create(): a static text naming the first
/// invalid setting.
template <class Scalar>
Validation validate_navigation_settings(const NavigationSettings<Scalar>& s) noexcept {
  using std::isfinite;
  auto non_negative = [](const Scalar& v) { return isfinite(v) && !(v < Scalar(0)); };
  for (const NavigationChannel<Scalar>* c : {&s.speed, &s.yaw}) {
    const bool speed = c == &s.speed;
    if (c->driven() && !non_negative(c->a))
      return {speed ? "navigation: 'speed.a' must be finite and >= 0"
                    : "navigation: 'yaw.a' must be finite and >= 0"};
    if (c->driven() && !(isfinite(c->b) && isfinite(c->gain)))
      return {speed ? "navigation: 'speed.b' and 'speed.gain' must be finite"
                    : "navigation: 'yaw.b' and 'yaw.gain' must be finite"};
    if (!non_negative(c->process_noise))
      return {speed ? "navigation: 'speed.process_noise' must be finite and >= 0"
                    : "navigation: 'yaw.process_noise' must be finite and >= 0"};
  }
  if (!non_negative(s.heading_noise) || !non_negative(s.current_noise) ||
      !non_negative(s.sway_noise) || !non_negative(s.compass_bias_noise))
    return {
        "navigation: 'heading_noise', 'current_noise', 'sway_noise' and 'compass_bias_noise' "
        "must be finite and >= 0"};
  const YawNoiseSchedule<Scalar>& schedule = s.yaw_noise_schedule;
  if (schedule.enabled &&
      (!non_negative(schedule.quiet_noise) || !non_negative(schedule.full_noise) ||
       !detail::finite_positive(schedule.full_command) || !non_negative(schedule.compass_window)))
    return {
        "navigation: 'yaw_noise_schedule' needs 'quiet_noise', 'full_noise' and 'compass_window' "
        "finite and >= 0 and 'full_command' finite and > 0"};
  if (schedule.enabled && schedule.compass_window > Scalar(0) &&
      (!(isfinite(schedule.compass_full_nis) && schedule.compass_full_nis > Scalar(1)) ||
       !(schedule.compass_quiet_fraction > Scalar(0) && schedule.compass_quiet_fraction <= 1)))
    return {
        "navigation: 'yaw_noise_schedule' with 'compass_window' > 0 needs 'compass_full_nis' "
        "finite and > 1 and 'compass_quiet_fraction' in (0, 1]"};
  const SpeedNoiseSchedule<Scalar>& speed_schedule = s.speed_noise_schedule;
  if (speed_schedule.enabled && (!non_negative(speed_schedule.full_noise) ||
                                 !detail::finite_positive(speed_schedule.full_change) ||
                                 !detail::finite_positive(speed_schedule.window)))
    return {
        "navigation: 'speed_noise_schedule' needs 'full_noise' finite and >= 0 and "
        "'full_change' and 'window' finite and > 0"};
  if (s.gps_bias && (!detail::finite_positive(s.gps_bias_sd) ||
                     !detail::finite_positive(s.gps_bias_time_constant)))
    return {"navigation: 'gps_bias.sd_m' and 'gps_bias.time_constant_s' must be finite and > 0"};
  if (!s.x0.allFinite()) return {"navigation: 'x0' must be finite"};
  for (int i = 0; i < kNavMaxStates; ++i)
    if (!detail::finite_positive(s.P0_diagonal(i)))
      return {"navigation: 'P0_diagonal' must be finite and > 0"};
  for (const MeasurementGate<Scalar>* g : {&s.gps, &s.heading, &s.sog, &s.cog, &s.velocity})
    if (!detail::finite_positive(g->threshold) || g->reset_rejections < 0 ||
        !non_negative(g->reset_seconds))
      return {
          "navigation: a gate needs 'threshold' > 0, 'reset_rejections' >= 0 and "
          "'reset_seconds' >= 0"};
  if (!detail::finite_positive(s.min_sog_speed) || !detail::finite_positive(s.min_course_speed))
    return {"navigation: 'min_sog_speed' and 'min_course_speed' must be finite and > 0"};
  if (!non_negative(s.velocity_significance))
    return {"navigation: 'velocity_significance' must be finite and >= 0"};
  if (!non_negative(s.compass_stuck_seconds))
    return {"navigation: 'compass_stuck_seconds' must be finite and >= 0"};
  if (!non_negative(s.max_yaw_rate)) return {"navigation: 'max_yaw_rate' must be finite and >= 0"};
  if (!detail::finite_positive(s.max_substep_s))
    return {"navigation: 'max_substep_s' must be finite and > 0"};
  if (s.max_substeps < 1 || s.max_substeps > 10000)
    return {"navigation: 'max_substeps' must be in 1..10000"};
  return {};
}

}  // namespace jaia_aie
