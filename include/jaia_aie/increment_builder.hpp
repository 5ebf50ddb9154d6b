#pragma once
// The firmware path from raw sensor samples to the increment filters' inputs: a vehicle feeds
// its fixes, compass headings and speeds over ground in time order, and at each step of the grid
// t_k = t_0 + k T gets what replay computes from a log, to the last bit (the rules are replay's
// own, jaia_aie/step_grid.hpp; the tangent plane is jaia_aie/tangent_plane.hpp). Real-time:
// fixed capacity, no allocation, no exceptions, no I/O; refused input is reported, not repaired.
//
// Replay knows the future, a vehicle does not: a step comes out (pop) once every sensor has a
// sample after it, or none can bracket it any more (its newest sample is more than max_gap_s
// old), so a step is late by at most one sample period (or max_gap_s when a sensor stops). At
// the end of replay's log its grid stops at the last time with both a fix and a heading; the
// builder also gives the steps after that (without the stopped sensor's values).
//
// Times are seconds on any clock that increases (the same clock for every sensor). Rows: replay
// treats every log row as a moment at which time has passed, also rows without a fix, heading or
// speed; call advance_to(now) from the vehicle's loop for the same effect. The "gap" rule (no
// steps inside a pause of more than max_gap_s) looks at these times.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/grid_defaults.hpp"
#include "jaia_aie/step_grid.hpp"
#include "jaia_aie/surge_source.hpp"
#include "jaia_aie/tangent_plane.hpp"
#include "jaia_aie/validation.hpp"

namespace jaia_aie {

struct IncrementBuilderSettings {
  double step_s = kDefaultStepS;  ///< grid step T [s]
  /// longest gap between bracketing samples that is interpolated [s]
  double max_gap_s = kDefaultMaxGapS;
  SurgeSource surge = SurgeSource::kGpsDifference;
};

/// One grid step's measurements: replay's GridStep fields of the same names (NaN: none).
struct GridIncrements {
  std::int64_t k = 0;                                ///< grid step number; jumps across a gap
  double t_s = 0.0;                                  ///< seconds after the grid's first step
  double north_m = grid::kNaN, east_m = grid::kNaN;  ///< interpolated fix in the plane
  double heading_rad = grid::kNaN;                   ///< interpolated compass, [0, 2π)
  double sog_mps = grid::kNaN;
  /// The newest fix / heading at or before the step (no gap limit): where tracks start.
  double held_north_m = grid::kNaN, held_east_m = grid::kNaN, held_heading_rad = grid::kNaN;
  double dS_gps_difference_m = grid::kNaN, dS_sog_m = grid::kNaN;
  double dS_gps_along_heading_m = grid::kNaN;
  double dS_m = grid::kNaN;  ///< the one the settings chose
  double dtheta_rad = grid::kNaN;
};

/// Capacity: grid steps held at once (a power of two); validate() checks it covers max_gap_s.
template <std::size_t Capacity = 64>
class IncrementBuilder {
  static_assert(Capacity >= 8 && (Capacity & (Capacity - 1)) == 0,
                "IncrementBuilder: Capacity must be a power of two >= 8");

 public:
  using Settings = IncrementBuilderSettings;

  static Validation validate(const Settings& s) noexcept {
    if (!(std::isfinite(s.step_s) && s.step_s > 0.0))
      return {"increment builder: 'step_s' must be finite and > 0"};
    if (!(std::isfinite(s.max_gap_s) && s.max_gap_s >= 0.0))
      return {"increment builder: 'max_gap_s' must be finite and >= 0"};
    // Steps waiting for a sample lie within max_gap_s of the newest one (≤ max_gap_s/T + 2), and
    // one time step creates at most max_gap_s/T + 1 (a longer pause is a gap): twice that plus a
    // margin holds both when the caller pops after every push.
    if (2.0 * (s.max_gap_s / s.step_s + 4.0) > static_cast<double>(Capacity))
      return {"increment builder: Capacity must be >= 2 (max_gap_s / step_s + 4)"};
    return {};
  }

