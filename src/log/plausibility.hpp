#pragma once
// Plausibility checks on a CSV log's rows (one home; docs/formats.md, "Plausibility checks"):
// values that are well-formed and in range but plainly in the wrong unit, or sensors that stop.
// Each check has the figure that triggers it; a clear case is refused (InputError naming the
// likely cause and the configuration key that fixes it), a likely one is a warning. Bounded
// memory: a few counters and a fixed histogram, whatever the log's length.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "jaia_aie/tangent_plane.hpp"
#include "log/schema.hpp"

namespace jaia_aie::log {

/// Every warning of these checks starts with this (after "FILE: ").
inline constexpr const char* kPlausibilityPrefix = "plausibility: ";

class PlausibilityChecks {
 public:
  PlausibilityChecks(std::string file, const Config& config, bool time_in_us);

  /// One row: `t` its time in seconds (since the first row, after `units`), `value` its fields
  /// (after `units` and `commands`), `line` its line. Throws InputError when the time column's
  /// steps fit milliseconds or microseconds (decided within the first rows).
  void add_row(double t, const std::array<double, kFieldCount>& value, std::int64_t line);

  /// At the end of the log: throws InputError for a heading in radians; returns the warnings
  /// (each prefixed by kPlausibilityPrefix).
  std::vector<std::string> finish(std::int64_t line);

 private:
  struct Anchor {  // the start of a stretch of track
    bool set = false;
    double t = 0.0, north = 0.0, east = 0.0;
  };
  void check_time_steps(std::int64_t line);
  void add_fix(double t, double north, double east);
  void check_meridian_turn(double lat_deg, double lon_deg, std::int64_t line);

  std::string file_;
  const Config& config_;
  bool time_in_us_;
  bool time_unit_given_, heading_unit_given_, sog_unit_given_;
  // Time steps: the first rows' positive steps.
  std::vector<double> steps_;
  bool time_checked_ = false;
  double last_t_ = 0.0;
  bool have_t_ = false;
  // The navigation filter's plane, tangent at the first fix: the stretches are measured as the
  // filter will see them.
  bool have_origin_ = false;
  TangentPlane plane_;
  // Heading: range, and agreement with the track's course as degrees or as radians.
  std::int64_t headings_ = 0;
  double heading_min_ = 0.0, heading_max_ = 0.0, last_heading_ = 0.0;
  Anchor heading_anchor_;
  std::int64_t course_stretches_ = 0, agree_as_degrees_ = 0, agree_as_radians_ = 0;
  // SOG against the fixes' own speed: log-ratio histogram of the stretches.
  Anchor sog_anchor_;
  double sog_sum_ = 0.0;
  std::int64_t sog_count_ = 0;
  std::array<std::int64_t, 120> sog_ratio_bins_{};
  std::int64_t sog_stretches_ = 0;
  // A GPS that stops while the compass goes on.
  double first_t_ = 0.0, last_fix_t_ = 0.0, last_heading_t_ = 0.0;
  std::int64_t fixes_ = 0, last_fix_line_ = 0;
};

}  // namespace jaia_aie::log
