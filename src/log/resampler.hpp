#pragma once
// Resampling onto the uniform grid t_k = t_0 + k T (docs/algorithm.md §2; the rules themselves
// live in jaia_aie/step_grid.hpp, shared with the firmware's IncrementBuilder): linear
// interpolation between the two samples that bracket t_k within max_gap_s (angles along the shorter
// arc, positions in the tangent plane), sample-and-hold for the commands, and a held copy of the
// newest position and heading for the start of the tracks. The grid starts at the first row at
// which both a fix and a heading exist and ends at the last time with both.
//
// Memory stays bounded: the grid steps still waiting for a bracketing sample live in a ring
// (PendingSteps); when a sensor stops for longer than kMaxStepsInMemory steps, resolved steps
// wait in an anonymous temporary file (StepSpill) until the grid's span reaches them.
//
// Gaps cost nothing: when two consecutive rows are more than max_gap_s apart, no sample can be
// interpolated inside, and the grid steps strictly between them are skipped in O(1) (k jumps;
// counted in gaps() and skipped_steps()), so a time jump (a corrupt timestamp, a log paused for
// days) neither loops over millions of empty steps nor fills the disk.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "jaia_aie/step_grid.hpp"

namespace jaia_aie::log {

/// The values a grid step carries (angles still in degrees).
enum Value : int {
  kNorth,
  kEast,
  kHeadingDeg,
  kSogValue,
  kTrueNorth,
  kTrueEast,
  kTrueHeadingDeg,
  kTrueSpeedValue,
  kTrueThrustValue,
  kTrueTorqueValue,
  kThrottleValue,
  kRudderValue,
  kHeldNorth,
  kHeldEast,
  kHeldHeadingDeg,
  /// ∫ sog dt of the piecewise-linear interpolant from the first sog sample to the step [m]:
  /// the difference of two steps' values is T × the mean speed over the step, every sample
  /// inside it included (NaN where sog is not interpolated).
  kSogIntegral,
  kValueCount
};

/// The sampled signals, each filling its Value slot(s).
enum SignalId : int {
  kPositionSignal,      ///< lat/lon -> kNorth, kEast
  kHeadingSignal,       ///< degrees -> kHeadingDeg
  kSogSignal,           ///< -> kSogValue
  kTruePositionSignal,  ///< -> kTrueNorth, kTrueEast
  kTrueHeadingSignal,   ///< -> kTrueHeadingDeg
  kTrueSpeedSignal,
  kTrueThrustSignal,
  kTrueTorqueSignal,
  kThrottleSignal,  ///< sample-and-hold
  kRudderSignal,    ///< sample-and-hold
  kSignalCount
};

/// A grid step: its time on the log's relative clock and its values (NaN: none).
struct ResampledStep {
  double t = 0.0;
  std::int64_t k = 0;  ///< grid step number (t = t_0 + k T); not consecutive across a gap
  std::array<double, kValueCount> v{};
};

/// Resolved steps beyond the grid's known span, spilled to a temporary file (defined in the .cpp).
class StepSpill;

class Resampler {
 public:
  /// Called for each grid step, in order of k.
  using Emit = std::function<void(const ResampledStep& step, std::int64_t k)>;

  Resampler(double step_s, double max_gap_s, Emit emit);
  ~Resampler();
  Resampler(const Resampler&) = delete;
  Resampler& operator=(const Resampler&) = delete;

  /// A row at relative time t (non-decreasing); call before adding its samples.
  void begin_row(double t);
  /// The tangent plane's origin (the first usable fix); positions need it.
  void set_origin(double lat_deg, double lon_deg);
  bool has_origin() const { return grid_.has_plane(); }
  /// A sample of `signal` at the current row's time t: (value, unused) or (lat, lon).
  void add(SignalId signal, double t, double a, double b = 0.0);
  /// After a row's samples: starts the grid at this row once a fix and a heading exist (returns
  /// true on that row) and hands on the steps that are ready.
  bool end_row(double t);
  bool started() const { return grid_.started(); }
  double grid_t0() const { return grid_.grid_t0(); }
  /// At the end of the log (the grid started): resolves and hands on the remaining steps.
  void finish();
  /// Gaps between rows longer than max_gap_s met after the grid started, and the grid steps
  /// skipped inside them.
  std::int64_t gaps() const { return grid_.gaps(); }
  std::int64_t skipped_steps() const { return grid_.skipped_steps(); }

 private:
  /// A ring of pending grid steps indexed by an internal, consecutive number (the step's own k
  /// jumps across a gap); it grows, and StepSpill bounds it.
  class PendingSteps {
   public:
    PendingSteps() : steps_(16) {}
    std::int64_t front() const { return front_; }
    std::int64_t end() const { return end_; }
    bool empty() const { return front_ == end_; }
    bool full() const { return false; }
    ResampledStep& operator[](std::int64_t k) {
      return steps_[static_cast<std::size_t>(k) & (steps_.size() - 1)];
    }
    const ResampledStep& operator[](std::int64_t k) const {
      return steps_[static_cast<std::size_t>(k) & (steps_.size() - 1)];
    }
    ResampledStep& push(double t, std::int64_t k);
    void pop() { ++front_; }

   private:
    void grow();
    std::vector<ResampledStep> steps_;
    std::int64_t front_ = 0, end_ = 0;
  };

  void emit_ready();
  void drain_spill(double bound);

  Emit emit_;
  grid::StepGrid<PendingSteps, kSignalCount> grid_;
  std::unique_ptr<StepSpill> spill_;
};

}  // namespace jaia_aie::log
