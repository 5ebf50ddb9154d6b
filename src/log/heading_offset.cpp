#include "log/heading_offset.hpp"

#include <algorithm>
#include <cmath>

#include "common/geodesy.hpp"
#include "jaia_aie/angles.hpp"

namespace jaia_aie {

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

void HeadingOffsetComparisons::Kept::add(double value) {
  if (seen++ % stride != 0) return;
  values.push_back(value);
  if (values.size() < kMaximumKeptComparisons) return;
  std::size_t kept = 0;  // every other one: an even sample at twice the stride
  for (std::size_t i = 0; i < values.size(); i += 2) values[kept++] = values[i];
  values.resize(kept);
  stride *= 2;
}

void HeadingOffsetComparisons::add(const LogSample& sample) {
  constexpr double kStale = 0.5;
  std::visit(Overloaded{[&](const HeadingSample& s) {
                          heading_ = s.heading_deg;
                          heading_t_ = s.t_s;
                        },
                        [&](const SogSample& s) {
                          sog_ = s.sog_mps;
                          sog_t_ = s.t_s;
                        },
                        [&](const CogSample& s) {
                          if (s.t_s - heading_t_ <= kStale && s.t_s - sog_t_ <= kStale &&
                              sog_ >= kUnderWaySpeedMps)
                            from_cog_.add(angle_difference_deg(s.cog_deg, heading_));
                        },
                        [&](const FixSample& s) {
                          if (s.t_s - heading_t_ <= kStale)
                            add_fix(s.t_s, s.latitude_deg, s.longitude_deg);
                        },
                        [](const CommandSample&) {}},
             sample);
}

// The course of the fixes over 2 s (a fix's noise is small against 1.6 m or more), against the
// circular mean of the headings at its ends: the newest fix against the oldest of the window
// that is at least 2 s older, if that one is at most 4 s older. Only while COG has not given
// enough comparisons: estimate() takes COG's then, and these would cost a projection per fix.
void HeadingOffsetComparisons::add_fix(double t, double lat, double lon) {
  constexpr double kBaseline = 2.0;
  if (static_cast<std::int64_t>(from_cog_.values.size()) >= kMinimumOffsetSamples) return;
  if (!plane_) plane_.emplace(lat, lon);
  Fix fix{t, 0.0, 0.0, heading_};
  plane_->forward(lat, lon, fix.north, fix.east);
  window_.push_back(fix);
  while (window_.size() >= 2 && t - window_[1].t >= kBaseline) window_.pop_front();
  const Fix& first = window_.front();
  const double dt = t - first.t;
  if (dt < kBaseline || dt > 2.0 * kBaseline) return;
  const double dn = fix.north - first.north, de = fix.east - first.east;
  if (std::hypot(dn, de) < kUnderWaySpeedMps * dt) return;
  const double course = std::atan2(de, dn) / kRadiansPerDegree;
  const double mean_heading =
      first.heading + 0.5 * angle_difference_deg(fix.heading, first.heading);
  from_fixes_.add(angle_difference_deg(course, mean_heading));
}

std::optional<HeadingOffsetEstimate> HeadingOffsetComparisons::estimate() const {
  if (static_cast<std::int64_t>(from_cog_.values.size()) >= kMinimumOffsetSamples)
    return circular_median(from_cog_.values, true);
  if (static_cast<std::int64_t>(from_fixes_.values.size()) < kMinimumOffsetSamples)
    return std::nullopt;
  return circular_median(from_fixes_.values, false);
}

std::optional<HeadingOffsetEstimate> estimate_heading_offset(
    const std::vector<LogSample>& samples) {
  HeadingOffsetComparisons comparisons;
  for (const LogSample& sample : samples) comparisons.add(sample);
  return comparisons.estimate();
}

}  // namespace jaia_aie
