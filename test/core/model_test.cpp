// Discretisation of the increment model (docs/algorithm.md §1, §6) against an independent
// matrix exponential, the aT → 0 limits and the paper's printed (and corrected) entries.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "jaia_aie/model.hpp"
#include "matrix_testing.hpp"
#include "test_signals.hpp"

namespace {

using jaia_aie::IncrementModel;
using jaia_aie::testing::MatricesNear;
using jaia_aie::testing::ScalarsNear;
using Matrix3L = Eigen::Matrix<long double, 3, 3>;

/// exp(M) by scaling and squaring of a 30-term Taylor series, in long double: with
/// ‖M/2^s‖ ≤ 1/2 the truncation error is below 2^-30/30! and each squaring adds ~1 ulp, so the
/// result is accurate to ~1e-17 relative for the small matrices used here.
Matrix3L expm(const Matrix3L& M) {
  const long double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  while (std::ldexp(norm, -s) > 0.5L) ++s;
  const Matrix3L X = M / std::ldexp(1.0L, s);
  Matrix3L term = Matrix3L::Identity(), sum = Matrix3L::Identity();
  for (int n = 1; n <= 30; ++n) {
    term = (term * X / static_cast<long double>(n)).eval();
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = (sum * sum).eval();
  return sum;
}

struct Discrete {
  Matrix3L A;
  Eigen::Matrix<long double, 3, 1> B;
  Eigen::Matrix<long double, 1, 3> C;
};

/// The augmented discrete model from the Van Loan block exponential of the continuous
/// [p, v] system with the input as a constant third state:
/// exp([[0, 1, 0], [0, -a, b], [0, 0, 0]] T) = [[A2, B2], [0, 1]]. The augmented state's
/// p_prev row is a shift (p_prev_{k+1} = p_k), so A = [[A2, 0], [1 0 0]], B = [B2; 0].
Discrete reference_discretisation(long double a, long double b, long double gain, long double T) {
  Matrix3L M;
  M << 0.0L, 1.0L, 0.0L,  //
      0.0L, -a, b,        //
      0.0L, 0.0L, 0.0L;
  const Matrix3L E = expm(M * T);
  Discrete d;
  d.A << E(0, 0), E(0, 1), 0.0L,  //
      E(1, 0), E(1, 1), 0.0L,     //
      1.0L, 0.0L, 0.0L;
  d.B << E(0, 2), E(1, 2), 0.0L;
  d.C << gain, 0.0L, -gain;
  return d;
}

/// The same for the double parameters of a model under test (double → long double is exact).
Discrete reference_discretisation(double a, double b, double gain, double T) {
  return reference_discretisation(static_cast<long double>(a), static_cast<long double>(b),
                                  static_cast<long double>(gain), static_cast<long double>(T));
}

// Random a, b, T (fixed seed). Tolerance 1e-14 relative per entry (≈ 45 ulp): e and g come
// from exp/expm1 (≤ 2 ulp), and the first entry of B, (aT + expm1(-aT))/(aT)² · T², loses at
// most log2(2/x) ≈ 4 bits to cancellation at the switch point x = aT = 0.1 of its Taylor branch
// (≈ 20 ulp); the long double reference is accurate to ~1e-17.
TEST(ModelDiscretisation, MatchesMatrixExponentialForRandomParameters) {
  jaia_aie::testing::Random random(20261214);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const double a = std::exp(random.uniform(std::log(1e-3), std::log(20.0)));
    const double b = random.uniform(0.05, 5.0) * (random.uniform() < 0.5 ? -1.0 : 1.0);
    const double T = std::exp(random.uniform(std::log(1e-3), std::log(5.0)));
    const double gain = random.uniform(0.1, 3.0);
    const IncrementModel<double> model(a, b, gain, T);
    const Discrete ref = reference_discretisation(a, b, gain, T);
    SCOPED_TRACE(::testing::Message() << "a = " << a << ", b = " << b << ", T = " << T);
    EXPECT_TRUE(MatricesNear(model.A(), ref.A.cast<double>(), 1e-14));
    EXPECT_TRUE(MatricesNear(model.B(), ref.B.cast<double>(), 1e-14));
    EXPECT_TRUE(MatricesNear(model.C(), ref.C.cast<double>(), 0.0));
    for (int i = 0; i < 2; ++i) {
      const auto model_b = static_cast<long double>(model.B()(i));
      const auto model_a = static_cast<long double>(model.A()(i, 1));
      worst = std::max(worst, static_cast<double>(std::fabs((model_b - ref.B(i)) / ref.B(i))));
      worst =
          std::max(worst, static_cast<double>(std::fabs((model_a - ref.A(i, 1)) / ref.A(i, 1))));
    }
    EXPECT_TRUE(ScalarsNear(model.decay(), ref.A(1, 1), 1e-14));
    EXPECT_TRUE(ScalarsNear(model.lag(), ref.A(0, 1), 1e-14));
  }
  std::cout << "[ measured ] worst relative error of A, B entries: " << worst << "\n";
}

// aT → 0: the closed forms (1 - e)/a and (T - g)/a cancel catastrophically; the model must
// follow the limits g → T, (T - g)/a → T²/2. Same 1e-14 relative tolerance as above (the
// reference exponential has no cancellation), including a = 0 exactly.
TEST(ModelDiscretisation, SmallDragLimit) {
  const double T = 0.546, b = 1.3, gain = 1.4162;
  for (double x :
       {1e-1, 3e-2, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 0.0}) {
    const double a = x / T;
    SCOPED_TRACE(::testing::Message() << "aT = " << x);
    const IncrementModel<double> model(a, b, gain, T);
    const Discrete ref = reference_discretisation(a, b, gain, T);
    EXPECT_TRUE(MatricesNear(model.A(), ref.A.cast<double>(), 1e-14));
    EXPECT_TRUE(MatricesNear(model.B(), ref.B.cast<double>(), 1e-14));
    EXPECT_TRUE(model.A().allFinite() && model.B().allFinite());
  }
  // a = 0 exactly: a pure double integrator, g = T, B = b [T²/2, T, 0] (exact to 1 ulp).
  const IncrementModel<double> model(0.0, b, gain, T);
  EXPECT_TRUE(ScalarsNear(model.lag(), T, 4e-16));
  EXPECT_EQ(model.decay(), 1.0);
  EXPECT_TRUE(ScalarsNear(model.B()(0), b * T * T / 2.0, 4e-16));
  EXPECT_TRUE(ScalarsNear(model.B()(1), b * T, 4e-16));
  EXPECT_EQ(model.B()(2), 0.0);
}

// The paper's printed discrete surge model (eqs. 3, 5 with the §6 correction of B0):
// A01 = 1.50625 (1 - e^{-0.66397 T}), A11 = e^{-0.66397 T},
// B0 = 1.50625 T - 2.26879 (1 - e^{-aT}), B1 = A01. The printed coefficient 1.50625 is
// 1/0.66390, not 1/0.66397 = 1.506092, so the printed formulas agree with the exact ZOH only
// to 1.1e-4 relative (A01, B1) and, through the cancellation in B0,
// |∂B0/∂c| · 1.6e-4 = 0.37 · 1.6e-4 = 6e-5 absolute at T = 0.546 s: tolerances 2e-4 relative
// and 1e-4 absolute.
// The long double instantiation must be accurate to long double precision (the template is
// documented for long double filters): tolerance 64 ulp of long double (7e-18) per entry, for
// random parameters and across the aT → 0 branch switches. The reference is the same long
// double Taylor exponential (accurate to a few ulp for these well-scaled 3×3 matrices).
TEST(ModelDiscretisation, LongDoubleIsLongDoubleAccurate) {
  const long double tol = 64.0L * std::numeric_limits<long double>::epsilon();
  jaia_aie::testing::Random random(20261215);
  long double worst = 0.0L;
  long double worst_x = 0.0L;
  for (int trial = 0; trial < 200; ++trial) {
    const long double T = 0.546L;
    const long double x =
        trial < 100
            ? static_cast<long double>(std::exp(random.uniform(std::log(1e-12), std::log(0.3))))
            : static_cast<long double>(random.uniform(0.05, 3.0));
    const long double a = x / T, b = 1.0L, gain = 1.0L;
    const IncrementModel<long double> model(a, b, gain, T);
    const Discrete ref = reference_discretisation(a, b, gain, T);
    for (int i = 0; i < 2; ++i) {
      const long double eb = std::fabs((model.B()(i) - ref.B(i)) / ref.B(i));
      const long double ea = std::fabs((model.A()(i, 1) - ref.A(i, 1)) / ref.A(i, 1));
      if (std::max(ea, eb) > worst) {
        worst = std::max(ea, eb);
        worst_x = x;
      }
    }
  }
  std::cout << "[ measured ] long double worst relative error " << static_cast<double>(worst)
            << " at aT = " << static_cast<double>(worst_x) << " (tolerance "
            << static_cast<double>(tol) << ")\n";
  EXPECT_LE(worst, tol) << "at aT = " << static_cast<double>(worst_x);
}

TEST(ModelPaperEntries, Surge) {
  for (double T : {0.1, 0.546, 1.0, 2.0}) {
    SCOPED_TRACE(::testing::Message() << "T = " << T);
    const auto model = IncrementModel<double>::surge_paper(T);
    const double one_minus_e = 1.0 - std::exp(-0.66397 * T);
    EXPECT_TRUE(ScalarsNear(model.A()(0, 1), 1.50625 * one_minus_e, 2e-4));
    EXPECT_TRUE(ScalarsNear(model.A()(1, 1), std::exp(-0.66397 * T), 1e-15));
    EXPECT_TRUE(ScalarsNear(model.B()(1), 1.50625 * one_minus_e, 2e-4));
    EXPECT_TRUE(ScalarsNear(model.B()(0), 1.50625 * T - 2.26879 * one_minus_e, 0.0, 1e-4));
    EXPECT_TRUE(ScalarsNear(model.gain(), 1.4162, 0.0));
  }
  const auto model = IncrementModel<double>::surge_paper();
  EXPECT_EQ(model.step_s(), 0.546);
  // §6: B0 = 0.1326 at T = 0.546 s (to the printed 4 decimals), not the printed 2.40.
  EXPECT_NEAR(model.B()(0), 0.1326, 0.5e-4);
  EXPECT_GT(std::fabs(model.B()(0) - (1.50625 * 0.546 + 2.26879 * std::exp(-0.66397 * 0.546))),
            2.0);
  EXPECT_TRUE(MatricesNear(model.C(), Eigen::RowVector3d(1.4162, 0.0, -1.4162), 0.0));
}

// Heading (0.5487 = 1/1.82249 to 4 digits, 0.301072 = 0.5487²): 1e-4 relative on A01, B1
// (half a unit in the 4th printed digit is 9e-5 relative); on B0 the 4e-7 relative rounding of
// 0.5487 is amplified by the cancellation (|∂B0/∂c| ≤ T), so 1e-5 absolute.
TEST(ModelPaperEntries, Heading) {
  for (double T : {0.1, 0.546, 1.0, 2.0}) {
    SCOPED_TRACE(::testing::Message() << "T = " << T);
    const auto model = IncrementModel<double>::heading_paper(T);
    const double one_minus_e = 1.0 - std::exp(-1.82249 * T);
    EXPECT_TRUE(ScalarsNear(model.A()(0, 1), 0.5487 * one_minus_e, 1e-4));
    EXPECT_TRUE(ScalarsNear(model.A()(1, 1), std::exp(-1.82249 * T), 1e-15));
    EXPECT_TRUE(ScalarsNear(model.B()(1), 0.5487 * one_minus_e, 1e-4));
    EXPECT_TRUE(ScalarsNear(model.B()(0), 0.5487 * T - 0.301072 * one_minus_e, 0.0, 1e-5));
    EXPECT_TRUE(ScalarsNear(model.gain(), 0.200474, 0.0));
  }
}

TEST(ModelConstruction, FromInertiaDragAndDcGain) {
  const double m = 0.469, d = 0.311, T = 0.546;
  const auto model = IncrementModel<double>::from_inertia_drag(m, d, 1.4162, T);
  const IncrementModel<double> direct(d / m, 1.0 / m, 1.4162, T);
  EXPECT_TRUE(MatricesNear(model.A(), direct.A(), 0.0));
  EXPECT_TRUE(MatricesNear(model.B(), direct.B(), 0.0));
  EXPECT_TRUE(ScalarsNear(model.a(), d / m, 0.0));
  EXPECT_TRUE(ScalarsNear(model.b(), 1.0 / m, 0.0));
  // dc gain: y/u in steady state = C (I - A)⁺ B on the velocity: v = b u / a, y = γ T v.
  EXPECT_TRUE(ScalarsNear(model.dc_gain(), 1.4162 * (1.0 / m) * T / (d / m), 1e-15));
  // Steady state of the simulated model agrees with dc_gain (geometric convergence, e^{-aT}
  // per step: 200 steps leave 1e-29).
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 200; ++k) x = model.A() * x + model.B() * 1.0;
  EXPECT_TRUE(ScalarsNear(model.C() * x, model.dc_gain(), 1e-12));
}

