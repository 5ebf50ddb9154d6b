#pragma once
// GoogleTest helpers for comparing matrices, vectors and scalars with a relative plus absolute
// tolerance. Every helper returns ::testing::AssertionResult, so a failure prints the worst
// entry (index, actual, expected, error, allowed error) instead of a bare "false":
//
//     EXPECT_TRUE(jaia_aie::testing::MatricesNear(kf.covariance(), dense.covariance(), 1e-9,
//                                                 1e-9 * scale));
//
// The criterion is entrywise: |actual - expected| <= atol + rtol * |expected|. Non-finite
// entries fail unless both sides are the same non-finite value.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

namespace jaia_aie::testing {

/// Machine epsilon of Scalar as a double, for scalar-dependent tolerances:
/// `tolerance<float>(64)` is 64 ulp of float at 1.
template <class Scalar>
constexpr double epsilon() {
  return static_cast<double>(std::numeric_limits<Scalar>::epsilon());
}
template <class Scalar>
constexpr double tolerance(double ulps) {
  return ulps * epsilon<Scalar>();
}

namespace detail {
template <class T>
long double as_long_double(const T& value) {
  return static_cast<long double>(value);
}
}  // namespace detail

/// Entrywise closeness of two Eigen expressions of equal size.
template <class DerivedA, class DerivedB>
::testing::AssertionResult MatricesNear(const Eigen::MatrixBase<DerivedA>& actual,
                                        const Eigen::MatrixBase<DerivedB>& expected, double rtol,
                                        double atol = 0.0) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure()
           << "size mismatch: actual " << actual.rows() << "x" << actual.cols() << ", expected "
           << expected.rows() << "x" << expected.cols();
  }
  long double worst_ratio = -1.0L;
  Eigen::Index worst_row = 0, worst_col = 0;
  long double worst_error = 0.0L, worst_allowed = 0.0L;
  bool non_finite_mismatch = false;
  for (Eigen::Index j = 0; j < actual.cols(); ++j) {
    for (Eigen::Index i = 0; i < actual.rows(); ++i) {
      const long double a = detail::as_long_double(actual(i, j));
      const long double e = detail::as_long_double(expected(i, j));
      if (!std::isfinite(a) || !std::isfinite(e)) {
        const bool same = (std::isnan(a) && std::isnan(e)) || a == e;
        if (!same && !non_finite_mismatch) {
          non_finite_mismatch = true;
          worst_row = i;
          worst_col = j;
        }
        continue;
      }
      const long double error = std::fabs(a - e);
      const long double allowed =
          static_cast<long double>(atol) + static_cast<long double>(rtol) * std::fabs(e);
      const long double ratio =
          allowed > 0.0L ? error / allowed
                         : (error > 0.0L ? std::numeric_limits<long double>::infinity() : 0.0L);
      if (!non_finite_mismatch && ratio > worst_ratio) {
        worst_ratio = ratio;
        worst_row = i;
        worst_col = j;
        worst_error = error;
        worst_allowed = allowed;
      }
    }
  }
  std::ostringstream out;
  out.precision(17);
  if (non_finite_mismatch) {
    out << "non-finite mismatch at (" << worst_row << ", " << worst_col << "): actual "
        << detail::as_long_double(actual(worst_row, worst_col)) << ", expected "
        << detail::as_long_double(expected(worst_row, worst_col));
    return ::testing::AssertionFailure() << out.str();
  }
  if (worst_ratio <= 1.0L) return ::testing::AssertionSuccess();
  out << "worst entry (" << worst_row << ", " << worst_col << "): actual "
      << detail::as_long_double(actual(worst_row, worst_col)) << ", expected "
      << detail::as_long_double(expected(worst_row, worst_col)) << ", |error| " << worst_error
      << " > allowed " << worst_allowed << " (rtol " << rtol << ", atol " << atol << ")";
  return ::testing::AssertionFailure() << out.str();
}

/// Closeness of two matrices relative to the expected matrix's largest entry, the natural
/// criterion for covariances and states whose entries span many magnitudes:
/// |actual - expected| <= rtol * max(max|expected|, floor) entrywise.
template <class DerivedA, class DerivedB>
::testing::AssertionResult MatricesNearNormwise(const Eigen::MatrixBase<DerivedA>& actual,
                                                const Eigen::MatrixBase<DerivedB>& expected,
                                                double rtol, double floor = 0.0) {
  long double scale = static_cast<long double>(floor);
  for (Eigen::Index j = 0; j < expected.cols(); ++j)
    for (Eigen::Index i = 0; i < expected.rows(); ++i) {
      const long double e = std::fabs(detail::as_long_double(expected(i, j)));
      if (std::isfinite(e) && e > scale) scale = e;
    }
  return MatricesNear(actual, expected, 0.0, rtol * static_cast<double>(scale));
}

