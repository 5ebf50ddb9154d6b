#pragma once
// The Ceres least-squares machinery shared by the step, ramp and log fits: one scalar parameter
// block per parameter (so any can be held fixed and `a` bounded below), residuals whitened by
// σ, an optional robust loss, DENSE_SVD covariance and the report statistics.
#include <ceres/ceres.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "identify/report.hpp"

namespace jaia_aie::identify {

enum class LossKind { kNone, kHuber, kCauchy };

const char* loss_name(LossKind loss);
LossKind parse_loss(const std::string& name);  ///< "none", "huber", "cauchy"; InputError otherwise

struct FitOptions {
  /// Standard deviation of one measurement, in the fitted quantity's units (heading: radians).
  /// Empty: σ is estimated from the residuals and the covariance scaled by σ̂² = SSR/(N − p).
  std::optional<double> sigma;
  LossKind loss = LossKind::kNone;
  /// Robust loss scale in the measurement's units. Empty: 1.345 σ (Huber) or 2.3849 σ (Cauchy),
  /// σ given or else 1.4826 · MAD of the residuals of a first, non-robust fit.
  std::optional<double> loss_scale;
  /// Output gain γ the model is written with. The data determine only the product γ b (and a):
  /// b is written as (identified γ b) / γ, so every γ gives the same input–output behaviour.
  double gain = 1.0;
  bool physical = false;  ///< the input is a force/moment: report m = 1/b, d = a/b
};

struct ParameterSpec {
  std::string name;
  std::string unit;
  std::string meaning;
  double initial = 0.0;
  bool fixed = false;
  std::optional<double> lower_bound;
};

/// A robust loss in whitened units, for residual functors that apply it per residual
/// (the log fit has all residuals in one block, where a Ceres LossFunction would act on their
/// sum): r ↦ sign(r) √ρ(r²), whose square is ρ(r²).
struct RobustLoss {
  LossKind kind = LossKind::kNone;
  double scale = 1.0;

  template <class T>
  T apply(const T& r) const {
    using std::log;
    using std::sqrt;
    if (kind == LossKind::kNone) return r;
    const T magnitude = r < T(0.0) ? -r : r;
    T robust;
    if (kind == LossKind::kHuber) {
      if (magnitude <= T(scale)) return r;
      robust = sqrt(T(2.0 * scale) * magnitude - T(scale * scale));
    } else {
      // √(c² ln(1 + r²/c²)) = |r| √(ln(1 + x)/x), x = r²/c²: use the product form near 0.
      const T x = r * r / T(scale * scale);
      if (x < T(1e-8)) return r * (T(1.0) - T(0.25) * x);
      robust = T(scale) * sqrt(log(T(1.0) + x));
    }
    return r < T(0.0) ? -robust : robust;
  }
};

/// Lower bound of every fitted decay rate a: the responses divide by a.
constexpr double kMinimumA = 1e-6;

/// The residuals and predictions of one model on its data. A model owns the data it was made
/// from (the residual blocks it adds may refer to them for the lifetime of the problem).
class FitModel {
 public:
  virtual ~FitModel() = default;
  /// Adds the residual blocks (y − ŷ) · inverse_sigma. `blocks[i]` holds parameter i.
  /// `loss` is the Ceres loss to attach per block (may be null), `robust` the same loss for
  /// functors that apply it themselves; a model uses one or the other.
  virtual void add_residuals(ceres::Problem& problem, const std::vector<double*>& blocks,
                             double inverse_sigma, ceres::LossFunction* loss,
                             const RobustLoss& robust) const = 0;
  /// ŷ at the given parameter values, one per entry of FitDefinition::measured.
  virtual std::vector<double> predict(const std::vector<double>& values) const = 0;
};

/// A least-squares problem for the engine. Copies share the (immutable) model.
struct FitDefinition {
  std::string source;  ///< the data file, for error messages
  std::vector<ParameterSpec> parameters;
  std::vector<double> measured;  ///< y, one per residual, in time order
  std::vector<double> times;
  std::shared_ptr<const FitModel> model;
};

/// The number of parameters not held fixed.
int free_parameter_count(const std::vector<ParameterSpec>& parameters);

/// "too few points: N WHAT for p fitted parameters (need at least p + 1)", or empty if
/// N ≥ p + 1 (every fit needs a residual degree of freedom to estimate σ).
std::string too_few_points(std::size_t n, const std::string& what,
                           const std::vector<ParameterSpec>& parameters);

/// A starting point search: each model proposes trial parameter vectors (a grid over its
/// nonlinear parameters, the linear ones by least squares) and keeps the cheapest finite one.
class StartSearch {
 public:
  explicit StartSearch(std::vector<double> fallback) : best_(std::move(fallback)) {}
  void offer(const std::vector<double>& trial, double cost);
  const std::vector<double>& best() const { return best_; }

 private:
  double best_cost_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_;
};

/// The parameters' fixed flags and initial values, in the order of `parameters`
/// (char, not vector<bool>: GCC 12 warns of a null dereference in its bit iterator).
std::vector<char> fixed_flags(const std::vector<ParameterSpec>& parameters);
std::vector<double> initial_values(const std::vector<ParameterSpec>& parameters);

/// Takes `guess` as the initial values, with a raised to at least 2 kMinimumA (inside its bound).
void set_initial_guess(FitDefinition& definition, const std::vector<double>& guess,
                       std::size_t a_index);

/// The least-squares solution of design.leftCols(columns) x = target (column-pivoting QR);
/// empty for no columns.
Eigen::VectorXd linear_least_squares(const Eigen::MatrixXd& design, const Eigen::VectorXd& target,
                                     int columns);

/// Solves and fills the statistical part of the report (parameters, covariance, n, p, SSR,
/// MSE, AIC, BIC, fit %, whiteness, intervals). Throws InputError if Ceres finds no usable
/// solution or the predictions at it are not finite.
FitReport solve_fit(const FitDefinition& definition, const FitOptions& options);

/// The fit % of a definition whose vehicle parameters are held fixed (validation on other data).
double validation_fit_percent(const FitDefinition& definition, const FitOptions& options);

/// Fills report.a/b/gain/physical from report.parameters["a"] and a b parameter scaled by
/// `b_factor` (b = b_factor · value of `b_name`; the caller folds 1/options.gain into it).
void set_model_estimates(FitReport& report, const std::string& b_name, double b_factor,
                         const FitOptions& options, const std::string& b_unit);

/// Warns (report.warnings) when the fitted b is negative: the response runs against the input,
/// which the documented sign of a command (a positive throttle drives forward, a positive
/// rudder turns clockwise) or the given input level contradicts. Call after
/// set_model_estimates, with report.mode and report.input_level set.
void warn_if_gain_negative(FitReport& report);

}  // namespace jaia_aie::identify
