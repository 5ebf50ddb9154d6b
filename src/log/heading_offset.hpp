#pragma once
// The compass's mounting offset from a log (docs/tuning.md, "The heading offset"): the circular
// median of course over ground minus heading while the vehicle is under way. It is the constant
// part of that difference (a compass or dual-antenna baseline not along the keel, and the mean
// crab of the log); the navigation filter's crab state is for the part that varies.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "common/geodesy.hpp"
#include "log/log_sample.hpp"

namespace jaia_aie {

/// Under way: speed over ground at least this [m/s] (COG from a drifting boat is noise).
inline constexpr double kUnderWaySpeedMps = 0.8;
/// The smallest estimate tune writes: a boat's mean crab is a few degrees, and a mounting error
/// of that size cannot be told from it; larger is a compass or antenna baseline off the keel.
inline constexpr double kMinimumAppliedOffsetDeg = 10.0;
/// The largest spread (median absolute deviation of course − heading) of an estimate tune writes:
/// a mounting offset is constant and a boat's crab varies by a few degrees (COG's own noise at
/// kUnderWaySpeedMps is ~4°); a wider spread is no constant offset (a drifting boat whose fixes'
/// noise makes its course: 90° on the RTK USV's station-keeping runs, 1.4–1.8° under way).
inline constexpr double kMaximumOffsetSpreadDeg = 15.0;
/// Fewest under-way comparisons an estimate needs (20 s at 5 Hz).
inline constexpr std::int64_t kMinimumOffsetSamples = 100;

struct HeadingOffsetEstimate {
  double offset_deg = 0.0;   ///< to add to the headings the samples carry, in (−180, 180]
  std::int64_t samples = 0;  ///< under-way comparisons it is the median of
  bool from_cog = false;     ///< COG samples (else the course of the fixes over 2 s)
  double spread_deg = 0.0;   ///< the comparisons' median absolute deviation from it
};

/// The comparisons of course and heading under way, sample by sample (in time order): replay's
/// navigation track feeds it as it reads, tune its recorded samples. Memory is bounded: past
/// kMaximumKeptComparisons of a kind, every other one kept is dropped and only every other new
/// one kept (an evenly thinned sample of the run, whose median is the run's to well within the
/// spread), so a day's log costs no more than a few hours'.
class HeadingOffsetComparisons {
 public:
  static constexpr std::size_t kMaximumKeptComparisons = 100000;

  void add(const LogSample& sample);
  /// The offset, from COG where the log has it (and SOG says under way), else from the course
  /// between fixes 2 s apart (under way by their distance); nullopt with fewer than
  /// kMinimumOffsetSamples comparisons.
  std::optional<HeadingOffsetEstimate> estimate() const;

 private:
  /// Comparisons of one kind, thinned evenly once there are too many.
  struct Kept {
    std::vector<double> values;
    std::int64_t seen = 0, stride = 1;
    void add(double value);
  };
  struct Fix {
    double t, north, east, heading;  ///< in the plane at the first fix with a heading
  };
  void add_fix(double t, double lat, double lon);

  // The newest heading and SOG; a comparison needs both within 0.5 s.
  double heading_ = 0.0, heading_t_ = -1e300, sog_ = 0.0, sog_t_ = -1e300;
  Kept from_cog_, from_fixes_;
  std::deque<Fix> window_;           ///< the fixes of the last 2 baselines (course over 2 s)
  std::optional<LocalPlane> plane_;  ///< at the first fix with a heading
};

/// Whether `offset` is one tune writes (and replay warns of): at least kMinimumAppliedOffsetDeg
/// and of a spread no wider than kMaximumOffsetSpreadDeg.
inline bool writable_heading_offset(const HeadingOffsetEstimate& offset) {
  return std::fabs(offset.offset_deg) >= kMinimumAppliedOffsetDeg &&
         offset.spread_deg <= kMaximumOffsetSpreadDeg;
}

/// HeadingOffsetComparisons over `samples` (in time order: TuneLog::samples).
std::optional<HeadingOffsetEstimate> estimate_heading_offset(const std::vector<LogSample>& samples);

}  // namespace jaia_aie
