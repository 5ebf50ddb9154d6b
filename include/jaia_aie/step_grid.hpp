#pragma once
// The step-grid rules (docs/algorithm.md §2), in one home for replay's resampler
// (src/log/resampler.*) and the firmware's IncrementBuilder (jaia_aie/increment_builder.hpp), so
// that both give every grid step the same bits. Real-time: no allocation, exceptions or I/O; the
// step store is the owner's (replay: a growing ring with a spill file; firmware: a fixed ring).
//
// The grid t_k = t_0 + k T starts at the first row (time) at which both a fix and a heading
// exist. A step takes the linear interpolation of the two samples that bracket it within
// max_gap_s (angles along the shorter arc, positions in the tangent plane, the speed also as its
// integral), sample-and-hold for the commands, and held copies of the newest fix and heading at
// or before it. A step no pair can bracket any more (the newest sample is older than max_gap_s
// at the current time) has none (NaN). Rows more than max_gap_s apart are a gap: the steps
// strictly inside are not created (counted). ΔS and Δθ follow from consecutive steps
// (IncrementRule); the first step and the first after a gap have none.
//
// A Steps store has: `std::int64_t end() const`, `bool full() const`,
// `Step& push(double t, std::int64_t k)` (values NaN) and `Step& operator[](std::int64_t)` over
// consecutive internal numbers, where Step has `double t` and an indexable `v` of value slots.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/nan.hpp"
#include "jaia_aie/tangent_plane.hpp"

namespace jaia_aie::grid {

enum class SignalKind { kLinear, kAngleDegrees, kPosition, kHold };

struct Sample {
  double t = 0.0;
  double a = 0.0, b = 0.0;         // value (or lat, lon)
  double north = 0.0, east = 0.0;  // positions, once in the plane
  bool converted = false;
};

/// One sampled signal: its two newest samples and the first step it has not yet given a value.
struct SignalTrack {
  SignalKind kind = SignalKind::kLinear;
  int slot = 0;            ///< first value slot (positions use slot and slot + 1)
  int integral_slot = -1;  ///< >= 0: also ∫ value dt from the first sample to the step there
  bool has_prev = false, has_cur = false;
  Sample prev, cur;
  std::int64_t next_k = 0;        ///< first step (internal number) not yet resolved
  double integral_at_prev = 0.0;  ///< ∫ value dt from the first sample to prev.t

  /// A sample at time t (non-decreasing): (value, unused), (lat, lon), or with in_plane
  /// (north, east). A second sample at the same time replaces the first.
  void add(double t, double a, double b, bool in_plane = false) noexcept {
    if (has_cur && t == cur.t) {
      cur.a = a;
      cur.b = b;
      cur.north = in_plane ? a : 0.0;
      cur.east = in_plane ? b : 0.0;
      cur.converted = in_plane;
      return;
    }
    if (integral_slot >= 0 && has_prev)  // the trapezoid of the segment that becomes prev
      integral_at_prev += 0.5 * (cur.t - prev.t) * (prev.a + cur.a);
    prev = cur;
    has_prev = has_cur;
    cur = Sample{t, a, b, in_plane ? a : 0.0, in_plane ? b : 0.0, in_plane};
    has_cur = true;
  }

  static void convert(Sample& sample, const TangentPlane& plane) noexcept {
    if (sample.converted) return;
    plane.forward(sample.a, sample.b, sample.north, sample.east);
    sample.converted = true;
  }

  /// Resolves the steps before time r (at the end of the data: every remaining step).
  template <class Steps>
  void resolve(Steps& steps, double r, bool at_end, double max_gap,
               const TangentPlane& plane) noexcept {
    if (kind == SignalKind::kHold) {
      for (; next_k < steps.end() && (at_end || steps[next_k].t < r); ++next_k)
        steps[next_k].v[slot] = has_cur ? cur.a : kNaN;
      return;
    }
    resolve_bracketed(steps, max_gap, plane);
    resolve_stale(steps, r, at_end, max_gap, plane);
  }

 private:
  // Once time has moved past the newest sample (so no duplicate can replace it), the steps
  // strictly before it are bracketed by (prev, cur).
  template <class Steps>
  void resolve_bracketed(Steps& steps, double max_gap, const TangentPlane& plane) noexcept {
    if (!has_cur) return;
    const double t = cur.t;
    for (; next_k < steps.end(); ++next_k) {
      auto& step = steps[next_k];
      if (!(step.t < t)) break;
      if (has_prev && step.t >= prev.t) {
        if (step.t == prev.t) {
          store(step, prev, prev, 0.0, plane);
        } else if (t - prev.t <= max_gap) {
          store(step, prev, cur, (step.t - prev.t) / (t - prev.t), plane);
        }
      }
    }
  }

