#pragma once
// Surge and heading models: p'' = -a p' + b u, discretised exactly under a zero-order hold and
// augmented with the previous position so that the output is the increment over one step
// (docs/algorithm.md §1). One template serves the filters (double, float, long double)
// and the identifier (ceres::Jet).
#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "jaia_aie/grid_defaults.hpp"
#include "jaia_aie/validation.hpp"

namespace jaia_aie {

/// Indices of the augmented state x = [p, v, p_prev].
enum StateIndex : int { kPosition = 0, kVelocity = 1, kPreviousPosition = 2 };

/// The continuous model p'' = -a p' + b u, with the output gain of the increment model.
template <class Scalar>
struct ContinuousModel {
  Scalar a;     ///< drag over inertia [1/s], a >= 0
  Scalar b;     ///< input gain
  Scalar gain;  ///< output gain γ of y = γ (p_k - p_{k-1})
};

namespace detail {

/// (x - (1 - e^{-x})) / x², the T²-normalised first entry of B, accurate for all x >= 0:
/// a Taylor series near 0 (where the direct form cancels) and the direct form elsewhere.
template <class Scalar>
Scalar zoh_position_factor(const Scalar& x) {
  using std::expm1;
  if (x < Scalar(0.1)) {
    // Σ_{n>=0} (-x)^n / (n+2)!, truncated where the next term is below 1e-19 for x < 0.1.
    Scalar sum = Scalar(0.0);
    double factorial = 1.0 * 2.0 * 3.0 * 4.0 * 5.0 * 6.0 * 7.0 * 8.0 * 9.0 * 10.0 * 11.0;
    for (int n = 9; n >= 0; --n) {
      sum = Scalar(1.0 / factorial) - x * sum;
      factorial /= static_cast<double>(n + 2);
    }
    return sum;
  }
  return (x + expm1(-x)) / (x * x);
}

/// (1 - e^{-x}) / x, accurate near 0.
template <class Scalar>
Scalar zoh_velocity_factor(const Scalar& x) {
  using std::expm1;
  // Below 1e-8 the next term, x³/24, is under 1e-25: exact to long double precision.
  if (x < Scalar(1e-8)) return Scalar(1.0) - x * (Scalar(0.5) - x * Scalar(1.0 / 6.0));
  return -expm1(-x) / x;
}

}  // namespace detail

/// The augmented increment model x_{k+1} = A x_k + B u_k, y_k = C x_k with x = [p, v, p_prev]:
///
///     A = [[1, g, 0], [0, e, 0], [1, 0, 0]],  B = b [(T - g)/a, g, 0]ᵀ,  C = γ [1, 0, -1]
///
/// e = exp(-aT), g = (1 - e)/a (→ T as aT → 0), (T - g)/a → T²/2.
template <class Scalar>
class IncrementModel {
 public:
  static constexpr int kStates = 3;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using RowVector3 = Eigen::Matrix<Scalar, 1, 3>;

  /// Discretises without validating (for automatic differentiation inside a cost functor).
  static IncrementModel discretise(const Scalar& a, const Scalar& b, const Scalar& gain,
                                   const Scalar& step_s) {
    using std::exp;
    IncrementModel model;
    model.continuous_ = {a, b, gain};
    model.step_s_ = step_s;
    const Scalar x = a * step_s;
    model.decay_ = exp(-x);
    model.lag_ = step_s * detail::zoh_velocity_factor(x);
    const Scalar position_input = step_s * step_s * detail::zoh_position_factor(x);
    model.A_ << Scalar(1.0), model.lag_, Scalar(0.0),  //
        Scalar(0.0), model.decay_, Scalar(0.0),        //
        Scalar(1.0), Scalar(0.0), Scalar(0.0);
    model.B_ << b * position_input, b * model.lag_, Scalar(0.0);
    model.C_ << gain, Scalar(0.0), -gain;
    return model;
  }

