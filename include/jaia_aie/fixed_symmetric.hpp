#pragma once
// Fixed-size symmetric matrices (the navigation filter's covariances): symmetrisation, and
// A = L D Lᵀ written out with compile-time loop bounds. Eigen's LLT runs its unblocked algorithm
// over run-time-sized blocks and costs about twice as much at N = 10 (Google Benchmark: 211 ns
// against 103 ns), and the filter checks its covariance after every update. No pivoting, which
// a symmetric positive definite matrix does not need: a pivot that is not positive (or not
// finite) means A is not positive definite, and the factorisation stops there.
#include <Eigen/Core>
#include <cmath>

namespace jaia_aie::detail {

template <class Scalar, int N>
struct FixedLdlt {
  /// Strictly below the diagonal: the unit lower factor L; on the diagonal: D. Above it: the
  /// trailing Schur complements (never read).
  Eigen::Matrix<Scalar, N, N> factor;
  Eigen::Matrix<Scalar, N, 1> inverse_pivots;  ///< 1 / D
  bool positive_definite = false;
};

/// Step K of the factorisation: the Schur complement of pivot K over the whole trailing block
/// (both triangles: a fixed-length, vectorisable column update), then column K scaled to L's.
template <class Scalar, int N, int K>
bool ldlt_steps(Eigen::Matrix<Scalar, N, N>& A, Eigen::Matrix<Scalar, N, 1>& inverse) noexcept {
  if constexpr (K == N) {
    return true;
  } else {
    const Scalar d = A(K, K);
    if (!(d > Scalar(0)) || !(d < Eigen::NumTraits<Scalar>::infinity())) return false;
    const Scalar inv = Scalar(1) / d;
    inverse(K) = inv;
    for (int j = K + 1; j < N; ++j) {
      const Scalar l = A(j, K) * inv;
      for (int i = K + 1; i < N; ++i) A(i, j) -= A(i, K) * l;
    }
    for (int i = K + 1; i < N; ++i) A(i, K) *= inv;
    return ldlt_steps<Scalar, N, K + 1>(A, inverse);
  }
}

/// Factorises symmetric A (both triangles are read: pass a symmetrised matrix).
template <class Scalar, int N>
FixedLdlt<Scalar, N> fixed_ldlt(const Eigen::Matrix<Scalar, N, N>& A) noexcept {
  FixedLdlt<Scalar, N> f;
  f.factor = A;
  f.inverse_pivots.setZero();
  f.positive_definite = ldlt_steps<Scalar, N, 0>(f.factor, f.inverse_pivots);
  return f;
}

/// Whether symmetric A is positive definite (numerically: every pivot of L D Lᵀ > 0). NaN fails.
template <class Scalar, int N>
bool positive_definite(const Eigen::Matrix<Scalar, N, N>& A) noexcept {
  Eigen::Matrix<Scalar, N, N> work = A;
  Eigen::Matrix<Scalar, N, 1> inverse;
  return ldlt_steps<Scalar, N, 0>(work, inverse);
}

/// (A⁻¹ B)ᵀ from Bᵀ, for a factorised A (positive_definite) and B with C columns, by forward
/// substitution, the pivots, then back substitution on Bᵀ's contiguous columns: column i of the
/// result is row i of A⁻¹ B. A = S and Bᵀ = P Hᵀ give the Kalman gain P Hᵀ S⁻¹; A = P_k+1|k and
/// Bᵀ = P_k|k Φᵀ the smoother's gain.
template <class Scalar, int N, int C>
Eigen::Matrix<Scalar, C, N> ldlt_solve_from_transposed(const FixedLdlt<Scalar, N>& f,
                                                       Eigen::Matrix<Scalar, C, N> X) noexcept {
  const Eigen::Matrix<Scalar, N, N>& L = f.factor;
  for (int k = 0; k < N; ++k)  // L Y = B
    for (int i = k + 1; i < N; ++i) X.col(i) -= L(i, k) * X.col(k);
  for (int k = 0; k < N; ++k) X.col(k) *= f.inverse_pivots(k);  // D Z = Y
  for (int k = N - 1; k >= 0; --k)                              // Lᵀ X = Z
    for (int i = 0; i < k; ++i) X.col(i) -= L(k, i) * X.col(k);
  return X;
}

/// (A⁻¹ B)ᵀ (ldlt_solve_from_transposed with Bᵀ formed here).
template <class Scalar, int N, int C>
Eigen::Matrix<Scalar, C, N> ldlt_solve_transposed(const FixedLdlt<Scalar, N>& f,
                                                  const Eigen::Matrix<Scalar, N, C>& B) noexcept {
  return ldlt_solve_from_transposed<Scalar, N, C>(f, B.transpose());
}

/// B ← D^−½ L⁻¹ B for a factorised A = L D Lᵀ (positive_definite), by forward substitution
/// over B's rows, then each row scaled: a measurement's rows decorrelated to unit variance
/// (A = S: the whitened Jacobian and innovation).
template <class Scalar, int N, int C>
void ldlt_whiten(const FixedLdlt<Scalar, N>& f, Eigen::Matrix<Scalar, N, C>& B) noexcept {
  using std::sqrt;
  for (int r = 0; r < N; ++r)
    for (int k = 0; k < r; ++k) B.row(r) -= f.factor(r, k) * B.row(k);
  for (int r = 0; r < N; ++r) B.row(r) *= sqrt(f.inverse_pivots(r));
}

/// bᵀ A⁻¹ b = Σ y_k² / D_k with L y = b, for a factorised A (positive_definite).
template <class Scalar, int N>
Scalar ldlt_quadratic_form(const FixedLdlt<Scalar, N>& f,
                           const Eigen::Matrix<Scalar, N, 1>& b) noexcept {
  Eigen::Matrix<Scalar, N, 1> y = b;
  for (int k = 0; k < N; ++k)
    for (int i = k + 1; i < N; ++i) y(i) -= f.factor(i, k) * y(k);
  Scalar sum(0);
  for (int k = 0; k < N; ++k) sum += y(k) * y(k) * f.inverse_pivots(k);
  return sum;
}

/// Replaces each off-diagonal pair of P by its mean and returns Σ |P_ij − P_ji| over the
/// whole matrix (each pair twice) as it was: one pass over the pairs, where
/// (P − Pᵀ).cwiseAbs().sum() and (P + Pᵀ) / 2 read the transpose with strides twice.
template <class Scalar, int N>
Scalar symmetrise(Eigen::Matrix<Scalar, N, N>& P) noexcept {
  using std::abs;
  Scalar asymmetry(0);
  for (int j = 0; j < N; ++j)
    for (int i = j + 1; i < N; ++i) {
      asymmetry += abs(P(i, j) - P(j, i));
      P(i, j) = P(j, i) = (P(i, j) + P(j, i)) * Scalar(0.5);
    }
  return Scalar(2) * asymmetry;
}

}  // namespace jaia_aie::detail