  // The steps before r that no future sample can bracket within max_gap: NaN, or the newest
  // sample itself where it falls on the step.
  template <class Steps>
  void resolve_stale(Steps& steps, double r, bool at_end, double max_gap,
                     const TangentPlane& plane) noexcept {
    for (; next_k < steps.end(); ++next_k) {
      auto& step = steps[next_k];
      if (!at_end && !(step.t < r)) break;
      if (has_cur && step.t == cur.t) {
        store(step, cur, cur, 0.0, plane);
      } else if (!(at_end || !has_cur || r - cur.t > max_gap)) {
        break;
      }
    }
  }

  template <class Step>
  void store(Step& step, Sample& a, Sample& b, double fraction,
             const TangentPlane& plane) noexcept {
    switch (kind) {
      case SignalKind::kPosition:
        convert(a, plane);
        convert(b, plane);
        step.v[slot] = a.north + fraction * (b.north - a.north);
        step.v[slot + 1] = a.east + fraction * (b.east - a.east);
        break;
      case SignalKind::kAngleDegrees: {
        step.v[slot] = wrap_360(a.a + fraction * angle_difference_deg(b.a, a.a));
        break;
      }
      default:
        step.v[slot] = a.a + fraction * (b.a - a.a);
        if (integral_slot >= 0) {
          // From prev (or from cur, which is prev plus the last trapezoid) to the step.
          double integral = integral_at_prev;
          if (&a == &cur && has_prev) integral += 0.5 * (cur.t - prev.t) * (prev.a + cur.a);
          step.v[integral_slot] = integral + 0.5 * (step.t - a.t) * (a.a + step.v[slot]);
        }
    }
  }
};

/// Which signals are the fix and the heading, and where their held copies go.
struct HeldLayout {
  int position_signal, heading_signal;
  int north_slot, east_slot, heading_slot;
};

/// The grid over kSignals signals and a step store: creates, skips and resolves the steps; the
/// owner hands on the resolved ones.
template <class Steps, int kSignals>
class StepGrid {
 public:
  StepGrid(double step_s, double max_gap_s, HeldLayout held) noexcept
      : step_(step_s), max_gap_(max_gap_s), held_(held) {}

  SignalTrack& signal(int id) noexcept { return signals_[static_cast<std::size_t>(id)]; }
  const SignalTrack& signal(int id) const noexcept {
    return signals_[static_cast<std::size_t>(id)];
  }
  Steps& steps() noexcept { return steps_; }
  const Steps& steps() const noexcept { return steps_; }
  void set_plane(const TangentPlane& plane) noexcept {
    plane_ = plane;
    has_plane_ = true;
  }
  bool has_plane() const noexcept { return has_plane_; }
  const TangentPlane& plane() const noexcept { return plane_; }

  bool started() const noexcept { return started_; }
  double grid_t0() const noexcept { return grid_t0_; }
  double grid_time(std::int64_t k) const noexcept {
    return grid_t0_ + static_cast<double>(k) * step_;
  }
  std::int64_t gaps() const noexcept { return gaps_; }
  std::int64_t skipped_steps() const noexcept { return skipped_steps_; }

  /// A row at time t (non-decreasing), before its samples. A later time makes every earlier
  /// sample final: the steps up to t are created (chunk_steps at a time, between_chunks() in
  /// between; it returns false to stop early, e.g. when a fixed store is full) and resolved.
  template <class BetweenChunks>
  void begin_row(double t, std::int64_t chunk_steps, BetweenChunks&& between_chunks) noexcept {
    if (have_row_time_ && !(t > last_row_time_)) return;
    const bool gap = have_row_time_ && t - last_row_time_ > max_gap_;
    have_row_time_ = true;
    last_row_time_ = t;
    if (!started_) return;
    if (gap) skip_gap(t);
    for (;;) {
      for (std::int64_t n = 0; n < chunk_steps && grid_time(next_grid_k_) <= t && !steps_.full();
           ++n) {
        steps_.push(grid_time(next_grid_k_), next_grid_k_);
        ++next_grid_k_;
      }
      resolve_before(t, false);
      if (!(grid_time(next_grid_k_) <= t) || !between_chunks()) break;
    }
  }

