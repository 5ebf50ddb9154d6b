// The fixed-size L D Lᵀ of jaia_aie/fixed_symmetric.hpp against Eigen's LLT (an independent
// factorisation) and against products that undo the solve; and its verdicts on matrices that are
// not positive definite.
#include "jaia_aie/fixed_symmetric.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "common/random.hpp"

namespace jaia_aie {
namespace {

constexpr int kN = 10;
using Matrix = Eigen::Matrix<double, kN, kN>;
using Vector = Eigen::Matrix<double, kN, 1>;

/// A random symmetric positive definite matrix with condition number up to ~10^decades: Q D Qᵀ
/// from a random orthogonal Q and log-uniform eigenvalues.
Matrix random_spd(RandomStream& random, double decades) {
  Matrix A;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) A(i, j) = random.normal();
  const Eigen::HouseholderQR<Matrix> qr(A);
  const Matrix Q = qr.householderQ();
  Vector eigenvalues;
  for (int i = 0; i < kN; ++i) eigenvalues(i) = std::pow(10.0, decades * random.uniform());
  Matrix S = Q * eigenvalues.asDiagonal() * Q.transpose();
  detail::symmetrise(S);
  return S;
}

TEST(FixedSymmetric, PivotsAreTheSquaresOfEigensCholeskyDiagonal) {
  RandomStream random(20261215, 0);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix S = random_spd(random, 6.0);
    const detail::FixedLdlt<double, kN> f = detail::fixed_ldlt<double, kN>(S);
    ASSERT_TRUE(f.positive_definite);
    const Eigen::LLT<Matrix> llt(S);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Matrix L = llt.matrixL();
    // A = L D Lᵀ = (L √D)(L √D)ᵀ: D_k = Lc_kk² and L_ik = Lc_ik / Lc_kk. Both are backward
    // stable; with condition ≤ 1e6 they agree to ~κ ε ≈ 1e-10 relative.
    for (int k = 0; k < kN; ++k) {
      EXPECT_NEAR(f.factor(k, k), L(k, k) * L(k, k), 1e-9 * L(k, k) * L(k, k));
      EXPECT_NEAR(1.0 / f.inverse_pivots(k), f.factor(k, k), 1e-15 * f.factor(k, k));
      for (int i = k + 1; i < kN; ++i)
        EXPECT_NEAR(f.factor(i, k), L(i, k) / L(k, k), 1e-8 * (1.0 + std::abs(L(i, k) / L(k, k))));
    }
  }
}

TEST(FixedSymmetric, SolveUndoesTheMatrixAndMatchesEigen) {
  RandomStream random(7, 0);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix S = random_spd(random, 4.0);
    Matrix M;
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) M(i, j) = random.normal();
    const Matrix X = detail::ldlt_solve_transposed(detail::fixed_ldlt<double, kN>(S), M);
    const Matrix reference = Eigen::LLT<Matrix>(S).solve(M).transpose();
    // Residual of S Xᵀ = M: backward stability bounds it by ~N ε ‖S‖ ‖X‖.
    const double scale = S.norm() * X.norm();
    EXPECT_LE((S * X.transpose() - M).norm(), 1e-12 * scale);
    EXPECT_LE((X - reference).norm(), 1e-9 * reference.norm());  // κ ≤ 1e4: ~κ ε
  }
  // A rectangular right-hand side (the Kalman gain's: S is M×M, P Hᵀ transposed is M×N).
  Eigen::Matrix2d S2;
  S2 << 4.0, 1.0, 1.0, 3.0;
  Eigen::Matrix<double, 2, kN> B;
  for (int j = 0; j < kN; ++j) B.col(j) << j + 1.0, 2.0 - j;
  const Eigen::Matrix<double, kN, 2> K =
      detail::ldlt_solve_transposed(detail::fixed_ldlt<double, 2>(S2), B);
  EXPECT_LE((K * S2 - B.transpose()).norm(), 1e-14 * B.norm());
}

TEST(FixedSymmetric, QuadraticFormIsTheSolvesDotProduct) {
  RandomStream random(11, 0);
  const Matrix S = random_spd(random, 3.0);
  Vector b;
  for (int i = 0; i < kN; ++i) b(i) = random.normal();
  const double reference = b.dot(Eigen::LLT<Matrix>(S).solve(b));
  EXPECT_NEAR(detail::ldlt_quadratic_form(detail::fixed_ldlt<double, kN>(S), b), reference,
              1e-11 * reference);
  Eigen::Matrix<double, 1, 1> s(4.0);
  EXPECT_EQ(detail::ldlt_quadratic_form(detail::fixed_ldlt<double, 1>(s),
                                        Eigen::Matrix<double, 1, 1>(3.0)),
            9.0 / 4.0);
}

TEST(FixedSymmetric, WhitenedRowsGiveTheInverseQuadraticForm) {
  // (D^−½ L⁻¹ B)ᵀ (D^−½ L⁻¹ B) = Bᵀ S⁻¹ B, with S⁻¹ from Eigen's LLT; condition ≤ 10³, so
  // 1e-11 of the largest entry is a few hundred ulps.
  RandomStream random(12, 0);
  const Matrix S = random_spd(random, 3.0);
  Eigen::Matrix<double, kN, 3> B;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < kN; ++i) B(i, j) = random.normal();
  const Eigen::Matrix3d reference = B.transpose() * Eigen::LLT<Matrix>(S).solve(B);
  Eigen::Matrix<double, kN, 3> W = B;
  detail::ldlt_whiten(detail::fixed_ldlt<double, kN>(S), W);
  EXPECT_LE((W.transpose() * W - reference).cwiseAbs().maxCoeff(),
            1e-11 * reference.cwiseAbs().maxCoeff());
}

TEST(FixedSymmetric, RejectsWhatIsNotPositiveDefinite) {
  RandomStream random(3, 0);
  const Matrix S = random_spd(random, 2.0);
  EXPECT_TRUE(detail::positive_definite(S));
  Matrix indefinite = S;
  indefinite(kN - 1, kN - 1) = -1.0;  // the last pivot only
  EXPECT_FALSE(detail::positive_definite(indefinite));
  Matrix singular = Matrix::Zero();
  singular.topLeftCorner<kN - 1, kN - 1>().setIdentity();
  EXPECT_FALSE(detail::positive_definite(singular));
  // Eigen's LLT accepts a NaN pivot (its test is x <= 0); this one must not.
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Matrix diagonal = S, off_diagonal = S;
    diagonal(4, 4) = bad;
    off_diagonal(7, 2) = off_diagonal(2, 7) = bad;
    EXPECT_FALSE(detail::positive_definite(diagonal)) << bad;
    EXPECT_FALSE(detail::positive_definite(off_diagonal)) << bad;
  }
  // A rank-one update that removes the last direction exactly: not positive definite.
  Vector v = Vector::Zero();
  v(0) = 1.0;
  const Matrix rank_deficient = Matrix::Identity() - v * v.transpose();
  EXPECT_FALSE(detail::positive_definite(rank_deficient));
}

TEST(FixedSymmetric, SymmetriseAveragesPairsAndMeasuresTheAsymmetry) {
  Matrix P = Matrix::Identity();
  P(3, 1) = 1.0;
  P(1, 3) = 0.5;
  P(9, 0) = -2.0;
  P(0, 9) = -1.0;
  const Matrix before = P;
  const double asymmetry = detail::symmetrise(P);
  EXPECT_EQ(asymmetry, (before - before.transpose()).cwiseAbs().sum());
  EXPECT_EQ(P, ((before + before.transpose()) * 0.5).eval());
}

}  // namespace
}  // namespace jaia_aie
