#pragma once
// The RTS smoother of the navigation filter, read out on the grid only, with one spilled entry
// per grid step instead of one per filter time (a replay has several samples per step).
//
// Between grid steps k and k+1 (filter times s < … < e) the smoothed estimate at s follows from
// the one at e through the Gaussian of x_s given x_e and the data up to e (the data after e say
// nothing more about x_s once x_e is known):
//
//     x_s|n = m + C (x_e|n − x_e|e),   P_s|n = M + C (P_e|n − P_e|e) Cᵀ,   C = Σ P_e|e⁻¹,
//
// with m, M the mean and covariance of x_s given the data up to e, and Σ = Cov(x_s, x_e | ·).
// The forward pass carries them from (x_s|s, P_s|s, P_s|s) like a fixed-point smoother: a
// prediction maps Σ to Σ Φᵀ; an update with whitened directions V and innovations e
// (rts_smoother.hpp's Record) maps, with T = Σ V, m to m + T e, M to M − T Tᵀ and Σ to
// Σ − T Wᵀ (W = P⁻ V). So a step costs a few rank-1 products instead of a 10×10 factorisation
// and solve per filter time; the one solve, for C, comes at the grid step. In the differences
// δ = x|n − x|e, Δ = P|n − P|e the backward pass is then δ_k = h + L δ_k+1 and
// Δ_k = H + L Δ_k+1 Lᵀ with L = C, h = m − x_s|s, H = M − P_s|s: (x_s|s, P_s|s, L, h, H) per
// grid step. Same estimate as rts_step for the linearised model (the RTS gains telescope to C),
// different rounding: a test holds it to rts_smooth within 1e-9.
//
// A record whose update re-initialised a state (or needed more columns than a record keeps), or
// whose heading correction or spread is wide (below), is instead taken as one RTS step of its
// own, wrapped in the backward pass as rts_step wraps it.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/fixed_symmetric.hpp"
#include "jaia_aie/navigation_model.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "jaia_aie/status.hpp"
#include "replay/packed_symmetric.hpp"
#include "replay/spill_array.hpp"

namespace jaia_aie {

template <int N>
class GridSmoother {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Record = NavigationRecord<double, N>;

  explicit GridSmoother(std::size_t chunk = 1024) : intervals_(chunk) {}