  /// After a row's samples: starts the grid at this row once a fix and a heading exist (true on
  /// that row).
  bool end_row(double t) noexcept {
    if (started_ || !signal(held_.position_signal).has_cur || !signal(held_.heading_signal).has_cur)
      return false;
    started_ = true;
    grid_t0_ = t;  // the later of the two first samples: this row
    steps_.push(grid_t0_, 0);
    next_grid_k_ = 1;
    return true;
  }

  /// At the end of the data: resolves every remaining step.
  void finish() noexcept { resolve_before(0.0, true); }

  /// Step (internal number) i has all its values.
  bool resolved(std::int64_t i) const noexcept {
    for (const SignalTrack& s : signals_)
      if (s.next_k <= i) return false;
    return held_next_k_ > i;
  }

 private:
  // The previous row is more than max_gap_s before r: every grid step strictly before r that is
  // not yet created would have no interpolated sample (only held commands), so none is created.
  void skip_gap(double r) noexcept {
    const double from_start = std::ceil((r - grid_t0_) / step_);
    std::int64_t k = next_grid_k_ > static_cast<std::int64_t>(from_start)
                         ? next_grid_k_
                         : static_cast<std::int64_t>(from_start);
    // The division may be off by one step; the grid times are what count.
    while (k > next_grid_k_ && grid_time(k - 1) >= r) --k;
    while (grid_time(k) < r) ++k;
    if (k == next_grid_k_) return;
    ++gaps_;
    skipped_steps_ += k - next_grid_k_;
    next_grid_k_ = k;
  }

  void resolve_before(double r, bool at_end) noexcept {
    for (SignalTrack& s : signals_) s.resolve(steps_, r, at_end, max_gap_, plane_);
    // Sample-and-hold copies of the fix and the heading, for the start of the tracks.
    SignalTrack& position = signal(held_.position_signal);
    const SignalTrack& heading = signal(held_.heading_signal);
    for (; held_next_k_ < steps_.end() && (at_end || steps_[held_next_k_].t < r); ++held_next_k_) {
      auto& v = steps_[held_next_k_].v;
      if (position.has_cur) {
        SignalTrack::convert(position.cur, plane_);
        v[held_.north_slot] = position.cur.north;
        v[held_.east_slot] = position.cur.east;
      }
      if (heading.has_cur) v[held_.heading_slot] = heading.cur.a;
    }
  }

  double step_, max_gap_;
  HeldLayout held_;
  std::array<SignalTrack, kSignals> signals_{};
  Steps steps_{};
  TangentPlane plane_;
  bool has_plane_ = false;
  bool have_row_time_ = false;
  double last_row_time_ = 0.0;
  std::int64_t held_next_k_ = 0;
  bool started_ = false;
  double grid_t0_ = 0.0;
  std::int64_t next_grid_k_ = 0;  // k of the next grid step to create
  std::int64_t gaps_ = 0, skipped_steps_ = 0;
};

/// The direction of travel along the heading, which signs ΔS (docs/algorithm.md §2, "Signed
/// increments"): a boat going astern has negative increments, so its input estimate is negative
/// too. The evidence is the path of the last kWindow steps (consecutive, every position and
/// heading known): its length L = Σ |Δr_j| and its along-heading part A = Σ Δr_j · h_j, with h_j
/// the unit heading halfway through step j (so a boat spinning on the spot is judged step by
/// step, not by the heading at the window's ends), with hysteresis:
///   * it counts only when the boat moved at least kMinPath_m over the window, by the fixes and
///     by the speed over ground where the log has it (a boat drifting at 0.05 m/s moves 0.2 m);
///   * astern needs A / L < cos 105°, ahead A / L > cos 75°: a boat crabbing 70° stays ahead,
///     and between the two the last direction holds. Fix noise adds to L, not to A, so it pulls
///     A / L towards 0, into the band;
///   * the new direction must be seen kConfirmations steps in a row.
/// It starts ahead and keeps its direction across gaps and steps without evidence.
class TravelDirection {
 public:
  static constexpr int kWindow = 5;                  ///< steps (2.7 s at T = 0.546 s)
  static constexpr double kMinPath_m = 0.6;          ///< over the window: 0.22 m/s at T = 0.546 s
  static constexpr double kAsternCosine = -0.25882;  ///< cos 105°
  static constexpr double kAheadCosine = 0.25882;    ///< cos 75°
  static constexpr int kConfirmations = 2;

