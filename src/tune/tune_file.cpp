// What `jaia-aie tune` and Python's `tune` do with a log file (tuner.hpp, tune_file): the heading
// offset first (log/heading_offset.hpp), the log read again with it, then tune().
#include <cmath>
#include <string>

#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "log/heading_offset.hpp"
#include "tune/tuner.hpp"

namespace jaia_aie::tune {

TuneResult tune_file(const std::string& path, const Config& base, const TuneOptions& options,
                     LogReadOptions read_options) {
  TuneLog log = load_tune_log(path, base, read_options);
  // The offset first: it changes the headings every other stage reads.
  Config start = base;
  const std::optional<HeadingOffsetEstimate> offset = estimate_heading_offset(log.samples);
  std::string note;
  bool off_keel = false;  // a constant offset found and not applied
  if (!offset) {
    note = "fewer than " + std::to_string(kMinimumOffsetSamples) +
           " comparisons of course and heading under way (speed >= " + shortest(kUnderWaySpeedMps) +
           " m/s)";
  } else if (std::fabs(offset->offset_deg) < kMinimumAppliedOffsetDeg) {
    note = "below " + shortest(kMinimumAppliedOffsetDeg) +
           " deg: a crab of this size is not told from a mounting offset; set "
           "navigation.heading_offset_deg by hand if the compass is known to be off";
  } else if (offset->spread_deg > kMaximumOffsetSpreadDeg) {
    note = "course and heading disagree by a median of ";
    append_fixed(note, offset->spread_deg, 1);  // a message: the exact value is spread_deg
    note += " deg around the estimate (more than " + shortest(kMaximumOffsetSpreadDeg) +
            "): no constant offset, so none is written (a drifting boat's course is not its "
            "heading)";
  } else if (path == "-") {
    note = "the log came from standard input and cannot be read again with the offset";
    off_keel = true;
  } else {
    start.navigation.heading_offset_deg =
        angle_difference_deg(base.navigation.heading_offset_deg + offset->offset_deg, 0.0);
    read_options.warnings = false;  // said on the first reading
    read_options.progress = false;
    log = load_tune_log(path, start, read_options);
  }
  TuneOptions tune_options = options;
  tune_options.heading_off_keel = off_keel;
  TuneResult result = tune(log, start, tune_options);
  result.heading_offset = offset;
  result.heading_offset_applied = offset && note.empty();
  result.heading_offset_note = note;
  return result;
}

}  // namespace jaia_aie::tune
