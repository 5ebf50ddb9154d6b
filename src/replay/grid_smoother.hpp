#pragma once
// The RTS smoother of the navigation filter, read out on the grid only, with one spilled entry
// per grid step instead of one per filter time (a replay has several samples per step).
//
// Between filter times j and j+1 the RTS recursion (jaia_aie/rts_smoother.hpp) is, with
// δ_j = x_j|n − x_j|j, Δ_j = P_j|n − P_j|j and C_j = P_j|j Φ_j+1ᵀ P_j+1|j⁻¹:
//
//     δ_j = C_j (δ_j+1 + ν_j+1),   Δ_j = C_j (Δ_j+1 + D_j+1) C_jᵀ,
//
// ν_j+1 = x_j+1|j+1 − x_j+1|j (heading wrapped) and D_j+1 = P_j+1|j+1 − P_j+1|j, the update's
// corrections. Both are affine in the later term, so over the filter times from grid step k to
// grid step k+1 they compose, in the forward pass, to δ_k = h + L δ_k+1 and
// Δ_k = H + L Δ_k+1 Lᵀ (L the product of the gains). The backward pass then needs only
// (x_k|k, P_k|k, L, h, H) per grid step. Same mathematics as rts_step, different rounding: a
// test holds it to rts_smooth within 1e-9.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/fixed_symmetric.hpp"
#include "jaia_aie/navigation_model.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "jaia_aie/status.hpp"
#include "replay/spill_array.hpp"

namespace jaia_aie {

template <int N>
class GridSmoother {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Record = NavigationRecord<double, N>;

  explicit GridSmoother(std::size_t chunk = 1024) : intervals_(chunk) {}

  /// The forward pass's record at each filter time, in time order (after the updates at that
  /// time); k: the grid step at that time, or -1. Records before the first grid step are not
  /// needed and are dropped.
  void add(const Record& r, std::int64_t k) {
    ++records_;
    if (open_) {
      // The gain from the previous filter time to this one: Cᵀ = P_j+1|j⁻¹ Φ P_j|j.
      const detail::FixedLdlt<double, N> predicted =
          detail::fixed_ldlt<double, N>(r.predicted_cov());
      Matrix gain = Matrix::Zero();  // not positive definite: the smoothed is the filtered
      if (predicted.positive_definite) {
        gain = detail::ldlt_solve_from_transposed<double, N, N>(
            predicted, detail::covariance_times_transition_transposed<double, N>(
                           r.transition_matrix(), previous_filtered_cov_));
      } else {
        status_.set(kCovarianceNotPositiveDefinite);
      }
      Vector correction = r.filtered_state() - r.predicted_state();
      correction(kNavHeading) = wrap_pi(correction(kNavHeading));
      if (wide(r, correction)) {
        // rts_step wraps δ_j+1 + ν_j+1 to (−π, π]; where that sum could leave it, the step
        // stays on its own, wrapped in the backward pass (same numbers as rts_step).
        const Matrix change = r.filtered_cov() - r.predicted_cov();
        push();
        Entry step{};
        step.k = -1;
        step.wrap = true;
        Eigen::Map<Matrix>(step.L) = gain;
        Eigen::Map<Vector>(step.h) = correction;
        Eigen::Map<Matrix>(step.H) = change;
        intervals_.push_back(step);
        start(r, k);
      } else {
        // Lazy (coefficient-based) products: Eigen's general kernel costs more at N = 10.
        L_ = L_.lazyProduct(gain).eval();
        h_.noalias() += L_.lazyProduct(correction);
        add_change(r);
        if (k >= 0) {
          push();
          start(r, k);
        }
      }
    } else if (k >= 0) {
      start(r, k);
    }
    if (open_) previous_filtered_cov_ = r.filtered_cov();
  }

