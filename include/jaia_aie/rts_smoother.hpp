#pragma once
// Rauch–Tung–Striebel smoothing of the navigation filter, from the forward pass's records:
//
//     C_k = P_k|k Φ_k+1ᵀ P_k+1|k⁻¹                       (a solve, never an inverse)
//     x_k|n = x_k|k + C_k wrap(x_k+1|n − x_k+1|k)      (heading difference wrapped to (−π, π])
//     P_k|n = P_k|k + C_k (P_k+1|n − P_k+1|k) C_kᵀ      (symmetrised)
//
// Φ_k+1 is the transition Jacobian from the filtered estimate at t_k to the prediction at t_k+1.
// A record is plain fixed-size data (trivially copyable), so a long replay can spill the forward
// pass to a file and run rts_step backwards from it; rts_smooth runs over an in-memory array.
#include <Eigen/Core>
#include <cstddef>
#include <type_traits>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/fixed_symmetric.hpp"
#include "jaia_aie/navigation_model.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "jaia_aie/status.hpp"

namespace jaia_aie {

/// Columns a record's change factor holds: one per scalar measurement fused at one time (GPS 2,
/// compass, SOG and COG 1 each) and one to spare for a duplicated sample.
inline constexpr int kNavMaxChangeRank = 6;

/// One step of the forward pass: the prediction to `time` (before the updates at that time), the
/// filtered estimate after them, and the transition Jacobian from the previous record's filtered
/// estimate. Matrices are column-major arrays. The updates' change of the covariance is also
/// kept in factored form, filtered − predicted = −W Wᵀ with W the first `change_rank` columns of
/// `change_factor` (N×kNavMaxChangeRank), so that a smoother can apply it at that rank instead of
/// N; `change_rank` −1 means the change is not of that form (a state was re-initialised, or more
/// columns were needed): use filtered − predicted.
///
/// Each update (Jacobian H, innovation ν, prior P⁻, S = H P⁻ Hᵀ + R = L D Lᵀ) also leaves its
/// whitened directions V = Hᵀ L⁻ᵀ D^−½ (its columns of `change_direction`) and whitened
/// innovations e = D^−½ L⁻¹ ν (its entries of `change_innovation`): its W is P⁻ V, its
/// correction K ν = W e and Hᵀ S⁻¹ H = V Vᵀ. That is what a fixed-point smoother needs to carry
/// a cross-covariance through the update without solving with P⁻ (grid_smoother.hpp).
/// `change_update_start[c]`: column c is the first of its update (the columns after it, up to
/// the next start, share its prior).
template <class Scalar, int N>
struct NavigationRecord {
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  double time = 0.0;
  Scalar predicted[N];
  Scalar predicted_covariance[N * N];
  Scalar filtered[N];
  Scalar filtered_covariance[N * N];
  Scalar transition[N * N];
  Scalar change_factor[N * kNavMaxChangeRank];
  Scalar change_direction[N * kNavMaxChangeRank];
  Scalar change_innovation[kNavMaxChangeRank];
  bool change_update_start[kNavMaxChangeRank];
  int change_rank = -1;

  Eigen::Map<const Vector> predicted_state() const { return Eigen::Map<const Vector>(predicted); }
  Eigen::Map<const Matrix> predicted_cov() const {
    return Eigen::Map<const Matrix>(predicted_covariance);
  }
  Eigen::Map<const Vector> filtered_state() const { return Eigen::Map<const Vector>(filtered); }
  Eigen::Map<const Matrix> filtered_cov() const {
    return Eigen::Map<const Matrix>(filtered_covariance);
  }
  Eigen::Map<const Matrix> transition_matrix() const {
    return Eigen::Map<const Matrix>(transition);
  }
  /// Column c < change_rank of W.
  Eigen::Map<const Vector> change_column(int c) const {
    return Eigen::Map<const Vector>(change_factor + N * c);
  }
  /// Column c < change_rank of V.
  Eigen::Map<const Vector> change_direction_column(int c) const {
    return Eigen::Map<const Vector>(change_direction + N * c);
  }
};

/// A record's fields read in place from the filter (NavigationFilter::record_view), under the
/// record's names: for a consumer that takes them at once, without the ~3.6 kB copy of
/// record(). Valid until the filter's next call.
template <class Scalar, int N>
struct NavigationRecordView {
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using Factor = Eigen::Matrix<Scalar, N, kNavMaxChangeRank>;
  double time;
  const Vector& predicted;
  const Matrix& predicted_covariance;
  const Vector& filtered;
  const Matrix& filtered_covariance;
  const Matrix& transition;
  const Factor& change_factor;
  const Factor& change_direction;
  const Scalar* change_innovation;
  const bool* change_update_start;
  int change_rank;