  /// a >= 0, b and gain finite and non-zero, step_s > 0, all finite.
  static Validation validate(const Scalar& a, const Scalar& b, const Scalar& gain,
                             const Scalar& step_s) noexcept {
    using std::isfinite;
    if (!(isfinite(a) && !(a < Scalar(0.0)))) return {"model: 'a' must be finite and >= 0"};
    if (!(isfinite(b) && b != Scalar(0.0))) return {"model: 'b' must be finite and non-zero"};
    if (!(isfinite(gain) && gain != Scalar(0.0)))
      return {"model: 'gain' must be finite and non-zero"};
    if (!(isfinite(step_s) && step_s > Scalar(0.0))) return {"model: step must be finite and > 0"};
    return {};
  }

  /// The no-throw path: the model, or nothing (and why in *result) if validate() fails.
  static std::optional<IncrementModel> create(const Scalar& a, const Scalar& b, const Scalar& gain,
                                              const Scalar& step_s,
                                              Validation* result = nullptr) noexcept {
    if (!detail::accept(validate(a, b, gain, step_s), result)) return std::nullopt;
    return discretise(a, b, gain, step_s);
  }

  /// Validating constructor; throws std::invalid_argument with validate()'s text.
  IncrementModel(const Scalar& a, const Scalar& b, const Scalar& gain, const Scalar& step_s) {
    detail::throw_if_invalid(validate(a, b, gain, step_s));
    *this = discretise(a, b, gain, step_s);
  }

  /// Physical parameters m ẍ + d ẋ = u (or I θ̈ + c θ̇ = r): inertia > 0, drag >= 0, finite.
  static Validation validate_inertia_drag(const Scalar& inertia, const Scalar& drag) noexcept {
    using std::isfinite;
    if (!(isfinite(inertia) && inertia > Scalar(0.0)))
      return {"model: inertia (m or I) must be finite and > 0"};
    if (!(isfinite(drag) && !(drag < Scalar(0.0))))
      return {"model: drag (d or c) must be finite and >= 0"};
    return {};
  }

  /// From physical parameters: a = d/m, b = 1/m. Throws std::invalid_argument when invalid.
  static IncrementModel from_inertia_drag(const Scalar& inertia, const Scalar& drag,
                                          const Scalar& gain, const Scalar& step_s) {
    detail::throw_if_invalid(validate_inertia_drag(inertia, drag));
    return IncrementModel(drag / inertia, Scalar(1.0) / inertia, gain, step_s);
  }

  /// The paper's surge model (printed exponent a = 0.66397, b = 1, γ = 1.4162).
  static IncrementModel surge_paper(const Scalar& step_s = Scalar(kDefaultStepS)) {
    return IncrementModel(Scalar(0.66397), Scalar(1.0), Scalar(1.4162), step_s);
  }
  /// The paper's heading model (printed exponent a = 1.82249, b = 1, γ = 0.200474).
  static IncrementModel heading_paper(const Scalar& step_s = Scalar(kDefaultStepS)) {
    return IncrementModel(Scalar(1.82249), Scalar(1.0), Scalar(0.200474), step_s);
  }

  const Matrix3& A() const { return A_; }
  const Vector3& B() const { return B_; }
  const RowVector3& C() const { return C_; }
  const ContinuousModel<Scalar>& continuous() const { return continuous_; }
  const Scalar& a() const { return continuous_.a; }
  const Scalar& b() const { return continuous_.b; }
  const Scalar& gain() const { return continuous_.gain; }
  const Scalar& step_s() const { return step_s_; }
  /// e = exp(-aT)
  const Scalar& decay() const { return decay_; }
  /// g = (1 - e)/a
  const Scalar& lag() const { return lag_; }

  /// Steady-state increment per unit input, y/u = γ b T / a (∞ for a = 0).
  Scalar dc_gain() const { return continuous_.gain * continuous_.b * step_s_ / continuous_.a; }

 private:
  IncrementModel() = default;

  ContinuousModel<Scalar> continuous_{};
  Scalar step_s_{};
  Scalar decay_{};
  Scalar lag_{};
  Matrix3 A_;
  Vector3 B_;
  RowVector3 C_;
};

}  // namespace jaia_aie
