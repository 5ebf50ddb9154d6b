#pragma once
// The units a foreign CSV log's column may be in (the `units` configuration key): for each
// canonical column that has a choice, the units accepted and the factor to the column's own
// unit (log/schema.hpp). Header-only, so that the configuration can check the key without
// linking the reader; docs/configuration.md, "Foreign CSV logs", lists them.
#include <string_view>
#include <utility>
#include <vector>

#include "log/schema.hpp"

namespace jaia_aie::log {

struct UnitChoice {
  const char* name;
  double to_canonical;  ///< the canonical value = the logged value × this
};

/// The columns with a choice of unit; the first choice is the canonical unit.
inline const std::vector<std::pair<Field, std::vector<UnitChoice>>>& unit_choices() {
  constexpr double kDegreesPerRadian = 57.29577951308232;
  // A knot is 1852 m per hour (international nautical mile); a km/h 1000 m per hour.
  constexpr double kKnot = 1852.0 / 3600.0, kKmPerHour = 1000.0 / 3600.0;
  static const std::vector<std::pair<Field, std::vector<UnitChoice>>> choices = {
      {kTimeS, {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}}},
      {kTimeUs, {{"us", 1.0}, {"ms", 1e3}, {"s", 1e6}}},
      {kHeading, {{"deg", 1.0}, {"rad", kDegreesPerRadian}}},
      {kCog, {{"deg", 1.0}, {"rad", kDegreesPerRadian}}},
      {kTrueHeading, {{"deg", 1.0}, {"rad", kDegreesPerRadian}}},
      {kSog, {{"m/s", 1.0}, {"knots", kKnot}, {"km/h", kKmPerHour}}},
      {kTrueSpeed, {{"m/s", 1.0}, {"knots", kKnot}, {"km/h", kKmPerHour}}},
  };
  return choices;
}

/// The choices for `field`; nullptr when its unit is fixed.
inline const std::vector<UnitChoice>* unit_choices_of(int field) {
  for (const auto& [f, choices] : unit_choices())
    if (f == field) return &choices;
  return nullptr;
}

/// The factor of unit `name` for `field`; 0 when it is not one of the field's choices.
inline double unit_factor(int field, std::string_view name) {
  if (const auto* choices = unit_choices_of(field))
    for (const UnitChoice& choice : *choices)
      if (name == choice.name) return choice.to_canonical;
  return 0.0;
}

}  // namespace jaia_aie::log