  /// Step k's position, heading and ∫ sog dt (NaN where unknown); returns +1 (ahead) or −1.
  double update(std::int64_t k, double north_m, double east_m, double heading_rad,
                double sog_integral_m) noexcept {
    Step& step = steps_[slot(k)];
    step = Step{};
    step.k = k;
    if (k == previous_.k + 1) {
      const double dn = north_m - previous_.north, de = east_m - previous_.east;
      const double half_turn = 0.5 * angle_difference_rad(heading_rad, previous_.heading);
      const double mid_heading = previous_.heading + half_turn;
      step.length = std::sqrt(dn * dn + de * de);
      step.along = dn * std::cos(mid_heading) + de * std::sin(mid_heading);
      step.sog_path = sog_integral_m - previous_.sog_integral;
    }
    previous_ = {k, north_m, east_m, heading_rad, sog_integral_m};
    const int seen = evidence(k);
    if (seen == 0 || seen == sign_) {
      candidate_count_ = 0;
    } else if (++candidate_count_ >= kConfirmations) {
      sign_ = seen;
      candidate_count_ = 0;
    }
    return static_cast<double>(sign_);
  }
  double sign() const noexcept { return static_cast<double>(sign_); }

 private:
  struct Step {
    std::int64_t k = -1;
    double length = kNaN, along = kNaN, sog_path = kNaN;
  };
  struct Sample {
    std::int64_t k = -2;
    double north = kNaN, east = kNaN, heading = kNaN, sog_integral = kNaN;
  };
  static std::size_t slot(std::int64_t k) noexcept {
    return static_cast<std::size_t>(k % kWindow);  // k >= 0
  }

  // +1 ahead, −1 astern, 0 no evidence, from the window of steps ending at k.
  int evidence(std::int64_t k) const noexcept {
    double length = 0.0, along = 0.0, sog_path = 0.0;
    for (std::int64_t j = k - kWindow + 1; j <= k; ++j) {
      if (j < 0) return 0;
      const Step& step = steps_[slot(j)];
      if (step.k != j) return 0;
      length += step.length;
      along += step.along;
      sog_path += step.sog_path;
    }
    if (!(length >= kMinPath_m) || !std::isfinite(along)) return 0;  // NaN too
    if (std::isfinite(sog_path) && sog_path < kMinPath_m) return 0;
    const double cosine = along / length;
    if (cosine < kAsternCosine) return -1;
    if (cosine > kAheadCosine) return 1;
    return 0;
  }

  std::array<Step, kWindow> steps_{};
  Sample previous_;
  int sign_ = 1;
  int candidate_count_ = 0;
};

/// The measured increments of a grid step.
struct StepIncrements {
  double dS_gps_difference_m = kNaN;  ///< ±|r_k − r_{k−1}| in the plane (sign: TravelDirection)
  /// (r_k − r_{k−1}) · h, h the unit heading halfway through the step: signed by itself, and
  /// fix noise adds zero-mean error instead of the upward bias of the distance.
  double dS_gps_along_heading_m = kNaN;
  double dS_sog_m = kNaN;    ///< ±T × the mean interpolated speed over the step
  double dtheta_rad = kNaN;  ///< wrap(θ_k − θ_{k−1})
};

/// ΔS and Δθ from consecutive grid steps, given in order of k.
class IncrementRule {
 public:
  StepIncrements next(std::int64_t k, double north_m, double east_m, double heading_rad,
                      double sog_integral_m) noexcept {
    StepIncrements out;
    const double sign = direction_.update(k, north_m, east_m, heading_rad, sog_integral_m);
    if (!(k == 0 || k != previous_k_ + 1)) {  // not the first step nor the first after a gap
      const double dn = north_m - previous_north_m_, de = east_m - previous_east_m_;
      out.dS_gps_difference_m = sign * plane_distance(dn, de);
      const double mid_heading = mid_angle_rad(previous_heading_rad_, heading_rad);
      out.dS_gps_along_heading_m = dn * std::cos(mid_heading) + de * std::sin(mid_heading);
      // Every sample inside the step counts, not only the two ends (a 5 Hz log has two or three
      // inside a 0.546 s step).
      out.dS_sog_m = sign * (sog_integral_m - previous_sog_integral_m_);
      out.dtheta_rad = angle_difference_rad(heading_rad, previous_heading_rad_);
    }
    previous_k_ = k;
    previous_north_m_ = north_m;
    previous_east_m_ = east_m;
    previous_heading_rad_ = heading_rad;
    previous_sog_integral_m_ = sog_integral_m;
    return out;
  }

 private:
  TravelDirection direction_;
  std::int64_t previous_k_ = 0;
  double previous_north_m_ = 0.0, previous_east_m_ = 0.0, previous_heading_rad_ = 0.0;
  double previous_sog_integral_m_ = 0.0;
};

}  // namespace jaia_aie::grid
