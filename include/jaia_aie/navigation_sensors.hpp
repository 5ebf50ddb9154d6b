#pragma once
// The navigation filter's sensors (navigation_filter.hpp): their names, per-sensor counts and
// gate state, their measurement models (GPS, and the Jacobians of SOG and COG about the ground
// velocity), which states a persistent run of rejections resets, and the Joseph-form
// covariance update every measurement shares.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "jaia_aie/fixed_symmetric.hpp"
#include "jaia_aie/rts_smoother.hpp"  // kNavMaxChangeRank

#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie {

/// kSensorVelocity: SOG and COG of one epoch fused together as the ground velocity vector.
enum NavigationSensor : int {
  kSensorGps = 0,
  kSensorHeading,
  kSensorSog,
  kSensorCog,
  kSensorVelocity
};
inline constexpr int kNavigationSensors = 5;
/// The sensors' names (summary.json, tune's report, the warnings), in NavigationSensor's order.
inline constexpr const char* kNavigationSensorNames[kNavigationSensors] = {"gps", "heading", "sog",
                                                                           "cog", "velocity"};

/// Per-sensor counts: fused (including resets), rejected by the gate, resets, and samples not
/// fused because they were missing or below the minimum speed.
struct NavigationSensorCounts {
  long long fused = 0, rejected = 0, resets = 0, skipped = 0;
};

