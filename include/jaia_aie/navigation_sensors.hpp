#pragma once
// The navigation filter's sensors (navigation_filter.hpp): their names, per-sensor counts and
// gate state, which states a persistent run of rejections resets, and the Joseph-form
// covariance update every measurement shares.
#include <Eigen/Core>
#include <cstdint>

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

/// P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ (Joseph form) with A = I − K H applied as a rank-M
/// correction: A P = P − K (H P) with H P = (P Hᵀ)ᵀ, then (A P) Aᵀ = A P − (A P Hᵀ) Kᵀ.
template <class Scalar, int N, int M>
void joseph_update(const Eigen::Matrix<Scalar, N, M>& K, const Eigen::Matrix<Scalar, N, M>& PHt,
                   const Eigen::Matrix<Scalar, M, N>& H, const Eigen::Matrix<Scalar, M, M>& R,
                   Eigen::Matrix<Scalar, N, N>& P) noexcept {
  // Lazy (coefficient-based) products: Eigen's general kernels cost more at these sizes.
  Eigen::Matrix<Scalar, N, N> AP = P;
  AP.noalias() -= K.lazyProduct(PHt.transpose());
  const Eigen::Matrix<Scalar, N, M> APHt = AP.lazyProduct(H.transpose());
  P = AP;
  P.noalias() -= APHt.lazyProduct(K.transpose());
  P.noalias() += K.lazyProduct(Eigen::Matrix<Scalar, M, N>(R.lazyProduct(K.transpose())));
}

}  // namespace detail
}  // namespace jaia_aie
