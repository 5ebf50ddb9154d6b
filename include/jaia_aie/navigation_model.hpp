#pragma once
// The navigation filter's process model over one sub-step (docs/navigation.md, "Dynamics"):
// the channel models x' = −a x + γ b u integrated exactly under the held input, the heading
// from the yaw rate, the position with the mid-step heading, and its Jacobian F applied as row
// operations (F is the identity but for five rows), so P ← F P Fᵀ + Q h costs ~5 row updates.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/model.hpp"  // detail::zoh_*_factor
#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie::detail {

/// x' = −a x + γ b u over h: x⁺ = e x + g d and ∫x = g x + k d, with d = γ b u; a channel of
/// source "none" is a random walk (e = 1, g = h, k = h²/2, d = 0).
template <class Scalar>
struct NavigationChannelStep {
  Scalar decay, lag, input_lag, drive;
};

template <class Scalar>
NavigationChannelStep<Scalar> navigation_channel_step(const NavigationChannel<Scalar>& c,
                                                      const Scalar& u, const Scalar& h) noexcept {
  using std::exp;
  if (!c.driven()) return {Scalar(1), h, Scalar(0.5) * h * h, Scalar(0)};
  const Scalar x = c.a * h;
  return {exp(-x), h * zoh_velocity_factor(x), h * h * zoh_position_factor(x), c.gain * c.b * u};
}

/// The non-identity entries of a sub-step's Jacobian F. The yaw-rate column of the position
/// rows is the heading column times lag/2 (r moves the mid-step heading); gps_bias_decay is
/// e^(−h/τ) of the GPS-bias rows (1 with the bias off).
template <class Scalar>
struct NavigationJacobian {
  Scalar north_speed, north_heading, east_speed, east_heading, heading_yaw, speed_decay, yaw_decay,
      h, gps_bias_decay;
};

/// M ← F M in place (rows that others read are overwritten last).
template <class Scalar, int N>
void apply_navigation_jacobian(const NavigationJacobian<Scalar>& F,
                               Eigen::Matrix<Scalar, N, N>& M) noexcept {
  const Scalar half_lag = Scalar(0.5) * F.heading_yaw;
  const auto turn = (M.row(kNavHeading) + half_lag * M.row(kNavYawRate)).eval();
  M.row(kNavNorth) +=
      F.north_speed * M.row(kNavSpeed) + F.north_heading * turn + F.h * M.row(kNavCurrentNorth);
  M.row(kNavEast) +=
      F.east_speed * M.row(kNavSpeed) + F.east_heading * turn + F.h * M.row(kNavCurrentEast);
  M.row(kNavHeading) += F.heading_yaw * M.row(kNavYawRate);
  M.row(kNavSpeed) *= F.speed_decay;
  M.row(kNavYawRate) *= F.yaw_decay;
  M.row(kNavGpsBiasNorth) *= F.gps_bias_decay;
  M.row(kNavGpsBiasEast) *= F.gps_bias_decay;
}

/// The entries of a transition Φ (a product of sub-step Jacobians from apply_navigation_jacobian)
/// that can differ from the identity's; every other entry is exactly the identity's.
/// covariance_times_transition_transposed is built from this list, replay's
/// --every-sample spills only these entries, and navigation_edges_test checks the pattern.
struct NavigationTransitionEntry {
  int row, column;
};
inline constexpr NavigationTransitionEntry kNavTransitionPattern[] = {
    {kNavNorth, kNavNorth},
    {kNavNorth, kNavHeading},
    {kNavNorth, kNavSpeed},
    {kNavNorth, kNavYawRate},
    {kNavNorth, kNavCurrentNorth},
    {kNavEast, kNavEast},
    {kNavEast, kNavHeading},
    {kNavEast, kNavSpeed},
    {kNavEast, kNavYawRate},
    {kNavEast, kNavCurrentEast},
    {kNavHeading, kNavHeading},
    {kNavHeading, kNavYawRate},
    {kNavSpeed, kNavSpeed},
    {kNavYawRate, kNavYawRate},
    {kNavGpsBiasNorth, kNavGpsBiasNorth},
    {kNavGpsBiasEast, kNavGpsBiasEast}};
