#pragma once
// Shortest round-trip formatting of doubles: the text reads back to the same double.
#include <string>

namespace jaia_aie {

/// Appends the shortest representation of `value` that parses back to it exactly
/// (std::to_chars); NaN and infinities are written as "nan", "inf", "-inf".
void append_shortest(std::string& out, double value);

std::string shortest(double value);

}  // namespace jaia_aie
