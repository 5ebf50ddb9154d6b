#include "log/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/tangent_plane.hpp"

namespace jaia_aie::log {

namespace {

// The time check: decided on the first fixes' steps (the GPS rate is the figure a unit mistake
// moves furthest from anything real: no receiver gives 200 fixes a second, or one a minute in
// a log a filter is meant for).
constexpr std::size_t kTimeStepsChecked = 100, kTimeStepsNeeded = 5;
constexpr double kSlowestFixStepS = 20.0;  // and 10 × max_gap_s: fixes further apart = ms?
constexpr double kFastestFixStepS = 5e-3;  // fixes closer than this in time_us = ms?

// The heading check: stretches of track of >= 5 m within 20 s; the course agrees with a
// heading within 30° (crab and compass error are well inside it; a boat whose compass is off
// its keel by more fails the radians test too, so it is never refused).
constexpr double kHeadingStretchM = 5.0, kStretchMaxS = 20.0, kAgreeDeg = 30.0;
constexpr std::int64_t kStretchesNeeded = 10, kHeadingsForWarning = 50;

// The SOG check: stretches of >= 10 m over >= 3 s at >= 0.5 m/s (the fixes' noise, ~2 m per
// stretch, stays well under a 1.94× mistake); the ratio's median from a histogram of ln ratio.
constexpr double kSogStretchM = 10.0, kSogStretchMinS = 3.0, kSogMinSpeedMps = 0.5;
constexpr double kRatioLow = 0.1, kRatioHigh = 10.0;
constexpr double kRatioPlausibleLow = 0.67, kRatioPlausibleHigh = 1.5;

// The GPS check: the compass goes on >= 30 s and >= 10 % of the log past the last fix.
constexpr double kTrailingCompassS = 30.0, kTrailingFraction = 0.1;

// The pole check: the navigation plane keeps the first fix's north, while a compass and the
// course over ground give each place's own; they differ by the meridians' convergence, which
// near a pole reaches degrees within a boat's range (at 89.9°, 1 km east: 5°). 0.5° is half the
// best compass's error (1-2.4° RMS on the real logs): beyond it the headings are wrong in a way
// the filter would take for a compass bias or a crab.
constexpr double kMaxMeridianTurnDeg = 0.5;

// A figure in a message: 3 significant digits (the checks' thresholds are not finer).
std::string figure(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string key_hint(const std::string& column, const std::string& unit) {
  return "set \"units\": {\"" + column + "\": \"" + unit +
         "\"} (docs/configuration.md, \"Foreign CSV logs\")";
}

}  // namespace

PlausibilityChecks::PlausibilityChecks(std::string file, const Config& config, bool time_in_us)
    : file_(std::move(file)),
      config_(config),
      time_in_us_(time_in_us),
      time_unit_given_(config.units.count(time_in_us ? "time_us" : "time_s") > 0),
      heading_unit_given_(config.units.count("heading_deg") > 0),
      sog_unit_given_(config.units.count("sog_mps") > 0) {}

void PlausibilityChecks::add_row(double t, const std::array<double, kFieldCount>& value,
                                 std::int64_t line) {
  if (!have_t_) first_t_ = t;
  have_t_ = true;
  last_t_ = t;
  const bool fix = std::isfinite(value[kLat]) && std::isfinite(value[kLon]);
  if (std::isfinite(value[kHeading])) {
    const double h = value[kHeading];
    heading_min_ = headings_ == 0 ? h : std::min(heading_min_, h);
    heading_max_ = headings_ == 0 ? h : std::max(heading_max_, h);
    ++headings_;
    last_heading_ = h;
    last_heading_t_ = t;
  }
  if (std::isfinite(value[kSog]) && sog_anchor_.set) {
    sog_sum_ += value[kSog];
    ++sog_count_;
  }
  if (!fix) return;
  if (fixes_ > 0 && t > last_fix_t_ && steps_.size() < kTimeStepsChecked)
    steps_.push_back(t - last_fix_t_);
  ++fixes_;
  last_fix_t_ = t;
  last_fix_line_ = line;
  if (!time_checked_ && steps_.size() >= kTimeStepsChecked) check_time_steps(line);
  if (!have_origin_) {
    have_origin_ = true;
    plane_ = TangentPlane(value[kLat], value[kLon]);
  }
  check_meridian_turn(value[kLat], value[kLon], line);
  double north = 0.0, east = 0.0;
  plane_.forward(value[kLat], value[kLon], north, east);
  add_fix(t, north, east);
}

// The angle between this fix's north and the first fix's, seen in the plane tangent at the first
// fix: local north (-sinφ cosλ, -sinφ sinλ, cosφ) on the origin's east and north axes. Its own
// formula, not the plane's: an angle between two directions, which geodetic latitude gives on
// the ellipsoid as on a sphere (no radius enters), where the plane maps positions.
void PlausibilityChecks::check_meridian_turn(double lat_deg, double lon_deg, std::int64_t line) {
  const double lat0 = plane_.origin_lat_deg(), lon0 = plane_.origin_lon_deg();
  const double phi = lat_deg * kPi<double> / 180.0, phi0 = lat0 * kPi<double> / 180.0;
  const double dlon = wrap_180(lon_deg - lon0) * kPi<double> / 180.0;
  const double east = -std::sin(phi) * std::sin(dlon);
  const double north =
      std::sin(phi) * std::sin(phi0) * std::cos(dlon) + std::cos(phi) * std::cos(phi0);
  const double turn_deg = std::atan2(east, north) * 180.0 / kPi<double>;
  if (std::fabs(turn_deg) <= kMaxMeridianTurnDeg) return;
  // The first fix beyond the limit is the one named: its turn is the limit, just.
  throw_input_error(
      file_, line, 0,
      "a fix at latitude " + shortest(lat_deg) + ", longitude " + shortest(lon_deg) +
          ", whose north is turned by more than " + figure(kMaxMeridianTurnDeg) +
          " deg from the first fix's (latitude " + shortest(lat0) + ", longitude " +
          shortest(lon0) +
          "): near a pole the meridians converge, so headings and courses over ground, each "
          "measured from its own place's north, no longer fit the one north of the navigation "
          "plane; jaia-aie does not replay tracks this close to a pole (a shorter piece of the "
          "log may fit)");
}

void PlausibilityChecks::add_fix(double t, double north, double east) {
  auto restart = [&](Anchor& anchor) { anchor = {true, t, north, east}; };
  auto distance = [&](const Anchor& anchor) {
    return std::hypot(north - anchor.north, east - anchor.east);
  };
  if (!heading_anchor_.set || t - heading_anchor_.t > kStretchMaxS) {
    restart(heading_anchor_);
  } else if (distance(heading_anchor_) >= kHeadingStretchM && headings_ > 0) {
    const double course = std::atan2(east - heading_anchor_.east, north - heading_anchor_.north) *
                          180.0 / kPi<double>;
    ++course_stretches_;
    if (std::fabs(angle_difference_deg(course, last_heading_)) < kAgreeDeg) ++agree_as_degrees_;
    if (std::fabs(angle_difference_deg(course, last_heading_ * 180.0 / kPi<double>)) < kAgreeDeg)
      ++agree_as_radians_;
    restart(heading_anchor_);
  }
  const double dt = t - sog_anchor_.t;
  if (!sog_anchor_.set || dt > kStretchMaxS) {
    restart(sog_anchor_);
    sog_sum_ = 0.0;
    sog_count_ = 0;
  } else if (dt >= kSogStretchMinS && distance(sog_anchor_) >= kSogStretchM) {
    const double fix_speed = distance(sog_anchor_) / dt;
    if (fix_speed >= kSogMinSpeedMps && sog_count_ > 0) {
      const double ratio = sog_sum_ / static_cast<double>(sog_count_) / fix_speed;
      const double x = std::log(ratio / kRatioLow) / std::log(kRatioHigh / kRatioLow);
      if (x >= 0.0 && x < 1.0) {
        ++sog_ratio_bins_[static_cast<std::size_t>(x * sog_ratio_bins_.size())];
        ++sog_stretches_;
      }
    }
    restart(sog_anchor_);
    sog_sum_ = 0.0;
    sog_count_ = 0;
  }
}

void PlausibilityChecks::check_time_steps(std::int64_t line) {
  time_checked_ = true;
  if (time_unit_given_ || steps_.size() < kTimeStepsNeeded) return;
  std::vector<double> sorted = steps_;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const std::string column = time_in_us_ ? "time_us" : "time_s";
  std::string unit, why;
  if (!time_in_us_ && median >= std::max(kSlowestFixStepS, 10.0 * config_.max_gap_s)) {
    unit = median < 2e4 ? "ms" : "us";
    const double as_unit = median * (unit == "ms" ? 1e-3 : 1e-6);
    why = "fixes are a median " + figure(median) + " s apart (as " + unit + ", " + figure(as_unit) +
          " s)";
  } else if (time_in_us_ && median < kFastestFixStepS) {
    const double logged = median * 1e6;  // the column's own step
    unit = logged < 10.0 ? "s" : "ms";
    why = "fixes are a median " + figure(logged) + " µs apart (" + figure(1.0 / median) +
          " fixes a second; as " + unit + ", " + figure(logged * (unit == "s" ? 1.0 : 1e-3)) +
          " s)";
  }
  if (unit.empty()) return;
  throw_input_error(file_, line, 0,
                    column + " looks like " +
                        (unit == "ms"   ? "milliseconds"
                         : unit == "us" ? "microseconds"
                                        : "seconds") +
                        ": its " + why + "; " + key_hint(column, unit));
}

std::vector<std::string> PlausibilityChecks::finish(std::int64_t line) {
  if (!time_checked_ && steps_.size() >= kTimeStepsNeeded) check_time_steps(line);
  std::vector<std::string> warnings;
  auto warn = [&](const std::string& what) { warnings.push_back(kPlausibilityPrefix + what); };

  // A heading in radians: every value within [-π, 2π] (as degrees, a boat pointing within 6°
  // of north all along), and the track's course agreeing with it as radians.
  const bool radian_range = headings_ > 0 && heading_min_ >= -kPi<double> - 1e-6 &&
                            heading_max_ <= 2.0 * kPi<double> + 1e-6 && !heading_unit_given_;
  const std::string range_text = "all " + std::to_string(headings_) +
                                 " values of heading_deg lie within " + figure(heading_min_) +
                                 ".." + figure(heading_max_);
  if (radian_range && course_stretches_ >= kStretchesNeeded &&
      2 * agree_as_radians_ >= course_stretches_ && agree_as_radians_ > 2 * agree_as_degrees_)
    throw_input_error(file_, line, 0,
                      "heading_deg looks like radians: " + range_text +
                          ", and the track's course agrees with "
                          "them as radians on " +
                          std::to_string(agree_as_radians_) + " of " +
                          std::to_string(course_stretches_) + " stretches of " +
                          shortest(kHeadingStretchM) + " m (within " + shortest(kAgreeDeg) +
                          "°), as degrees on " + std::to_string(agree_as_degrees_) + "; " +
                          key_hint("heading_deg", "rad"));
  if (radian_range && headings_ >= kHeadingsForWarning && heading_max_ - heading_min_ >= 1.0 &&
      2 * agree_as_degrees_ < course_stretches_ + (course_stretches_ == 0 ? 1 : 0))
    warn(range_text +
         " (as degrees, a boat pointing within 6° of north all along): if they are "
         "radians, " +
         key_hint("heading_deg", "rad"));

  // SOG against the fixes' own speed.
  if (sog_stretches_ >= kStretchesNeeded && !sog_unit_given_) {
    std::int64_t seen = 0;
    std::size_t bin = 0;
    while (bin + 1 < sog_ratio_bins_.size() && 2 * (seen + sog_ratio_bins_[bin]) < sog_stretches_)
      seen += sog_ratio_bins_[bin++];
    const double ratio = kRatioLow * std::pow(kRatioHigh / kRatioLow,
                                              (static_cast<double>(bin) + 0.5) /
                                                  static_cast<double>(sog_ratio_bins_.size()));
    if (ratio < kRatioPlausibleLow || ratio > kRatioPlausibleHigh) {
      const double knots = 3600.0 / 1852.0, km_per_hour = 3.6;
      std::string cause = "is it in another unit?";
      if (std::fabs(ratio / knots - 1.0) < 0.1)
        cause = "it is likely in knots (1.94×): " + key_hint("sog_mps", "knots");
      else if (std::fabs(ratio / km_per_hour - 1.0) < 0.1)
        cause = "it is likely in km/h (3.6×): " + key_hint("sog_mps", "km/h");
      warn("sog_mps is " + figure(ratio) + "× the fixes' own speed (median over " +
           std::to_string(sog_stretches_) + " stretches of >= " + shortest(kSogStretchM) +
           " m): " + cause);
    }
  }

  // A GPS that stops while the compass goes on: the grid ends with the last fix.
  const double trailing = last_heading_t_ - last_fix_t_;
  if (fixes_ > 0 && trailing >= kTrailingCompassS &&
      trailing >= kTrailingFraction * (last_t_ - first_t_))
    warn("the last fix is on line " + std::to_string(last_fix_line_) + ", " +
         shortest(std::round(trailing)) +
         " s before the last heading: the grid ends with the "
         "fixes, so the rest of the log is not used (did the GPS stop, or its column empty?)");
  return warnings;
}

}  // namespace jaia_aie::log
