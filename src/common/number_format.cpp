#include "common/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace jaia_aie {

void append_shortest(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, static_cast<std::size_t>(result.ptr - buffer));
}

std::string shortest(double value) {
  std::string out;
  append_shortest(out, value);
  return out;
}

void append_fixed(std::string& out, double value, int decimals) {
  char buffer[400];  // 309 integer digits of DBL_MAX, the sign, the point and the decimals
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  out.append(buffer, static_cast<std::size_t>(result.ptr - buffer));
}

std::string three_digits(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace jaia_aie