  static std::optional<IncrementBuilder> create(const Settings& s,
                                                Validation* validation = nullptr) noexcept {
    if (!detail::accept(validate(s), validation)) return std::nullopt;
    return IncrementBuilder(s, Unchecked{});
  }

  /// Throws std::invalid_argument naming the offending setting.
  explicit IncrementBuilder(const Settings& s) : IncrementBuilder(checked(s), Unchecked{}) {}

  /// The tangent plane's origin. Without one, the first fix given by latitude/longitude is the
  /// origin, as in replay (which takes the first fix with gps_mode >= 2: filter before pushing).
  void set_origin(double lat_deg, double lon_deg) noexcept {
    grid_.set_plane(TangentPlane(lat_deg, lon_deg));
  }
  bool has_origin() const noexcept { return grid_.has_plane(); }
  const TangentPlane& plane() const noexcept { return grid_.plane(); }

  /// Each push returns false, and changes nothing, for a time before the previous one's, a
  /// non-finite value, or after finish(). Samples at the same time are one log row: a second
  /// sample of a sensor at the same time replaces the first.
  bool push_fix(double t, double lat_deg, double lon_deg) noexcept {
    if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg) || !accept(t)) return false;
    grid_.begin_row(t, kCreateAll, [this] { return overflow(); });
    if (!grid_.has_plane()) set_origin(lat_deg, lon_deg);
    grid_.signal(kFix).add(t, lat_deg, lon_deg);
    return end_row(t);
  }
  /// A fix already in the plane (metres north and east of the origin).
  bool push_fix_in_plane(double t, double north_m, double east_m) noexcept {
    if (!std::isfinite(north_m) || !std::isfinite(east_m) || !accept(t)) return false;
    grid_.begin_row(t, kCreateAll, [this] { return overflow(); });
    grid_.signal(kFix).add(t, north_m, east_m, true);
    return end_row(t);
  }
  /// Compass heading, degrees clockwise from north (any turn: wrapped into [0, 360)).
  bool push_heading(double t, double heading_deg) noexcept {
    return push_value(kHeading, t, heading_deg, wrap_360(heading_deg));
  }
  bool push_sog(double t, double sog_mps) noexcept { return push_value(kSog, t, sog_mps, sog_mps); }
  /// Time has passed without a sample (a log row with other fields).
  bool advance_to(double t) noexcept {
    if (!accept(t)) return false;
    grid_.begin_row(t, kCreateAll, [this] { return overflow(); });
    return end_row(t);
  }

  /// The next finished grid step, in order of k; false when none is ready yet.
  bool pop(GridIncrements& out) noexcept {
    Ring& steps = grid_.steps();
    if (steps.empty() || !grid_.resolved(steps.front())) return false;
    const Step& step = steps[steps.front()];
    const auto& v = step.v;
    out.k = step.k;
    out.t_s = step.t - grid_.grid_t0();
    out.north_m = v[kNorthSlot];
    out.east_m = v[kEastSlot];
    out.heading_rad = v[kHeadingSlot] * kRadiansPerDegree;
    out.sog_mps = v[kSogSlot];
    out.held_north_m = v[kHeldNorthSlot];
    out.held_east_m = v[kHeldEastSlot];
    out.held_heading_rad = v[kHeldHeadingSlot] * kRadiansPerDegree;
    const grid::StepIncrements increments =
        rule_.next(step.k, out.north_m, out.east_m, out.heading_rad, v[kSogIntegralSlot]);
    out.dS_gps_difference_m = increments.dS_gps_difference_m;
    out.dS_sog_m = increments.dS_sog_m;
    out.dS_gps_along_heading_m = increments.dS_gps_along_heading_m;
    out.dtheta_rad = increments.dtheta_rad;
    out.dS_m = select_surge_increment(settings_.surge, out.dS_gps_difference_m,
                                      out.dS_gps_along_heading_m, out.dS_sog_m);
    steps.pop();
    return true;
  }

  /// The end of the data (replay's end of the log): every step is resolved; pop the rest.
  void finish() noexcept {
    finished_ = true;
    grid_.finish();
  }

  bool started() const noexcept { return grid_.started(); }
  /// The grid's first step time, on the samples' clock.
  double grid_t0() const noexcept { return grid_.grid_t0(); }
  std::int64_t gaps() const noexcept { return grid_.gaps(); }
  std::int64_t skipped_steps() const noexcept { return grid_.skipped_steps(); }
  /// Steps waiting (resolved or not).
  std::size_t pending() const noexcept { return static_cast<std::size_t>(grid_.steps().size()); }
  /// The store ran full (steps were not popped): the steps after it are not replay's.
  bool overflowed() const noexcept { return overflowed_; }
  const Settings& settings() const noexcept { return settings_; }

 private:
  enum Signal : int { kFix, kHeading, kSog, kSignals };
  enum Slot : int {
    kNorthSlot,
    kEastSlot,
    kHeadingSlot,  // degrees until pop()
    kSogSlot,
    kSogIntegralSlot,
    kHeldNorthSlot,
    kHeldEastSlot,
    kHeldHeadingSlot,
    kSlots
  };
  static constexpr std::int64_t kCreateAll = static_cast<std::int64_t>(Capacity);

  struct Step {
    double t = 0.0;
    std::int64_t k = 0;
    std::array<double, kSlots> v{};
  };
  /// A fixed ring over consecutive internal step numbers.
  class Ring {
   public:
    std::int64_t front() const noexcept { return front_; }
    std::int64_t end() const noexcept { return end_; }
    std::int64_t size() const noexcept { return end_ - front_; }
    bool empty() const noexcept { return front_ == end_; }
    bool full() const noexcept { return size() == static_cast<std::int64_t>(Capacity); }
    Step& operator[](std::int64_t i) noexcept { return steps_[index(i)]; }
    const Step& operator[](std::int64_t i) const noexcept { return steps_[index(i)]; }
    Step& push(double t, std::int64_t k) noexcept {
      Step& step = steps_[index(end_++)];
      step.t = t;
      step.k = k;
      step.v.fill(grid::kNaN);
      return step;
    }
    void pop() noexcept { ++front_; }

   private:
    static std::size_t index(std::int64_t i) noexcept {
      return static_cast<std::size_t>(i) & (Capacity - 1);
    }
    std::array<Step, Capacity> steps_{};
    std::int64_t front_ = 0, end_ = 0;
  };
  struct Unchecked {};

  static const Settings& checked(const Settings& s) {
    detail::throw_if_invalid(validate(s));
    return s;
  }
  IncrementBuilder(const Settings& s, Unchecked) noexcept
      : settings_(s),
        grid_(s.step_s, s.max_gap_s,
              grid::HeldLayout{kFix, kHeading, kHeldNorthSlot, kHeldEastSlot, kHeldHeadingSlot}) {
    grid_.signal(kFix).kind = grid::SignalKind::kPosition;
    grid_.signal(kFix).slot = kNorthSlot;
    grid_.signal(kHeading).kind = grid::SignalKind::kAngleDegrees;
    grid_.signal(kHeading).slot = kHeadingSlot;
    grid_.signal(kSog).kind = grid::SignalKind::kLinear;
    grid_.signal(kSog).slot = kSogSlot;
    grid_.signal(kSog).integral_slot = kSogIntegralSlot;
  }

  bool accept(double t) noexcept {
    if (finished_ || !std::isfinite(t) || (have_time_ && t < last_time_)) return false;
    have_time_ = true;
    last_time_ = t;
    return true;
  }
  bool push_value(Signal signal, double t, double raw, double value) noexcept {
    if (!std::isfinite(raw) || !accept(t)) return false;
    grid_.begin_row(t, kCreateAll, [this] { return overflow(); });
    grid_.signal(signal).add(t, value, 0.0);
    return end_row(t);
  }
  bool end_row(double t) noexcept {
    grid_.end_row(t);
    return true;
  }
  // Steps remain to be created but the store is full.
  bool overflow() noexcept {
    overflowed_ = true;
    return false;
  }

  Settings settings_;
  grid::StepGrid<Ring, kSignals> grid_;
  grid::IncrementRule rule_;
  bool have_time_ = false, finished_ = false, overflowed_ = false;
  double last_time_ = 0.0;
};

}  // namespace jaia_aie