namespace detail {

/// One sensor's last innovation (the second entry 0 but for GPS), its covariance and NIS, its
/// counts and its run of consecutive rejections.
template <class Scalar>
struct NavigationSensorState {
  Eigen::Matrix<Scalar, 2, 1> innovation = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 2> innovation_covariance = Eigen::Matrix<Scalar, 2, 2>::Zero();
  Scalar nis = Scalar(0);
  NavigationSensorCounts counts;
  int rejection_run = 0;
  double run_start = 0.0;
  bool initialised = false;
};

/// A reading bit-identical to the previous ones for at least `limit` seconds is a frozen sensor
/// (a noisy compass never repeats itself that long; sample-and-hold duplicates of a slower
/// sensor last one of its periods): rejected until the value changes (limit 0: no check).
template <class Scalar>
struct FrozenSensorCheck {
  Scalar value = std::numeric_limits<Scalar>::quiet_NaN();  ///< the last reading
  double since = 0.0;                                       ///< when it was first seen
  bool frozen(const Scalar& reading, double time, const Scalar& limit) noexcept {
    if (!(reading == value)) {
      value = reading;
      since = time;
      return false;
    }
    return limit > Scalar(0) && time - since >= static_cast<double>(limit);
  }
};

/// Without a command, the yaw rate's noise scheduled by the compass's innovations
/// (YawNoiseSchedule): their running mean NIS, exponentially weighted in time, each NIS capped
/// at the gate so that one wild reading moves it by a bounded step.
template <class Scalar>
struct RunningNis {
  Scalar mean = Scalar(0);
  double last = 0.0;
  bool started = false;
  /// q_r at the mean after this reading's NIS (none: at the mean as it is).
  Scalar scheduled_noise(const NavigationSettings<Scalar>& s,
                         const std::optional<Scalar>& nis = std::nullopt,
                         double time = 0.0) noexcept {
    using std::exp;
    const YawNoiseSchedule<Scalar>& schedule = s.yaw_noise_schedule;
    if (!schedule.enabled || !(schedule.compass_window > Scalar(0))) return s.yaw.process_noise;
    if (nis) {
      const Scalar capped = *nis < s.heading.threshold ? *nis : s.heading.threshold;  // NaN: cap
      const Scalar keep =
          started ? Scalar(exp(-(time - last) / static_cast<double>(schedule.compass_window)))
                  : Scalar(0);
      mean = keep * mean + (Scalar(1) - keep) * capped;
      last = time;
      started = true;
    }
    const Scalar ratio = (mean - Scalar(1)) / (schedule.compass_full_nis - Scalar(1));
    const Scalar weight = ratio > Scalar(0) ? (ratio < Scalar(1) ? ratio : Scalar(1)) : Scalar(0);
    const Scalar quiet = schedule.compass_quiet_fraction;
    return s.yaw.process_noise * (quiet + (Scalar(1) - quiet) * weight);
  }
};

/// The throttle command's departure from its recent past (SpeedNoiseSchedule): the command held
/// since `time` and its departure d = c − c̄ then; c̄ then relaxes to c, so d decays as
/// e^(−(t − time) / window).
template <class Scalar>
struct ThrottleDeparture {
  Scalar command{}, departure{};
  double time = 0.0;
  bool started = false;
  /// A new command at `t`: c̄ is the old command's mean carried to t (exact for a held command).
  void set(const Scalar& c, double t, const Scalar& window) noexcept {
    using std::exp;
    if (started) {
      const Scalar mean = command - departure * Scalar(exp(-(t - time) / double(window)));
      departure = c - mean;
    }
    command = c;
    time = t;
    started = true;
  }
  /// q_U over a sub-step whose mid-point is at `t`.
  Scalar noise(const NavigationSettings<Scalar>& s, double t) const noexcept {
    using std::exp;
    const SpeedNoiseSchedule<Scalar>& schedule = s.speed_noise_schedule;
    const Scalar quiet = s.speed.process_noise;
    if (!schedule.enabled || !(departure != Scalar(0)) || !(schedule.full_noise > quiet))
      return quiet;  // a held command (departure 0) costs no exp
    const Scalar ratio =
        departure * Scalar(exp(-(t - time) / double(schedule.window))) / schedule.full_change;
    const Scalar weight = ratio * ratio < Scalar(1) ? ratio * ratio : Scalar(1);
    return quiet + (schedule.full_noise - quiet) * weight;
  }
};

/// The gate settings of a sensor.
template <class Scalar>
const MeasurementGate<Scalar>& navigation_gate(const NavigationSettings<Scalar>& settings,
                                               NavigationSensor sensor) noexcept {
  const MeasurementGate<Scalar>* gates[] = {&settings.gps, &settings.heading, &settings.sog,
                                            &settings.cog, &settings.velocity};
  return *gates[sensor];
}

/// The GPS fix's measurement model: its Jacobian and the predicted fix (position, + b_gps).
template <class Scalar, int N>
void gps_measurement_model(const Eigen::Matrix<Scalar, N, 1>& x, bool gps_bias,
                           Eigen::Matrix<Scalar, 2, N>& H,
                           Eigen::Matrix<Scalar, 2, 1>& predicted) noexcept {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  H.setZero();
  H(0, kNavNorth) = H(1, kNavEast) = Scalar(1);
  predicted = Vector2(x(kNavNorth), x(kNavEast));
  if (gps_bias) {
    H(0, kNavGpsBiasNorth) = H(1, kNavGpsBiasEast) = Scalar(1);
    predicted += Vector2(x(kNavGpsBiasNorth), x(kNavGpsBiasEast));
  }
}

/// The ground velocity v = U (c, s) + (cN, cE), c = cos ψ, s = sin ψ, and its derivatives by ψ
/// and U per axis (by the currents: the identity).
template <class Scalar>
struct GroundVelocity {
  Eigen::Matrix<Scalar, 2, 1> v;
  Scalar heading[2], speed[2];
};

template <class Scalar, int N>
GroundVelocity<Scalar> ground_velocity(const Eigen::Matrix<Scalar, N, 1>& x, const Scalar& c,
                                       const Scalar& s) noexcept {
  const Scalar U = x(kNavSpeed);
  GroundVelocity<Scalar> g;
  g.v << U * c + x(kNavCurrentNorth), U * s + x(kNavCurrentEast);
  g.heading[0] = -U * s;
  g.heading[1] = U * c;
  g.speed[0] = c;
  g.speed[1] = s;
  return g;
}

/// Row `axis` of the ground velocity's Jacobian, weighted: H += weight ∂v_axis/∂x.
template <class Scalar, int N>
void add_ground_velocity_row(const GroundVelocity<Scalar>& g, int axis, const Scalar& weight,
                             Eigen::Matrix<Scalar, 1, N>& H) noexcept {
  H(0, kNavHeading) += weight * g.heading[axis];
  H(0, kNavSpeed) += weight * g.speed[axis];
  H(0, axis == 0 ? kNavCurrentNorth : kNavCurrentEast) += weight;
}

/// H of speed over ground |v| about the ground velocity, speed = |v|.
template <class Scalar, int N>
void sog_jacobian(const GroundVelocity<Scalar>& g, const Scalar& speed,
                  Eigen::Matrix<Scalar, 1, N>& H) noexcept {
  H.setZero();
  add_ground_velocity_row(g, 0, g.v(0) / speed, H);
  add_ground_velocity_row(g, 1, g.v(1) / speed, H);
}

/// H of course over ground atan2(vE, vN) about the same ground velocity, speed2 = |v|².
template <class Scalar, int N>
void cog_jacobian(const GroundVelocity<Scalar>& g, const Scalar& speed2,
                  Eigen::Matrix<Scalar, 1, N>& H) noexcept {
  H.setZero();
  add_ground_velocity_row(g, 0, -g.v(1) / speed2, H);
  add_ground_velocity_row(g, 1, g.v(0) / speed2, H);
}

/// H of the ground velocity vector (north, east) itself.
template <class Scalar, int N>
void velocity_jacobian(const GroundVelocity<Scalar>& g, Eigen::Matrix<Scalar, 2, N>& H) noexcept {
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<Scalar, 1, N> row = Eigen::Matrix<Scalar, 1, N>::Zero();
    add_ground_velocity_row(g, axis, Scalar(1), row);
    H.row(axis) = row;
  }
}