inline constexpr int kNavTransitionPatternSize =
    static_cast<int>(sizeof kNavTransitionPattern / sizeof kNavTransitionPattern[0]);

/// Each row of kNavTransitionPattern lists its diagonal entry first (the product below starts
/// each column there).
constexpr bool transition_pattern_rows_start_on_the_diagonal() {
  bool seen[kNavMaxStates] = {};
  for (const NavigationTransitionEntry& e : kNavTransitionPattern) {
    if (!seen[e.row] && e.row != e.column) return false;
    seen[e.row] = true;
  }
  return true;
}
static_assert(transition_pattern_rows_start_on_the_diagonal());

/// P Φᵀ for a transition Φ of kNavTransitionPattern (any P; (Φ P)ᵀ for a symmetric one):
/// column i is Σ_j Φ_ij P.col(j) over the row's pattern entries, and P.col(i) for an identity
/// row. So P Φᵀ takes 16 columns of P (~160 products) instead of a dense product (1,000); the
/// smoothers need it at every filter time (rts_step's gain, the grid smoother's Σ Φᵀ).
template <class Scalar, int N, class Transition, class Covariance>
Eigen::Matrix<Scalar, N, N> covariance_times_transition_transposed(const Transition& transition,
                                                                   const Covariance& P) noexcept {
  static_assert(N == kNavMaxStates, "the pattern is the navigation filter's");
  Eigen::Matrix<Scalar, N, N> X = P;  // the identity rows (currents, compass bias)
  for (const NavigationTransitionEntry& e : kNavTransitionPattern) {
    if (e.row == e.column)
      X.col(e.row) = transition(e.row, e.row) * P.col(e.row);
    else
      X.col(e.row) += transition(e.row, e.column) * P.col(e.column);
  }
  return X;
}

/// ceil(dt / max_substep_s) sub-steps, at least 1 and at most max_substeps.
template <class Scalar>
int navigation_substeps(const NavigationSettings<Scalar>& s, double dt) noexcept {
  const double ratio = dt / static_cast<double>(s.max_substep_s);
  if (ratio >= static_cast<double>(s.max_substeps)) return s.max_substeps;
  return ratio <= 1.0 ? 1 : static_cast<int>(std::ceil(ratio));
}

