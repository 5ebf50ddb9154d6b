#pragma once
// The paper's configurations (Faros & Tanner, T = 0.546 s) and this project's documented noise
// defaults, in one place: the JSON configuration's defaults are these.
#include <cmath>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/settings.hpp"

namespace jaia_aie {

/// Everything one channel's three filters need.
template <class Scalar>
struct ChannelPreset {
  Scalar a, b, gain;  ///< continuous model p'' = -a p' + b u, output gain γ
  NoiseSettings<Scalar> noise;
  AieSettings<Scalar> aie;
  Scalar nominal_input;  ///< the known-input filter's constant input (the paper's u = 1)
  AugmentedKfSettings<Scalar> augkf;

  IncrementModel<Scalar> model(const Scalar& step_s = Scalar(kDefaultStepS)) const {
    return IncrementModel<Scalar>(a, b, gain, step_s);
  }
};

/// The fastest steady speed through the water [m/s] and yaw rate [rad/s] any small survey boat
/// holds: 10 m/s is five times a Jaiabot's top speed, 2 rad/s (115°/s) a turn on the spot. The
/// AIE's default bound on |û| (`max_abs_input`) is the input that would hold them.
inline constexpr double kMaxSteadySpeedMps = 10.0;
inline constexpr double kMaxSteadyYawRateRadPerS = 2.0;

/// The constant input u that holds the steady rate p' = γ b u / a of the model p'' = -a p' + b u
/// with output gain γ at `steady_rate` (in the output's unit per second): a |steady_rate| / |γ b|.
/// Without drag (a = 0) no input holds a steady rate: then AieSettings's own bound (1e4).
template <class Scalar>
Scalar steady_input_bound(const Scalar& a, const Scalar& b, const Scalar& gain,
                          const Scalar& steady_rate) {
  using std::abs;
  using std::isfinite;
  const Scalar bound = a * abs(steady_rate) / abs(gain * b);
  return bound > Scalar(0) && isfinite(bound) ? bound : AieSettings<Scalar>{}.max_abs_input;
}

/// Surge: a = 0.66397, b = 1, γ = 1.4162; ne = 4, nf = 8, Rz = 1, Rd = 50, Rθ = 10^-0.01 I9.
/// V2 = 2 × 2.23 m²: the difference of two independent fixes with the paper's V_GPS per axis.
/// V1 = diag(1e-4, 1e-2, 0): a small random walk on path length and speed, none on the copied
/// p_prev (it is a shift register, not a physical state).
template <class Scalar = double>
ChannelPreset<Scalar> surge_preset() {
  ChannelPreset<Scalar> c;
  c.a = Scalar(0.66397);
  c.b = Scalar(1.0);
  c.gain = Scalar(1.4162);
  c.noise.V1 = Eigen::Matrix<Scalar, 3, 1>(Scalar(1e-4), Scalar(1e-2), Scalar(0.0)).asDiagonal();
  c.noise.V2 = Scalar(2.0 * 2.23);
  c.noise.P0 = Eigen::Matrix<Scalar, 3, 3>::Identity();
  c.noise.x0.setZero();
  c.aie.ne = 4;
  c.aie.nf = 8;
  c.aie.Rz = Scalar(1.0);
  c.aie.Rd = Scalar(50.0);
  c.aie.Rtheta = AieSettings<Scalar>::ThetaMatrix::Identity(9, 9) * Scalar(std::pow(10.0, -0.01));
  c.aie.lambda = Scalar(1.0);
  c.aie.max_abs_input = steady_input_bound(c.a, c.b, c.gain, Scalar(kMaxSteadySpeedMps));
  c.nominal_input = Scalar(1.0);
  c.augkf.q_u = Scalar(1e-2);
  c.augkf.input_variance0 = Scalar(1.0);
  c.augkf.input0 = Scalar(0.0);
  return c;
}

/// Heading: a = 1.82249, b = 1, γ = 0.200474; ne = 3, nf = 4, Rz = 1, Rd = 0.1, Rθ = 10^-2 I7.
/// V2 = 2 (1°)²: the difference of two compass readings with 1° noise each (the paper's
/// V_IMU = 4172 is implausible, docs/algorithm.md §6). V1 = diag(1e-4, 4e-2, 0): yaw rate changes
/// faster than speed.
template <class Scalar = double>
ChannelPreset<Scalar> heading_preset() {
  ChannelPreset<Scalar> c = surge_preset<Scalar>();
  c.a = Scalar(1.82249);
  c.b = Scalar(1.0);
  c.gain = Scalar(0.200474);
  const double compass_sigma_rad = kPi<double> / 180.0;
  c.noise.V1 = Eigen::Matrix<Scalar, 3, 1>(Scalar(1e-4), Scalar(4e-2), Scalar(0.0)).asDiagonal();
  c.noise.V2 = Scalar(2.0 * compass_sigma_rad * compass_sigma_rad);
  c.aie.ne = 3;
  c.aie.nf = 4;
  c.aie.Rz = Scalar(1.0);
  c.aie.Rd = Scalar(0.1);
  c.aie.Rtheta = AieSettings<Scalar>::ThetaMatrix::Identity(7, 7) * Scalar(1e-2);
  c.aie.max_abs_input = steady_input_bound(c.a, c.b, c.gain, Scalar(kMaxSteadyYawRateRadPerS));
  c.augkf.q_u = Scalar(1e-1);
  return c;
}

}  // namespace jaia_aie