/// trace G P Gᵀ, the variance of the ground velocity, G its Jacobian in (ψ, U, c).
template <class Scalar, int N>
Scalar ground_velocity_variance(const Eigen::Matrix<Scalar, N, N>& P,
                                const GroundVelocity<Scalar>& g) noexcept {
  Scalar variance(0);
  for (int axis = 0; axis < 2; ++axis) {
    const int index[3] = {kNavHeading, kNavSpeed, axis == 0 ? kNavCurrentNorth : kNavCurrentEast};
    const Scalar d[3] = {g.heading[axis], g.speed[axis], Scalar(1)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) variance += d[i] * d[j] * P(index[i], index[j]);
  }
  return variance;
}

/// The updates' change of the covariance since the last prediction, in factored form, with
/// their whitened directions and innovations and each update's first column (NavigationRecord);
/// rank −1: a state was re-initialised or more than kNavMaxChangeRank columns were needed.
template <class Scalar, int N>
struct NavigationChange {
  Eigen::Matrix<Scalar, N, kNavMaxChangeRank> factor = decltype(factor)::Zero();
  Eigen::Matrix<Scalar, N, kNavMaxChangeRank> direction = decltype(direction)::Zero();
  Eigen::Matrix<Scalar, kNavMaxChangeRank, 1> innovation = decltype(innovation)::Zero();
  std::array<bool, kNavMaxChangeRank> update_start{};
  int rank = 0;

  /// The update's P change −K S Kᵀ as −W Wᵀ: with S = L D Lᵀ (L unit lower), W = K L √D; and
  /// its whitened directions V = Hᵀ L⁻ᵀ D^−½ and innovations e = D^−½ L⁻¹ ν.
  template <int M>
  void append(const Eigen::Matrix<Scalar, N, M>& K, const Eigen::Matrix<Scalar, M, N>& H,
              const Eigen::Matrix<Scalar, M, 1>& nu, const FixedLdlt<Scalar, M>& ldlt) noexcept {
    using std::sqrt;
    if (rank < 0) return;
    if (rank + M > kNavMaxChangeRank) {
      rank = -1;
      return;
    }
    Eigen::Matrix<Scalar, M, N> V = H;  // transposed below
    Eigen::Matrix<Scalar, M, 1> e = nu;
    ldlt_whiten(ldlt, V);
    ldlt_whiten(ldlt, e);
    for (int c = 0; c < M; ++c) {
      Eigen::Matrix<Scalar, N, 1> w = K.col(c);
      for (int i = c + 1; i < M; ++i) w += ldlt.factor(i, c) * K.col(i);
      factor.col(rank) = w * sqrt(ldlt.factor(c, c));
      direction.col(rank) = V.row(c).transpose();
      innovation(rank) = e(c);
      update_start[static_cast<std::size_t>(rank)] = c == 0;
      ++rank;
    }
  }
};

