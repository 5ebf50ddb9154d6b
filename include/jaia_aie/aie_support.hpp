#pragma once
// Building blocks of the adaptive input estimator (adaptive_input_estimator.hpp): its histories,
// its dot products and the innovation statistics of the divergence monitor and of the
// variable-rate forgetting. Real-time: fixed capacity, no allocation.
#include <cmath>

#include "jaia_aie/settings.hpp"
#include "jaia_aie/validation.hpp"

namespace jaia_aie::detail {

/// Σ a_i b_i in one fixed order: even and odd indices in two sums (two independent chains, for
/// speed), added at the end. The fixed-order and the run-time-order estimators both use it, so
/// that they agree to the last bit (Eigen orders fixed-size and dynamic reductions differently).
/// N is the length when known at compile time (the loop then unrolls), else n.
template <int N, class Scalar>
Scalar ordered_dot(const Scalar* a, const Scalar* b, int n) noexcept {
  const int count = N > 0 ? N : n;
  Scalar even = Scalar(0.0), odd = Scalar(0.0);
  int i = 0;
  for (; i + 1 < count; i += 2) {
    even += a[i] * b[i];
    odd += a[i + 1] * b[i + 1];
  }
  if (i < count) even += a[i] * b[i];
  return even + odd;
}

/// A history whose newest `capacity` values are always contiguous, newest first: each value is
/// written twice, at head and head + capacity.
template <class Scalar, int MaxCapacity>
class MirroredHistory {
 public:
  void reset(int capacity) noexcept {
    capacity_ = capacity;
    head_ = 0;
    for (auto& value : buffer_) value = Scalar(0.0);
  }
  void push(const Scalar& value) noexcept {
    head_ = head_ == 0 ? capacity_ - 1 : head_ - 1;
    buffer_[head_] = value;
    buffer_[head_ + capacity_] = value;
  }
  /// Pointer to lag 0; lags 0..capacity-1 follow contiguously.
  const Scalar* newest() const noexcept { return buffer_ + head_; }
  Scalar lag(int j) const noexcept { return buffer_[head_ + j]; }

 private:
  Scalar buffer_[2 * MaxCapacity] = {};
  int capacity_ = MaxCapacity;
  int head_ = 0;
};

/// The normalised innovations ν² = z²/S of the last kMaxInnovationWindow measured steps, with
/// running sums over three trailing windows (the monitor's, and the short and long windows of
/// variable-rate forgetting). The sums are recomputed from the stored values once per turn of
/// the buffer, so their round-off cannot accumulate.
template <class Scalar>
class InnovationWindows {
 public:
  static constexpr int kCapacity = kMaxInnovationWindow;
  static constexpr int kWindows = 3;

  /// Window lengths in 1..kCapacity; everything stored is forgotten.
  void reset(const int (&lengths)[kWindows]) noexcept {
    for (int w = 0; w < kWindows; ++w) {
      length_[w] = lengths[w];
      sum_[w] = Scalar(0.0);
    }
    for (auto& value : values_) value = Scalar(0.0);
    head_ = 0;
    count_ = 0;
  }

  void push(const Scalar& nis) noexcept {
    for (int w = 0; w < kWindows; ++w) sum_[w] += nis - at_lag(length_[w] - 1);
    values_[head_] = nis;
    head_ = head_ + 1 == kCapacity ? 0 : head_ + 1;
    if (count_ < kCapacity) ++count_;
    if (head_ == 0) refresh();
  }

  /// True once window w holds length(w) values.
  bool full(int w) const noexcept { return count_ >= length_[w]; }
  /// Mean of window w over the values it holds (0 when none).
  Scalar mean(int w) const noexcept {
    const int n = count_ < length_[w] ? count_ : length_[w];
    return n == 0 ? Scalar(0.0) : sum_[w] / Scalar(n);
  }

 private:
  /// The value that leaves a window of length lag + 1 when the next one arrives (0 if none).
  Scalar at_lag(int lag) const noexcept {
    if (lag >= count_) return Scalar(0.0);
    const int index = head_ - 1 - lag;
    return values_[index < 0 ? index + kCapacity : index];
  }
  void refresh() noexcept {
    for (int w = 0; w < kWindows; ++w) {
      Scalar sum = Scalar(0.0);
      for (int j = 0; j < length_[w] && j < count_; ++j) {
        const int index = head_ - 1 - j;
        sum += values_[index < 0 ? index + kCapacity : index];
      }
      sum_[w] = sum;
    }
  }

  Scalar values_[kCapacity] = {};
  Scalar sum_[kWindows] = {};
  int length_[kWindows] = {1, 1, 1};
  int head_ = 0, count_ = 0;
};

/// The divergence monitor's and the variable-rate forgetting's settings (validated even when
/// unused, so that switching them on never meets an invalid value).
template <class Scalar>
Validation validate_monitor_and_forgetting(const AieSettings<Scalar>& settings) noexcept {
  using std::isfinite;
  static_assert(kMaxInnovationWindow == 64, "update the texts below");
  const AieHealthSettings<Scalar>& h = settings.health;
  if (!(h.window >= 1 && h.window <= kMaxInnovationWindow))
    return {"aie: 'health.window' must be from 1 to 64"};
  if (!(isfinite(h.nis_threshold) && h.nis_threshold > Scalar(0.0)))
    return {"aie: 'health.nis_threshold' must be > 0"};
  if (!(isfinite(h.covariance_growth) && h.covariance_growth > Scalar(1.0)))
    return {"aie: 'health.covariance_growth' must be > 1"};
  if (settings.forgetting != AieForgetting::kConstant &&
      settings.forgetting != AieForgetting::kVariable)
    return {"aie: 'forgetting' must be \"constant\" or \"variable\""};
  const VariableForgettingSettings<Scalar>& f = settings.variable_forgetting;
  if (!(isfinite(f.eta) && f.eta >= Scalar(0.0)))
    return {"aie: 'variable_forgetting.eta' must be >= 0"};
  if (!(f.short_window >= 1 && f.short_window < f.long_window &&
        f.long_window <= kMaxInnovationWindow))
    return {
        "aie: 'variable_forgetting' windows must satisfy 1 <= short_window < long_window "
        "<= 64"};
  if (!(isfinite(f.min_lambda) && f.min_lambda > Scalar(0.0) && f.min_lambda <= Scalar(1.0)))
    return {"aie: 'variable_forgetting.min_lambda' must be in (0, 1]"};
  return {};
}

}  // namespace jaia_aie::detail