  /// After the last record: the backward pass, calling out(k, x_k|n, P_k|n, status) for every
  /// grid step, from the last to the first.
  template <class Out>
  void smooth(Out&& out) {
    if (open_) push();  // after the last record δ = 0 and Δ = 0 (smoothed = filtered)
    open_ = false;
    Vector delta = Vector::Zero();
    Matrix Delta = Matrix::Zero();
    for (std::int64_t i = intervals_.size(); i-- > 0;) {
      const Entry e = intervals_[i];
      const Eigen::Map<const Matrix> L(e.L), H(e.H), P(e.P);
      if (e.wrap) {  // one step: δ_j = C wrap(δ_j+1 + ν_j+1), Δ_j = C (Δ_j+1 + D_j+1) Cᵀ
        Vector difference = delta + Eigen::Map<const Vector>(e.h);
        difference(kNavHeading) = wrap_pi(difference(kNavHeading));
        delta = L.lazyProduct(difference);
        Delta = Matrix(L.lazyProduct(Delta + H)).lazyProduct(L.transpose());
      } else {
        delta = (Eigen::Map<const Vector>(e.h) + L.lazyProduct(delta)).eval();  // reads delta
        Delta = H + Matrix(L.lazyProduct(Delta)).lazyProduct(L.transpose());
      }
      if (e.k < 0) continue;
      Vector x = Eigen::Map<const Vector>(e.x) + delta;
      x(kNavHeading) = wrap_pi(x(kNavHeading));
      Matrix covariance = P + Delta;
      detail::symmetrise(covariance);
      Status status;
      if (!x.allFinite()) status.set(kNonFiniteState);
      if (!detail::positive_definite(covariance)) status.set(kCovarianceNotPositiveDefinite);
      status_.bits |= status.bits;
      out(e.k, x, covariance, status);
    }
  }

  std::int64_t records() const { return records_; }
  /// Every status bit the gains and the smoothed covariances raised.
  Status status() const { return status_; }

 private:
  struct Entry {
    std::int64_t k;  ///< the grid step at the entry's first record; -1: none (a wrapped step)
    bool wrap;       ///< one step, wrapped (L = C, h = ν, H = D), else a composite
    double x[N], P[N * N], L[N * N], h[N], H[N * N];
  };
  /// Heading angles of more than π/8 in the update's correction or the predicted 1σ: the
  /// smoothed difference could then approach ±π.
  static bool wide(const Record& r, const Vector& correction) {
    const double limit = kPi<double> / 8.0;
    using std::fabs;
    return fabs(correction(kNavHeading)) > limit ||
           r.predicted_cov()(kNavHeading, kNavHeading) > limit * limit;
  }
  /// H += L D Lᵀ for the record's update change D: −Σ (L w)(L w)ᵀ over its factor's columns
  /// (rank 1–6: ~200 products a column against 2,000 for the dense form).
  void add_change(const Record& r) {
    if (r.change_rank < 0) {
      const Matrix change = r.filtered_cov() - r.predicted_cov();
      H_.noalias() += Matrix(L_.lazyProduct(change)).lazyProduct(L_.transpose());
      return;
    }
    for (int c = 0; c < r.change_rank; ++c) {
      const Vector t = L_.lazyProduct(r.change_column(c));
      H_.noalias() -= t * t.transpose();
    }
  }
  void start(const Record& r, std::int64_t k) {
    open_ = true;
    entry_.k = k;
    entry_.wrap = false;
    Eigen::Map<Vector>(entry_.x) = r.filtered_state();
    Eigen::Map<Matrix>(entry_.P) = r.filtered_cov();
    L_.setIdentity();
    h_.setZero();
    H_.setZero();
  }
  void push() {
    Eigen::Map<Matrix>(entry_.L) = L_;
    Eigen::Map<Vector>(entry_.h) = h_;
    Eigen::Map<Matrix>(entry_.H) = H_;
    intervals_.push_back(entry_);
  }

  SpillArray<Entry> intervals_;
  Entry entry_{};
  bool open_ = false;
  Matrix L_ = Matrix::Identity(), H_ = Matrix::Zero(), previous_filtered_cov_ = Matrix::Zero();
  Vector h_ = Vector::Zero();
  std::int64_t records_ = 0;
  Status status_;
};

}  // namespace jaia_aie