TEST(ModelConstruction, RejectsInvalidParameters) {
  const double nan = std::nan("");
  EXPECT_THROW(IncrementModel<double>(-0.1, 1.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(nan, 1.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(0.5, 0.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(0.5, 1.0, 0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(0.5, 1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(0.5, 1.0, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>(0.5, 1.0, 1.0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>::from_inertia_drag(0.0, 1.0, 1.0, 0.5),
               std::invalid_argument);
  EXPECT_THROW(IncrementModel<double>::from_inertia_drag(1.0, -1.0, 1.0, 0.5),
               std::invalid_argument);
  EXPECT_NO_THROW(IncrementModel<double>(0.0, 1.0, 1.0, 0.5));
}

// Structure of the augmented model: C v = 0 and A v = v for v = [1, 0, 1] (§1 note), and the
// output of the augmented model is the increment γ (p_{k+1} - p_k).
TEST(ModelStructure, UnobservableShiftAndIncrementOutput) {
  const auto model = IncrementModel<double>::surge_paper();
  const Eigen::Vector3d v(1.0, 0.0, 1.0);
  EXPECT_TRUE(MatricesNear(model.A() * v, v, 0.0));
  EXPECT_EQ(model.C() * v, 0.0);
  const Eigen::Vector3d x(2.0, 0.7, 1.5);
  const Eigen::Vector3d next = model.A() * x + model.B() * 0.3;
  EXPECT_TRUE(ScalarsNear(model.C() * next, 1.4162 * (next(0) - x(0)), 1e-15));
}

}  // namespace
