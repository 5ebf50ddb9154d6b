// Two structural properties of §4, checked against references that share no code with the
// recursion: (1) with λ = 1 the RLS coefficients θ_{k+1} are the minimiser of the batch
// retrospective cost; (2) the Markov parameters are the impulse response of the time-varying
// closed-loop error system e_{j+1} = Ā_j e_j, Ā_j = A (I + K_j C).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "matrix_testing.hpp"
#include "test_signals.hpp"

namespace {

using jaia_aie::AieSettings;
using jaia_aie::IncrementModel;
using jaia_aie::NoiseSettings;
using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VectorL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

AieSettings<double> make_settings(int ne, int nf, double Rz, double Rd,
                                  const Eigen::MatrixXd& Rtheta) {
  AieSettings<double> s;
  s.ne = ne;
  s.nf = nf;
  s.Rz = Rz;
  s.Rd = Rd;
  s.Rtheta = Rtheta;
  s.lambda = 1.0;
  return s;
}

struct RlsRow {
  Eigen::RowVectorXd filtered_regressor, regressor;
  double filtered_input, innovation;
};

// The batch problem min θᵀRθθ + Σ_{i≤k, measured} [Rz (z_i - ûf_i + Φf_i θ)² + Rd (Φ_i θ)²] as
// the stacked weighted least-squares system M θ ≈ r, with rows chol(Rθ) (r = 0),
// √Rz Φf_i (r = -√Rz (z_i - ûf_i)) and √Rd Φ_i (r = 0); solved by column-pivoted Householder QR
// in long double.
struct BatchSolution {
  VectorL theta;
  long double condition;  // 2-norm condition number of M
  long double backward_residual;  // ‖Nθ_rls - b‖ / (‖N‖ ‖θ_rls‖ + ‖b‖), N = MᵀM, b = Mᵀr
};

BatchSolution solve_batch(const std::vector<RlsRow>& rows, const AieSettings<double>& s,
                          const Eigen::VectorXd& theta_rls) {
  const int l = 2 * s.ne + 1;
  const Eigen::Index m = l + 2 * static_cast<Eigen::Index>(rows.size());
  MatrixL M = MatrixL::Zero(m, l);
  VectorL r = VectorL::Zero(m);
  const MatrixL Rtheta = s.Rtheta.cast<long double>();
  M.topRows(l) = Rtheta.llt().matrixU();
  const long double sqrt_rz = std::sqrt(static_cast<long double>(s.Rz));
  const long double sqrt_rd = std::sqrt(static_cast<long double>(s.Rd));
  Eigen::Index row = l;
  for (const RlsRow& x : rows) {
    M.row(row) = sqrt_rz * x.filtered_regressor.cast<long double>();
    r(row) = -sqrt_rz *
             (static_cast<long double>(x.innovation) - static_cast<long double>(x.filtered_input));
    ++row;
    M.row(row) = sqrt_rd * x.regressor.cast<long double>();
    ++row;
  }
  BatchSolution solution;
  solution.theta = M.colPivHouseholderQr().solve(r);
  const Eigen::JacobiSVD<MatrixL> svd(M);
  solution.condition = svd.singularValues()(0) / svd.singularValues()(l - 1);
  const MatrixL N = M.transpose() * M;
  const VectorL b = M.transpose() * r;
  const VectorL t = theta_rls.cast<long double>();
  solution.backward_residual = (N * t - b).norm() / (N.operatorNorm() * t.norm() + b.norm());
  return solution;
}

// Tolerances. Backward: the RLS is a backward-stable sequence of rank-2 updates, so θ_rls
// satisfies the normal equations to a residual of a modest multiple of k·eps; 1e-11 allows
// k = 600 steps × ~10 ulp. Forward: ‖θ_rls - θ_batch‖/‖θ_batch‖ ≤ cond(M)² · 1e-13 — the
// recursion works with P^θ = (MᵀM)⁻¹, whose condition is cond(M)²; capped at 1e-6.
void check_rls_against_batch(const char* name, const AieSettings<double>& settings,
                             const IncrementModel<double>& model, double noise_sigma,
                             std::uint64_t seed) {
  SCOPED_TRACE(name);
  jaia_aie::testing::Random random(seed);
  NoiseSettings<double> noise = jaia_aie::testing::random_noise(random);
  noise.x0.setZero();
  const long steps = 600;
  const auto run = jaia_aie::testing::simulate(model, steps, jaia_aie::testing::slow_surge_input,
                                               noise_sigma, 0.005, seed + 1, 150, 4, 40);
  jaia_aie::RuntimeAie aie(model, noise, settings);
  std::vector<RlsRow> rows;
  double worst_forward = 0.0, worst_backward = 0.0, worst_condition = 0.0;
  for (long k = 0; k < steps; ++k) {
    const double y = run.measurement[static_cast<std::size_t>(k)];
    const jaia_aie::Status status = aie.step(y);
    ASSERT_TRUE(status.ok()) << "step " << k;
    if (std::isfinite(y)) {
      rows.push_back(
          {aie.filtered_regressor(), aie.regressor(), aie.filtered_input(), aie.innovation()});
    }
    if (k == 5 || k == 50 || k == 150 || k == 300 || k == steps - 1) {
      const Eigen::VectorXd theta = aie.coefficients();
      const BatchSolution batch = solve_batch(rows, settings, theta);
      const double forward = static_cast<double>((theta.cast<long double>() - batch.theta).norm() /
                                                 batch.theta.norm());
      const double condition = static_cast<double>(batch.condition);
      const double forward_tolerance =
          std::min(1e-6, std::max(1e-12, 1e-13 * condition * condition));
      EXPECT_LE(forward, forward_tolerance)
          << "step " << k << ": cond(M) = " << condition << "\n  rls   " << theta.transpose()
          << "\n  batch " << batch.theta.cast<double>().transpose();
      EXPECT_LE(static_cast<double>(batch.backward_residual), 1e-11) << "step " << k;
      worst_forward = std::max(worst_forward, forward);
      worst_backward = std::max(worst_backward, static_cast<double>(batch.backward_residual));
      worst_condition = std::max(worst_condition, condition);
    }
  }
  EXPECT_GT(aie.coefficients().norm(), 1e-8) << "vacuous: θ stayed at zero";
  std::cout << "[ measured ] " << name << ": worst forward error " << worst_forward
            << ", backward residual " << worst_backward << " (tolerance 1e-11), max cond(M) "
            << worst_condition << "\n";
}

TEST(RlsBatch, SurgePaperPreset) {
  check_rls_against_batch(
      "surge_paper",
      make_settings(4, 8, 1.0, 50.0, Eigen::MatrixXd::Identity(9, 9) * std::pow(10.0, -0.01)),
      IncrementModel<double>::surge_paper(), 0.02, 41);
}

TEST(RlsBatch, SmallOrdersSmallRd) {
  check_rls_against_batch("ne2_nf4",
                          make_settings(2, 4, 1.0, 0.5, Eigen::MatrixXd::Identity(5, 5) * 0.1),
                          IncrementModel<double>::surge_paper(), 0.02, 42);
}

TEST(RlsBatch, DenseRthetaHeading) {
  jaia_aie::testing::Random random(43);
  const Eigen::MatrixXd Rtheta = jaia_aie::testing::random_spd(random, 7, 0.01, 1.0);
  check_rls_against_batch("heading_dense_Rtheta", make_settings(3, 4, 2.0, 0.1, Rtheta),
                          IncrementModel<double>::heading_paper(), 0.01, 44);
}

// Markov parameters as an impulse response. The Kalman gains K_j depend only on the model,
// the noise settings and which steps had a measurement (the Riccati recursion never sees y or
// u), so a KalmanFilter run on the same measurements gives the estimator's K_j. Inject a unit
// impulse through B just after step k - i, propagate e_{j+1} = Ā_j e_j for
// j = k-i+1 … k-1, read H_i = C e_k. Compared for 1 ≤ i ≤ min(k, nf) (§4 also sets H_i = 0 for
// i > k, tested in aie_test.cpp). Tolerance 1e-11 entrywise relative plus 1e-15 absolute: a
// product of ≤ 15 3×3 matrices with O(1) entries, the rank-one recursion of an implementation
// and the matrix products here each lose a few ulp per factor.
template <class Estimator>
void check_markov_impulse(const char* name, const IncrementModel<double>& model,
                          const AieSettings<double>& settings, std::uint64_t seed) {
  SCOPED_TRACE(name);
  jaia_aie::testing::Random random(seed);
  NoiseSettings<double> noise = jaia_aie::testing::random_noise(random);
  noise.x0.setZero();
  const long steps = 400;
  const auto run = jaia_aie::testing::simulate(model, steps, jaia_aie::testing::slow_surge_input,
                                               0.02, 0.005, seed + 1, 37, 3, 10);
  Estimator aie(model, noise, settings);
  jaia_aie::KalmanFilter<double> kf(model, noise);
  std::vector<Eigen::Matrix3d> closed_loop;  // Ā_j
  double worst = 0.0;
  for (long k = 0; k < steps; ++k) {
    const double y = run.measurement[static_cast<std::size_t>(k)];
    aie.step(y);
    kf.step(y, 0.0);
    ASSERT_EQ(aie.markov_parameters().size(), settings.nf);
    for (long i = 1; i <= std::min<long>(k, settings.nf); ++i) {
      Eigen::Vector3d e = model.B();
      for (long j = k - i + 1; j <= k - 1; ++j) e = closed_loop[static_cast<std::size_t>(j)] * e;
      const double expected = model.C() * e;
      const double got = aie.markov_parameters()(i - 1);
      EXPECT_TRUE(jaia_aie::testing::ScalarsNear(got, expected, 1e-11, 1e-15))
          << "step " << k << ", H_" << i;
      worst = std::max(worst, std::fabs(got - expected) / std::max(std::fabs(expected), 1e-300));
    }
    closed_loop.push_back(model.A() * (Eigen::Matrix3d::Identity() + kf.kalman_gain() * model.C()));
  }
  std::cout << "[ measured ] " << name << ": worst relative error of H_i " << worst
            << " (tolerance 1e-11)\n";
}

TEST(MarkovImpulseResponse, HeadingPaperAie) {
  AieSettings<double> s;
  s.ne = 3;
  s.nf = 4;
  s.Rz = 1.0;
  s.Rd = 0.1;
  s.Rtheta = AieSettings<double>::ThetaMatrix::Identity(7, 7) * 1e-2;
  check_markov_impulse<jaia_aie::HeadingPaperAie>("heading_paper",
                                                  IncrementModel<double>::heading_paper(), s, 51);
}

TEST(MarkovImpulseResponse, RuntimeNf16) {
  check_markov_impulse<jaia_aie::RuntimeAie>(
      "ne2_nf16", IncrementModel<double>(0.2, 1.5, 1.1, 0.546),
      make_settings(2, 16, 1.0, 1.0, Eigen::MatrixXd::Identity(5, 5)), 52);
}

}  // namespace