/// Scalar version of MatricesNear.
template <class A, class B>
::testing::AssertionResult ScalarsNear(const A& actual, const B& expected, double rtol,
                                       double atol = 0.0) {
  Eigen::Matrix<long double, 1, 1> a, e;
  a(0) = detail::as_long_double(actual);
  e(0) = detail::as_long_double(expected);
  return MatricesNear(a, e, rtol, atol);
}

/// Largest entrywise error relative to max(|expected|_max, floor); used to record the
/// measured worst case of a comparison so that tests can print it next to the tolerance.
template <class DerivedA, class DerivedB>
double NormwiseRelativeError(const Eigen::MatrixBase<DerivedA>& actual,
                             const Eigen::MatrixBase<DerivedB>& expected, double floor = 0.0) {
  long double scale = static_cast<long double>(floor);
  long double error = 0.0L;
  for (Eigen::Index j = 0; j < expected.cols(); ++j)
    for (Eigen::Index i = 0; i < expected.rows(); ++i) {
      const long double e = detail::as_long_double(expected(i, j));
      const long double a = detail::as_long_double(actual(i, j));
      if (std::fabs(e) > scale) scale = std::fabs(e);
      if (std::fabs(a - e) > error) error = std::fabs(a - e);
    }
  return scale > 0.0L ? static_cast<double>(error / scale) : static_cast<double>(error);
}

/// Worst error of a quantity compared at every step of a run, relative to the largest
/// magnitude the reference took over the run (so near-zero crossings of a signal do not demand
/// relative precision they cannot have). `check(rtol)` reports the step of the worst entry.
class RunErrorTracker {
 public:
  explicit RunErrorTracker(std::string name) : name_(std::move(name)) {}

  template <class DerivedA, class DerivedB>
  void update(const Eigen::MatrixBase<DerivedA>& actual,
              const Eigen::MatrixBase<DerivedB>& expected, long step) {
    if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
      size_mismatch_ = true;
      return;
    }
    for (Eigen::Index j = 0; j < expected.cols(); ++j)
      for (Eigen::Index i = 0; i < expected.rows(); ++i) {
        const long double e = detail::as_long_double(expected(i, j));
        const long double a = detail::as_long_double(actual(i, j));
        if (!std::isfinite(a) || !std::isfinite(e)) {
          if (!(std::isnan(a) && std::isnan(e)) && a != e && non_finite_step_ < 0)
            non_finite_step_ = step;
          continue;
        }
        if (std::fabs(e) > scale_) scale_ = std::fabs(e);
        const long double error = std::fabs(a - e);
        if (error > error_) {
          error_ = error;
          step_ = step;
          row_ = i;
          col_ = j;
          actual_ = a;
          expected_ = e;
        }
      }
  }
  template <class A, class B,
            class = std::enable_if_t<std::is_arithmetic_v<A> && std::is_arithmetic_v<B>>>
  void update(A actual, B expected, long step) {
    update(Eigen::Matrix<long double, 1, 1>(static_cast<long double>(actual)),
           Eigen::Matrix<long double, 1, 1>(static_cast<long double>(expected)), step);
  }

  /// Worst error divided by max(scale, floor).
  double relative_error(double floor = 0.0) const {
    const long double scale = std::max(scale_, static_cast<long double>(floor));
    return static_cast<double>(scale > 0.0L ? error_ / scale : error_);
  }

  ::testing::AssertionResult check(double rtol, double floor = 0.0) const {
    std::ostringstream out;
    out.precision(17);
    if (size_mismatch_) return ::testing::AssertionFailure() << name_ << ": size mismatch";
    if (non_finite_step_ >= 0)
      return ::testing::AssertionFailure()
             << name_ << ": non-finite mismatch at step " << non_finite_step_;
    const double relative = relative_error(floor);
    if (relative <= rtol) return ::testing::AssertionSuccess() << name_ << ": " << relative;
    out << name_ << ": worst error " << static_cast<double>(error_) << " at step " << step_
        << " entry (" << row_ << ", " << col_ << "): actual " << actual_ << ", expected "
        << expected_ << "; relative to the run's scale "
        << static_cast<double>(std::max(scale_, static_cast<long double>(floor))) << ": "
        << relative << " > " << rtol;
    return ::testing::AssertionFailure() << out.str();
  }

  const std::string& name() const { return name_; }

 private:
  std::string name_;
  long double error_ = 0.0L, scale_ = 0.0L, actual_ = 0.0L, expected_ = 0.0L;
  long step_ = -1, non_finite_step_ = -1;
  Eigen::Index row_ = 0, col_ = 0;
  bool size_mismatch_ = false;
};

}  // namespace jaia_aie::testing
