#pragma once
// Plain settings of the filters (no JSON here: the header library depends on Eigen only).
#include <Eigen/Core>

namespace jaia_aie {

/// Largest input-subsystem order and filter window of the run-time-sized estimator.
inline constexpr int kMaxNe = 8;
inline constexpr int kMaxNf = 16;
inline constexpr int kMaxThetaSize = 2 * kMaxNe + 1;

/// Noise and initial conditions of the increment Kalman filter, in the model's coordinates
/// x = [p, v, p_prev] (docs/algorithm.md §3).
template <class Scalar>
struct NoiseSettings {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Matrix3 V1 = Matrix3::Identity() * Scalar(1e-2);  ///< process noise covariance
  Scalar V2 = Scalar(1.0);                          ///< measurement noise variance
  Matrix3 P0 = Matrix3::Identity();                 ///< initial forecast covariance
  Vector3 x0 = Vector3::Zero();                     ///< initial forecast
};

/// Longest window of the AIE's innovation statistics (health monitor, variable forgetting).
inline constexpr int kMaxInnovationWindow = 64;

/// The AIE's divergence monitor (algorithm.md §4, "Divergence monitor"). Over the last `window`
/// steps with a measurement it watches the mean normalised innovation z²/S; at every step |û|
/// (against AieSettings::max_abs_input) and tr P^θ. Any of them out of bounds resets θ and P^θ
/// and raises kInputReset. The thresholds sit far above what healthy runs reach (measured in
/// algorithm.md), so that the monitor never fires on them.
template <class Scalar>
struct AieHealthSettings {
  bool enabled = true;
  int window = 10;                         ///< measured steps, 1..kMaxInnovationWindow
  Scalar nis_threshold = Scalar(1e3);      ///< mean z²/S over the window above this: diverged
  Scalar covariance_growth = Scalar(1e2);  ///< tr P^θ above this × tr P^θ_0: diverged
};

/// How the RLS forgets: the constant λ, or λ_k = λ / (1 + η max(g_k, 0)) (bounded below by
/// min_lambda) from the recent normalised innovations (algorithm.md §4, "Variable-rate
/// forgetting").
enum class AieForgetting { kConstant, kVariable };

template <class Scalar>
struct VariableForgettingSettings {
  Scalar eta = Scalar(0.01);        ///< η ≥ 0, the forgetting rate per unit of g
  int short_window = 5;             ///< τn measured steps, 1 ≤ τn < τd
  int long_window = 50;             ///< τd measured steps, ≤ kMaxInnovationWindow
  Scalar min_lambda = Scalar(0.9);  ///< lower bound of λ_k, in (0, 1]
};

/// Hyperparameters of retrospective-cost input estimation (docs/algorithm.md §4).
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
  /// |û| above this raises kInputRunaway (the presets derive it: steady_input_bound)
  Scalar max_abs_input = Scalar(1e4);
  AieHealthSettings<Scalar> health;
  AieForgetting forgetting = AieForgetting::kConstant;
  VariableForgettingSettings<Scalar> variable_forgetting;  ///< used with AieForgetting::kVariable
};

/// The random-walk augmented Kalman filter's extra settings: u_{k+1} = u_k + w, var(w) = q_u.
template <class Scalar>
struct AugmentedKfSettings {
  Scalar q_u = Scalar(1e-2);             ///< input random-walk variance per step
  Scalar input_variance0 = Scalar(1.0);  ///< initial variance of the input state
  Scalar input0 = Scalar(0.0);           ///< initial input estimate
};

}  // namespace jaia_aie