  const Vector& predicted_state() const { return predicted; }
  const Matrix& predicted_cov() const { return predicted_covariance; }
  const Vector& filtered_state() const { return filtered; }
  const Matrix& filtered_cov() const { return filtered_covariance; }
  const Matrix& transition_matrix() const { return transition; }
  auto change_column(int c) const { return change_factor.col(c); }
  auto change_direction_column(int c) const { return change_direction.col(c); }

  /// The record these fields make (NavigationFilter::record).
  NavigationRecord<Scalar, N> copy() const noexcept {
    NavigationRecord<Scalar, N> r;
    r.time = time;
    Eigen::Map<Vector>(r.predicted) = predicted;
    Eigen::Map<Matrix>(r.predicted_covariance) = predicted_covariance;
    Eigen::Map<Vector>(r.filtered) = filtered;
    Eigen::Map<Matrix>(r.filtered_covariance) = filtered_covariance;
    Eigen::Map<Matrix>(r.transition) = transition;
    Eigen::Map<Factor>(r.change_factor) = change_factor;
    Eigen::Map<Factor>(r.change_direction) = change_direction;
    for (int c = 0; c < kNavMaxChangeRank; ++c) {
      r.change_innovation[c] = change_innovation[c];
      r.change_update_start[c] = change_update_start[c];
    }
    r.change_rank = change_rank;
    return r;
  }
};

/// A smoothed estimate x_k|n, P_k|n.
template <class Scalar, int N>
struct SmoothedEstimate {
  double time = 0.0;
  Eigen::Matrix<Scalar, N, 1> state;
  Eigen::Matrix<Scalar, N, N> covariance;
};

/// The last smoothed estimate is the last filtered one.
template <class Scalar, int N>
SmoothedEstimate<Scalar, N> rts_start(const NavigationRecord<Scalar, N>& last) noexcept {
  SmoothedEstimate<Scalar, N> out;
  out.time = last.time;
  out.state = last.filtered_state();
  out.covariance = last.filtered_cov();
  return out;
}

/// One backward step: from the record at t_k, the record at t_k+1 and the smoothed estimate at
/// t_k+1, the smoothed estimate at t_k. If P_k+1|k is not positive definite the gain cannot be
/// formed: `out` is the filtered estimate and the status says so. A record whose time is not
/// before the next one's also leaves the filtered estimate, with kTimeWentBackwards.
template <class Scalar, int N>
Status rts_step(const NavigationRecord<Scalar, N>& current, const NavigationRecord<Scalar, N>& next,
                const SmoothedEstimate<Scalar, N>& next_smoothed,
                SmoothedEstimate<Scalar, N>& out) noexcept {
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  Status status;
  out.time = current.time;
  out.state = current.filtered_state();
  out.covariance = current.filtered_cov();
  if (!(current.time < next.time)) {
    status.set(kTimeWentBackwards);
    return status;
  }
  const detail::FixedLdlt<Scalar, N> predicted =
      detail::fixed_ldlt<Scalar, N>(next.predicted_cov());
  if (!predicted.positive_definite) {
    status.set(kCovarianceNotPositiveDefinite);
    return status;
  }
  // C = (P_k+1|k⁻¹ Φ P_k|k)ᵀ (P_k+1|k and P_k|k symmetric).
  const Matrix gain = detail::ldlt_solve_from_transposed<Scalar, N, N>(
      predicted, detail::covariance_times_transition_transposed<Scalar, N>(next.transition_matrix(),
                                                                           current.filtered_cov()));
  Vector difference = next_smoothed.state - next.predicted_state();
  difference(kNavHeading) = wrap_pi(difference(kNavHeading));
  out.state.noalias() += gain.lazyProduct(difference);
  out.state(kNavHeading) = wrap_pi(out.state(kNavHeading));
  const Matrix covariance_change = next_smoothed.covariance - next.predicted_cov();
  out.covariance.noalias() +=
      gain.lazyProduct(Matrix(covariance_change.lazyProduct(gain.transpose())));
  detail::symmetrise(out.covariance);
  if (!out.state.allFinite()) status.set(kNonFiniteState);
  if (!detail::positive_definite(out.covariance)) status.set(kCovarianceNotPositiveDefinite);
  return status;
}

/// Smooths `count` records in memory into `out` (count entries, caller-owned). Returns the union
/// of the steps' statuses.
template <class Scalar, int N>
Status rts_smooth(const NavigationRecord<Scalar, N>* records, std::size_t count,
                  SmoothedEstimate<Scalar, N>* out) noexcept {
  Status status;
  if (count == 0) return status;
  out[count - 1] = rts_start(records[count - 1]);
  for (std::size_t k = count - 1; k-- > 0;)
    status.bits |= rts_step(records[k], records[k + 1], out[k + 1], out[k]).bits;
  return status;
}

static_assert(std::is_trivially_copyable_v<NavigationRecord<double, kNavMaxStates>>,
              "records are spilled to files as raw bytes");

}  // namespace jaia_aie