/// The states a persistent run of rejections re-initialises (to P0's variance, no correlation)
/// before the measurement is fused ungated. A GPS jump resets the position and, when it is on,
/// the GPS bias (its variance back to σ²: the old estimate says little about the new error);
/// the ungated fix then apportions the jump between them by those variances.
inline std::uint32_t navigation_reset_mask(NavigationSensor sensor, bool gps_bias) noexcept {
  switch (sensor) {
    case kSensorGps:
      return (1u << kNavNorth) | (1u << kNavEast) |
             (gps_bias ? (1u << kNavGpsBiasNorth) | (1u << kNavGpsBiasEast) : 0u);
    case kSensorHeading:  // with the yaw rate: a heading far off may come from a runaway r
      return (1u << kNavHeading) | (1u << kNavYawRate);
    case kSensorSog:
      return 1u << kNavSpeed;
    case kSensorVelocity:  // the velocity through the water and the current, never the heading:
                           // at low speed the ground velocity says nothing of it
      return (1u << kNavSpeed) | (1u << kNavCurrentNorth) | (1u << kNavCurrentEast);
    default:  // The course disagrees persistently: the heading or the current is wrong (the
              // course cannot tell which), so both start again and it re-apportions them.
      return (1u << kNavHeading) | (1u << kNavCurrentNorth) | (1u << kNavCurrentEast);
  }
}

/// The states in `mask` start again: P0's variance, no correlation.
template <class Scalar, int N>
void reinitialise_states(std::uint32_t mask, const Eigen::Matrix<Scalar, N, 1>& P0_diagonal,
                         Eigen::Matrix<Scalar, N, N>& P) noexcept {
  for (int i = 0; i < N; ++i) {
    if ((mask & (1u << i)) == 0) continue;
    P.row(i).setZero();
    P.col(i).setZero();
    P(i, i) = P0_diagonal(i);
  }
}

/// The states a divergence restarts (NavigationFilter::recover_if_diverged).
inline constexpr std::uint32_t kNavDivergedStates = (1u << kNavHeading) | (1u << kNavYawRate);

/// A divergence as the smoother must see it: the runaway yaw rate and the heading it turned are
/// no estimate of anything, so in the record they start again in the prediction too (P⁻
/// re-initialised like P) and no longer depend on the previous estimate (their rows of Φ zero).
/// The RTS gain C = P Φᵀ (P⁻)⁻¹ then has zero columns for them, and the runaway is not carried
/// back in time. A reset after a run of rejections is not restarted so: its jump is carried back,
/// which on the real RTK logs is right (the rejected fixes were right and the prediction wrong;
/// restarting there took 202412051751's smoothed track from 0.032 to 0.155 m off its fixes;
/// docs/navigation.md, "Resets and the smoother").
template <class Scalar, int N>
void restart_diverged_prediction(const Eigen::Matrix<Scalar, N, 1>& P0_diagonal,
                                 Eigen::Matrix<Scalar, N, N>& predicted_P,
                                 Eigen::Matrix<Scalar, N, N>& transition) noexcept {
  reinitialise_states(kNavDivergedStates, P0_diagonal, predicted_P);
  for (int i = 0; i < N; ++i)
    if ((kNavDivergedStates & (1u << i)) != 0) transition.row(i).setZero();
}

/// P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ (Joseph form), expanded with G = P Hᵀ and
/// S = H P Hᵀ + R into P − K Gᵀ − G Kᵀ + K S Kᵀ: the same matrix for any gain K, at rank-M cost
/// (≈ 2 N² M products against ≈ 4 N² M for the factored form), and as insensitive to an error
/// δK in the gain: the first-order change −δK (G − K S)ᵀ − (G − K S) δKᵀ vanishes at K = G S⁻¹.
template <class Scalar, int N, int M>
void joseph_update(const Eigen::Matrix<Scalar, N, M>& K, const Eigen::Matrix<Scalar, N, M>& PHt,
                   const Eigen::Matrix<Scalar, M, M>& S, Eigen::Matrix<Scalar, N, N>& P) noexcept {
  // Lazy (coefficient-based) products: Eigen's general kernels cost more at these sizes.
  const Eigen::Matrix<Scalar, N, M> KS_minus_G = K.lazyProduct(S) - PHt;
  Eigen::Matrix<Scalar, N, N> correction;
  correction.noalias() = KS_minus_G.lazyProduct(K.transpose());  // K S Kᵀ − G Kᵀ
  correction.noalias() -= K.lazyProduct(PHt.transpose());        // − K Gᵀ
  P += correction;
}

}  // namespace detail
}  // namespace jaia_aie
