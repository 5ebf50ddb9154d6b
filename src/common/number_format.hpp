#pragma once
// Number formatting for every text output: shortest round-trip and fixed-point forms.
#include <string>

namespace jaia_aie {

/// Appends the shortest representation of `value` that parses back to it exactly
/// (std::to_chars); NaN and infinities are written as "nan", "inf", "-inf".
void append_shortest(std::string& out, double value);

std::string shortest(double value);

/// Appends `value` with exactly `decimals` digits after the point (correctly rounded).
void append_fixed(std::string& out, double value, int decimals);

/// Three significant digits ("%.3g"): a warning's figures are for reading, the reports have them
/// in full.
std::string three_digits(double value);

}  // namespace jaia_aie
