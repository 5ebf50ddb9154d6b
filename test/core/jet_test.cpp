// IncrementModel<ceres::Jet<double, 4>>: the model template serves the identifier through
// automatic differentiation. Derivatives of A and B with respect to (a, b, γ, T) must match
// central differences of the double model.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <iostream>

#include "jaia_aie/model.hpp"
#include "matrix_testing.hpp"

template class jaia_aie::IncrementModel<ceres::Jet<double, 4>>;

namespace {

using Jet = ceres::Jet<double, 4>;
using jaia_aie::IncrementModel;

// Central differences with h = 1e-5 · max(|p|, 1): truncation error h² |f'''| / 6 ≈ 1e-11 and
// rounding error eps |f| / h ≈ 2e-11 for these O(1) entries, so 1e-8 absolute plus 1e-7
// relative bounds both with margin.
void check_derivatives(double a, double b, double gain, double T) {
  SCOPED_TRACE(::testing::Message() << "a = " << a << ", T = " << T);
  const Jet ja(a, 0), jb(b, 1), jg(gain, 2), jT(T, 3);
  const auto jet_model = IncrementModel<Jet>::discretise(ja, jb, jg, jT);
  const double p[4] = {a, b, gain, T};
  double worst = 0.0;
  for (int d = 0; d < 4; ++d) {
    const double h = 1e-5 * std::max(std::fabs(p[d]), 1.0);
    // At a = 0 (the boundary of the model's domain a >= 0) use the one-sided second-order
    // difference (-3 f(0) + 4 f(h) - f(2h)) / 2h, which has the same O(h²) truncation error.
    const bool one_sided = d == 0 && a == 0.0;
    auto model_at = [&](double offset) {
      double q[4] = {a, b, gain, T};
      q[d] += offset;
      return IncrementModel<double>::discretise(q[0], q[1], q[2], q[3]);
    };
    const auto mp = model_at(h);
    const auto mm = model_at(one_sided ? 0.0 : -h);
    const auto m2 = model_at(2 * h);
    Eigen::Matrix3d dA, jet_dA;
    Eigen::Vector3d dB, jet_dB;
    Eigen::RowVector3d dC, jet_dC;
    if (one_sided) {
      dA = (-3 * mm.A() + 4 * mp.A() - m2.A()) / (2 * h);
      dB = (-3 * mm.B() + 4 * mp.B() - m2.B()) / (2 * h);
      dC = (-3 * mm.C() + 4 * mp.C() - m2.C()) / (2 * h);
    } else {
      dA = (mp.A() - mm.A()) / (2 * h);
      dB = (mp.B() - mm.B()) / (2 * h);
      dC = (mp.C() - mm.C()) / (2 * h);
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) jet_dA(i, j) = jet_model.A()(i, j).v[d];
      jet_dB(i) = jet_model.B()(i).v[d];
      jet_dC(i) = jet_model.C()(i).v[d];
    }
    EXPECT_TRUE(jaia_aie::testing::MatricesNear(jet_dA, dA, 1e-7, 1e-8)) << "d/dp" << d;
    EXPECT_TRUE(jaia_aie::testing::MatricesNear(jet_dB, dB, 1e-7, 1e-8)) << "d/dp" << d;
    EXPECT_TRUE(jaia_aie::testing::MatricesNear(jet_dC, dC, 1e-7, 1e-8)) << "d/dp" << d;
    worst =
        std::max({worst, (jet_dA - dA).cwiseAbs().maxCoeff(), (jet_dB - dB).cwiseAbs().maxCoeff()});
  }
  // Values equal the double model's to 1e-15 relative (Jet division is a * (1/b), not a / b,
  // so the last bit may differ).
  const auto model = IncrementModel<double>::discretise(a, b, gain, T);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(jaia_aie::testing::ScalarsNear(jet_model.B()(i).a, model.B()(i), 1e-15));
    for (int j = 0; j < 3; ++j)
      EXPECT_TRUE(jaia_aie::testing::ScalarsNear(jet_model.A()(i, j).a, model.A()(i, j), 1e-15));
  }
  std::cout << "[ measured ] a = " << a << ": worst |jet - central difference| " << worst
            << " (tolerance 1e-8 + 1e-7 rel)\n";
}

TEST(JetModel, DerivativesMatchCentralDifferences) {
  check_derivatives(0.66397, 1.0, 1.4162, 0.546);    // surge preset
  check_derivatives(1.82249, 1.0, 0.200474, 0.546);  // heading preset
  check_derivatives(0.05, 2.0, 0.8, 0.546);          // aT = 0.027: Taylor branch
  check_derivatives(0.0, 1.0, 1.0, 0.546);           // a = 0 exactly
  check_derivatives(3.0, 0.5, 1.0, 1.5);
}

// The validating constructor and the presets compile and run for Jets, and dc_gain carries its
// derivative: d(γ b T / a)/da = -γ b T / a².
TEST(JetModel, ValidatingConstructorAndDcGain) {
  const IncrementModel<Jet> model(Jet(0.5, 0), Jet(2.0, 1), Jet(1.5, 2), Jet(0.546, 3));
  const Jet g = model.dc_gain();
  EXPECT_NEAR(g.a, 1.5 * 2.0 * 0.546 / 0.5, 1e-14);
  EXPECT_NEAR(g.v[0], -1.5 * 2.0 * 0.546 / 0.25, 1e-13);
  EXPECT_NEAR(g.v[1], 1.5 * 0.546 / 0.5, 1e-14);
  const auto surge = IncrementModel<Jet>::surge_paper();
  EXPECT_NEAR(surge.B()(0).a, 0.1326, 0.5e-4);
}

}  // namespace