  /// The forward pass's record (a Record or a NavigationRecordView) at each filter time, in time
  /// order (after the updates at that time); k: the grid step at that time, or -1. Records
  /// before the first grid step are not needed and are dropped.
  template <class R>
  void add(const R& r, std::int64_t k) {
    ++records_;
    if (open_) {
      Vector correction = r.filtered_state() - r.predicted_state();
      correction(kNavHeading) = wrap_pi(correction(kNavHeading));
      if (r.change_rank < 0 || wide(r, correction)) {
        close(previous_filtered_cov_);
        add_single_step(r, correction);
        start(r, k);
      } else {
        absorb(r);
        if (k >= 0) {
          close(r.filtered_cov());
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
    if (open_) close(previous_filtered_cov_);  // after the last record δ = 0 and Δ = 0
    open_ = false;
    Vector delta = Vector::Zero();
    Matrix Delta = Matrix::Zero();
    for (std::int64_t i = intervals_.size(); i-- > 0;) {
      const Entry e = intervals_[i];
      const Eigen::Map<const Matrix> L(e.L);
      Matrix H, P;
      unpack_lower<N>(e.H, H.data());
      unpack_lower<N>(e.P, P.data());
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
  /// P and H exactly symmetric (the filter symmetrises P; H is built of symmetric terms), so
  /// kept as lower triangles: 1.9 kB a grid step instead of 2.6 kB.
  struct Entry {
    std::int64_t k;  ///< the grid step at the entry's first record; -1: none (a wrapped step)
    bool wrap;       ///< one step, wrapped (L = C, h = ν, H = D), else a composite
    double x[N], P[kPackedSymmetricSize<N>], L[N * N], h[N], H[kPackedSymmetricSize<N>];
  };
  /// Heading angles of more than π/8 in the update's correction or the predicted 1σ: the
  /// smoothed difference could then approach ±π.
  template <class R>
  static bool wide(const R& r, const Vector& correction) {
    const double limit = kPi<double> / 8.0;
    using std::fabs;
    return fabs(correction(kNavHeading)) > limit ||
           r.predicted_cov()(kNavHeading, kNavHeading) > limit * limit;
  }
  /// Carries m, M and Σ through the record's prediction and updates (the header comment).
  template <class R>
  void absorb(const R& r) {
    cross_ =
        detail::covariance_times_transition_transposed<double, N>(r.transition_matrix(), cross_);
    for (int first = 0; first < r.change_rank;) {
      int last = first + 1;
      while (last < r.change_rank && !r.change_update_start[last]) ++last;
      // T = Σ V over the update's columns, all from Σ before the update.
      Eigen::Matrix<double, N, kNavMaxChangeRank> T;
      for (int c = first; c < last; ++c)
        T.col(c - first) = cross_.lazyProduct(r.change_direction_column(c));
      for (int c = first; c < last; ++c) {
        const auto t = T.col(c - first);
        h_ += t * r.change_innovation[c];
        H_.noalias() -= t * t.transpose();
        cross_.noalias() -= t * r.change_column(c).transpose();
      }
      first = last;
    }
    ++absorbed_;
  }
  /// Ends the open interval at the record of filtered covariance `end_cov`: C = Σ P_e|e⁻¹.
  void close(const Matrix& end_cov) {
    Matrix gain = Matrix::Identity();  // nothing absorbed: the interval is one record
    if (absorbed_ > 0) {
      const detail::FixedLdlt<double, N> factor = detail::fixed_ldlt<double, N>(end_cov);
      if (factor.positive_definite) {
        gain = detail::ldlt_solve_from_transposed<double, N, N>(factor, cross_);
      } else {
        gain.setZero();  // the smoothed is m, M: the data up to e only
        status_.set(kCovarianceNotPositiveDefinite);
      }
    }
    Eigen::Map<Matrix>(entry_.L) = gain;
    Eigen::Map<Vector>(entry_.h) = h_;
    pack_lower<N>(H_.data(), entry_.H);
    intervals_.push_back(entry_);
  }
  /// rts_step's step from the previous record to `r`: C = P_j|j Φᵀ P_j+1|j⁻¹, ν the correction,
  /// D = P_j+1|j+1 − P_j+1|j (any change, not only an update's).
  template <class R>
  void add_single_step(const R& r, const Vector& correction) {
    const detail::FixedLdlt<double, N> predicted = detail::fixed_ldlt<double, N>(r.predicted_cov());
    Matrix gain = Matrix::Zero();  // not positive definite: the smoothed is the filtered
    if (predicted.positive_definite) {
      gain = detail::ldlt_solve_from_transposed<double, N, N>(
          predicted, detail::covariance_times_transition_transposed<double, N>(
                         r.transition_matrix(), previous_filtered_cov_));
    } else {
      status_.set(kCovarianceNotPositiveDefinite);
    }
    Entry step{};
    step.k = -1;
    step.wrap = true;
    Eigen::Map<Matrix>(step.L) = gain;
    Eigen::Map<Vector>(step.h) = correction;
    const Matrix change = r.filtered_cov() - r.predicted_cov();
    pack_lower<N>(change.data(), step.H);
    intervals_.push_back(step);
  }
  template <class R>
  void start(const R& r, std::int64_t k) {
    open_ = true;
    entry_.k = k;
    entry_.wrap = false;
    Eigen::Map<Vector>(entry_.x) = r.filtered_state();
    pack_lower<N>(r.filtered_cov().data(), entry_.P);
    cross_ = r.filtered_cov();
    absorbed_ = 0;
    h_.setZero();
    H_.setZero();
  }

  SpillArray<Entry> intervals_;
  Entry entry_{};
  bool open_ = false;
  /// The open interval's Σ, M − P_s|s and m − x_s|s, and how many records it absorbed.
  Matrix cross_ = Matrix::Zero(), H_ = Matrix::Zero();
  Vector h_ = Vector::Zero();
  std::int64_t absorbed_ = 0;
  Matrix previous_filtered_cov_ = Matrix::Zero();  ///< for a single step, or to close before it
  std::int64_t records_ = 0;
  Status status_;
};

}  // namespace jaia_aie
