#pragma once
// Plain settings of the filters (no JSON here: the header library depends on Eigen only).
#include <Eigen/Core>

namespace jaia_aie {

/// Largest input-subsystem order and filter window of the run-time-sized estimator.
inline constexpr int kMaxNe = 8;
inline constexpr int kMaxNf = 16;
inline constexpr int kMaxThetaSize = 2 * kMaxNe + 1;

/// Noise and initial conditions of the increment Kalman filter, in the model's coordinates
/// x = [p, v, p_prev] (aie-algorithm.md §3).
template <class Scalar>
struct NoiseSettings {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Matrix3 V1 = Matrix3::Identity() * Scalar(1e-2);  ///< process noise covariance
  Scalar V2 = Scalar(1.0);                          ///< measurement noise variance
  Matrix3 P0 = Matrix3::Identity();                 ///< initial forecast covariance
  Vector3 x0 = Vector3::Zero();                     ///< initial forecast
};

/// Hyperparameters of retrospective-cost input estimation (aie-algorithm.md §4).
template <class Scalar>
struct AieSettings {
  using ThetaMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    kMaxThetaSize, kMaxThetaSize>;
  int ne = 4;  ///< input-subsystem order, 1..kMaxNe; lθ = 2 ne + 1
  int nf = 8;  ///< filter window, 1..kMaxNf
  Scalar Rz = Scalar(1.0);
  Scalar Rd = Scalar(50.0);
  ThetaMatrix Rtheta = ThetaMatrix::Identity(9, 9);  ///< lθ×lθ, positive definite
  Scalar lambda = Scalar(1.0);                       ///< forgetting factor in (0, 1]
  Scalar max_abs_input = Scalar(1e4);                ///< |û| above this raises kInputRunaway
};

/// The random-walk augmented Kalman filter's extra settings: u_{k+1} = u_k + w, var(w) = q_u.
template <class Scalar>
struct AugmentedKfSettings {
  Scalar q_u = Scalar(1e-2);             ///< input random-walk variance per step
  Scalar input_variance0 = Scalar(1.0);  ///< initial variance of the input state
  Scalar input0 = Scalar(0.0);           ///< initial input estimate
};

}  // namespace jaia_aie
