#pragma once
// The navigation filter's sensors (navigation_filter.hpp): their names, per-sensor counts and
// gate state, their measurement models (GPS, and the Jacobians of SOG and COG about the ground
// velocity), which states a persistent run of rejections resets, and the Joseph-form
// covariance update every measurement shares.
#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie {

enum NavigationSensor : int { kSensorGps = 0, kSensorHeading, kSensorSog, kSensorCog };
inline constexpr int kNavigationSensors = 4;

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

/// The gate settings of a sensor.
template <class Scalar>
const MeasurementGate<Scalar>& navigation_gate(const NavigationSettings<Scalar>& settings,
                                               NavigationSensor sensor) noexcept {
  const MeasurementGate<Scalar>* gates[] = {&settings.gps, &settings.heading, &settings.sog,
                                            &settings.cog};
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

/// H of speed over ground |v| about the ground velocity v = U (c, s) + (cN, cE), c = cos ψ,
/// s = sin ψ, speed = |v|.
template <class Scalar, int N>
void sog_jacobian(const Eigen::Matrix<Scalar, 2, 1>& v, const Scalar& speed, const Scalar& U,
                  const Scalar& c, const Scalar& s, Eigen::Matrix<Scalar, 1, N>& H) noexcept {
  H.setZero();
  H(0, kNavSpeed) = (v(0) * c + v(1) * s) / speed;
  H(0, kNavHeading) = U * (v(1) * c - v(0) * s) / speed;
  H(0, kNavCurrentNorth) = v(0) / speed;
  H(0, kNavCurrentEast) = v(1) / speed;
}

/// H of course over ground atan2(vE, vN) about the same ground velocity, speed2 = |v|².
template <class Scalar, int N>
void cog_jacobian(const Eigen::Matrix<Scalar, 2, 1>& v, const Scalar& speed2, const Scalar& U,
                  const Scalar& c, const Scalar& s, Eigen::Matrix<Scalar, 1, N>& H) noexcept {
  H.setZero();
  H(0, kNavSpeed) = (v(0) * s - v(1) * c) / speed2;
  H(0, kNavHeading) = U * (v(0) * c + v(1) * s) / speed2;
  H(0, kNavCurrentNorth) = -v(1) / speed2;
  H(0, kNavCurrentEast) = v(0) / speed2;
}

/// trace G P Gᵀ, the variance of the ground velocity, G its Jacobian in (ψ, U, cN, cE).
template <class Scalar, int N>
Scalar ground_velocity_variance(const Eigen::Matrix<Scalar, N, N>& P, const Scalar& U,
                                const Scalar& c, const Scalar& s) noexcept {
  const int index[3] = {kNavHeading, kNavSpeed, kNavCurrentNorth};
  const Scalar north[3] = {-U * s, c, Scalar(1)};
  const int east_index[3] = {kNavHeading, kNavSpeed, kNavCurrentEast};
  const Scalar east[3] = {U * c, s, Scalar(1)};
  Scalar variance(0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      variance += north[i] * north[j] * P(index[i], index[j]) +
                  east[i] * east[j] * P(east_index[i], east_index[j]);
  return variance;
}

/// The states a persistent run of rejections re-initialises (to P0's variance, no correlation)
/// before the measurement is fused ungated. A GPS jump resets the position and, when it is on,
/// the GPS bias (its variance back to σ²: the old estimate says little about the new error);
/// the ungated fix then apportions the jump between them by those variances.
inline std::uint32_t navigation_reset_mask(NavigationSensor sensor, bool gps_bias) noexcept {
  switch (sensor) {
    case kSensorGps:
      return (1u << kNavNorth) | (1u << kNavEast) |
             (gps_bias ? (1u << kNavGpsBiasNorth) | (1u << kNavGpsBiasEast) : 0u);
    case kSensorHeading:
      return 1u << kNavHeading;
    case kSensorSog:
      return 1u << kNavSpeed;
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
