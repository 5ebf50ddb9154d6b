#include "tune/heading_offset.hpp"

#include <algorithm>
#include <cmath>

#include "common/geodesy.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "tune/tuner.hpp"

namespace jaia_aie::tune {

namespace {

/// Circular median: the circular mean is the centre, and the median of the differences from it
/// (unwrapped around it) the answer; robust to a minority of runs astern (differences near 180°).
HeadingOffsetEstimate circular_median(std::vector<double> d, bool from_cog) {
  double s = 0.0, c = 0.0;
  for (double x : d) {
    s += std::sin(x * kRadiansPerDegree);
    c += std::cos(x * kRadiansPerDegree);
  }
  const double centre = std::atan2(s, c) / kRadiansPerDegree;
  for (double& x : d) x = angle_difference_deg(x, centre);
  auto middle = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), middle, d.end());
  HeadingOffsetEstimate out;
  out.offset_deg = angle_difference_deg(centre + *middle, 0.0);
  out.samples = static_cast<std::int64_t>(d.size());
  out.from_cog = from_cog;
  const double median = *middle;
  for (double& x : d) x = std::fabs(x - median);
  std::nth_element(d.begin(), middle, d.end());
  out.spread_deg = *middle;
  return out;
}

}  // namespace

std::optional<HeadingOffsetEstimate> estimate_heading_offset(
    const std::vector<LogSample>& samples) {
  // The newest heading and SOG at each sample; a comparison needs both within 0.5 s.
  constexpr double kStale = 0.5;
  double heading = 0.0, heading_t = -1e300, sog = 0.0, sog_t = -1e300;
  std::vector<double> from_cog;
  struct Fix {
    double t, lat, lon, heading;
  };
  std::vector<Fix> fixes;
  for (const LogSample& sample : samples) {
    std::visit(Overloaded{[&](const HeadingSample& s) {
                            heading = s.heading_deg;
                            heading_t = s.t_s;
                          },
                          [&](const SogSample& s) {
                            sog = s.sog_mps;
                            sog_t = s.t_s;
                          },
                          [&](const CogSample& s) {
                            if (s.t_s - heading_t <= kStale && s.t_s - sog_t <= kStale &&
                                sog >= kUnderWaySpeedMps)
                              from_cog.push_back(angle_difference_deg(s.cog_deg, heading));
                          },
                          [&](const FixSample& s) {
                            if (s.t_s - heading_t <= kStale)
                              fixes.push_back({s.t_s, s.latitude_deg, s.longitude_deg, heading});
                          },
                          [](const CommandSample&) {}},
               sample);
  }
  if (static_cast<std::int64_t>(from_cog.size()) >= kMinimumOffsetSamples)
    return circular_median(std::move(from_cog), true);
  // The course of the fixes over 2 s (a fix's noise is small against 1.6 m or more), against
  // the circular mean of the headings at its ends.
  constexpr double kBaseline = 2.0;
  std::vector<double> from_fixes;
  if (fixes.empty()) return std::nullopt;
  const LocalPlane plane(fixes.front().lat, fixes.front().lon);
  std::size_t j = 0;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    while (j < i && fixes[i].t - fixes[j + 1].t >= kBaseline) ++j;
    const double dt = fixes[i].t - fixes[j].t;
    if (dt < kBaseline || dt > 2.0 * kBaseline) continue;
    double n0 = 0.0, e0 = 0.0, n1 = 0.0, e1 = 0.0;
    plane.forward(fixes[j].lat, fixes[j].lon, n0, e0);
    plane.forward(fixes[i].lat, fixes[i].lon, n1, e1);
    if (std::hypot(n1 - n0, e1 - e0) < kUnderWaySpeedMps * dt) continue;
    const double course = std::atan2(e1 - e0, n1 - n0) / kRadiansPerDegree;
    const double mean_heading =
        fixes[j].heading + 0.5 * angle_difference_deg(fixes[i].heading, fixes[j].heading);
    from_fixes.push_back(angle_difference_deg(course, mean_heading));
  }
  if (static_cast<std::int64_t>(from_fixes.size()) < kMinimumOffsetSamples) return std::nullopt;
  return circular_median(std::move(from_fixes), false);
}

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