/// One sub-step of length h with the inputs held: x by the discretised dynamics,
/// P ← F P Fᵀ + Q h (first-order white-noise discretisation; Q diagonal but for the currents'
/// sway block) and Φ ← F Φ. The GPS
/// bias is discretised exactly: b ← e b, Q_b = σ² (1 − e²), e = e^(−h/τ). speed_noise and
/// yaw_noise are the intensities q_U and q_r for this sub-step (ThrottleDeparture::noise,
/// scheduled_yaw_noise).
template <class Scalar, int N>
void navigation_substep(const NavigationSettings<Scalar>& settings, const Scalar& speed_input,
                        const Scalar& yaw_input, const Scalar& speed_noise, const Scalar& yaw_noise,
                        const Scalar& h, Eigen::Matrix<Scalar, N, 1>& x,
                        Eigen::Matrix<Scalar, N, N>& P,
                        Eigen::Matrix<Scalar, N, N>& transition) noexcept {
  using std::cos;
  using std::exp;
  using std::sin;
  const NavigationChannelStep<Scalar> sp = navigation_channel_step(settings.speed, speed_input, h);
  const NavigationChannelStep<Scalar> yw = navigation_channel_step(settings.yaw, yaw_input, h);
  const Scalar U = x(kNavSpeed), r = x(kNavYawRate), psi = x(kNavHeading);
  const Scalar turn = yw.lag * r + yw.input_lag * yw.drive;
  const Scalar mid = psi + Scalar(0.5) * turn;  // the heading half-way through the sub-step
  const Scalar c = cos(mid), s = sin(mid);
  const Scalar bias_decay =
      settings.gps_bias ? Scalar(exp(-h / settings.gps_bias_time_constant)) : Scalar(1);
  const NavigationJacobian<Scalar> F{h * c,    -h * U * s, h * s, h * U * c, yw.lag,
                                     sp.decay, yw.decay,   h,     bias_decay};
  x(kNavNorth) += h * (U * c + x(kNavCurrentNorth));
  x(kNavEast) += h * (U * s + x(kNavCurrentEast));
  x(kNavHeading) = wrap_pi(psi + turn);
  x(kNavSpeed) = sp.decay * U + sp.lag * sp.drive;
  x(kNavYawRate) = yw.decay * r + yw.lag * yw.drive;
  x(kNavGpsBiasNorth) *= bias_decay;
  x(kNavGpsBiasEast) *= bias_decay;
  apply_navigation_jacobian(F, P);
  P.transposeInPlace();
  apply_navigation_jacobian(F, P);
  P(kNavHeading, kNavHeading) += settings.heading_noise * h;
  P(kNavSpeed, kNavSpeed) += speed_noise * h;
  P(kNavYawRate, kNavYawRate) += yaw_noise * h;
  // The sway acceleration across the mid-step heading, n = (−s, c), enters through the
  // currents: Q_c = q_c I + q_v n nᵀ.
  const Scalar sway = settings.sway_noise * h;
  P(kNavCurrentNorth, kNavCurrentNorth) += settings.current_noise * h + sway * s * s;
  P(kNavCurrentEast, kNavCurrentEast) += settings.current_noise * h + sway * c * c;
  P(kNavCurrentNorth, kNavCurrentEast) -= sway * s * c;
  P(kNavCurrentEast, kNavCurrentNorth) -= sway * s * c;
  if (settings.gps_bias) {
    const Scalar bias_noise =
        settings.gps_bias_sd * settings.gps_bias_sd * (Scalar(1) - bias_decay * bias_decay);
    P(kNavGpsBiasNorth, kNavGpsBiasNorth) += bias_noise;
    P(kNavGpsBiasEast, kNavGpsBiasEast) += bias_noise;
  }
  if (settings.compass_bias) P(kNavCompassBias, kNavCompassBias) += settings.compass_bias_noise * h;
  apply_navigation_jacobian(F, transition);
}

/// NavigationFilter::compass_bias_sensitivity J after an update of gain K: J + K (∂z/∂bψ − H J),
/// ∂z/∂bψ 1 for the compass (it reads ψ + bψ) and 0 for every other sensor.
template <class Scalar, int N, int M>
void update_bias_sensitivity(const Eigen::Matrix<Scalar, N, M>& K,
                             const Eigen::Matrix<Scalar, M, N>& H, bool compass,
                             Eigen::Matrix<Scalar, N, 1>& J) noexcept {
  Eigen::Matrix<Scalar, M, 1> effect = H * J;
  if (compass) effect(0) -= Scalar(1);
  J.noalias() -= K * effect;
}

/// A state started again (reinitialise_states' mask) carries no effect of the bias: its P0 holds
/// it.
template <class Scalar, int N>
void forget_bias_sensitivity(std::uint32_t mask, Eigen::Matrix<Scalar, N, 1>& J) noexcept {
  for (int i = 0; i < N; ++i)
    if ((mask & (1u << i)) != 0) J(i) = Scalar(0);
}

/// The ground velocity's noise: σ_v² per axis, plus a crab β the model does not carry (course =
/// ψ + β, β white of variance σ_β²) across the heading: σ_β² (∂v/∂ψ)(∂v/∂ψ)ᵀ = σ_β² U² n nᵀ,
/// nothing at a drift (U ≈ 0), where the Doppler velocity keeps its whole worth.
template <class Scalar>
Eigen::Matrix<Scalar, 2, 2> velocity_noise(const Scalar& variance, const Scalar& crab_variance,
                                           const Scalar (&velocity_by_heading)[2]) noexcept {
  const Scalar* h = velocity_by_heading;  // ∂v/∂ψ = U n
  Eigen::Matrix<Scalar, 2, 2> R;
  R << variance + crab_variance * h[0] * h[0], crab_variance * h[0] * h[1],
      crab_variance * h[0] * h[1], variance + crab_variance * h[1] * h[1];
  return R;
}

}  // namespace jaia_aie::detail
