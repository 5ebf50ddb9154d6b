// NMEA 0183 sentences: the checksum, the talker and id, and the fields of GGA, GNS, RMC, VTG, GST,
// HDT, THS, HDG, HDM and ZDA as IEC 61162-1 (NMEA 0183 v4.1) lays them out.
#include "log/nmea_sentence.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace jaia_aie::log::nmea {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;

/// A field that is not what its sentence defines: decode() turns it into kMalformed.
struct BadField {
  std::string what;
};

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// A decimal number filling the whole field; NaN for an empty field.
double number(std::string_view field, const char* what) {
  if (field.empty()) return kNaN;
  double value = kNaN;
  const char* first = field.data();
  if (*first == '+') ++first;
  const auto result = std::from_chars(first, field.data() + field.size(), value);
  if (result.ec != std::errc() || result.ptr != field.data() + field.size() ||
      !std::isfinite(value))
    throw BadField{std::string("'") + std::string(field) + "': expected " + what};
  return value;
}

/// An unsigned integer of exactly `digits` digits at the start of `field`.
int digits_at(std::string_view field, std::size_t at, std::size_t digits) {
  int value = 0;
  for (std::size_t i = at; i < at + digits; ++i) {
    if (i >= field.size() || field[i] < '0' || field[i] > '9') return -1;
    value = value * 10 + (field[i] - '0');
  }
  return value;
}

/// hhmmss[.s...] → µs since midnight; -1 for an empty field.
std::int64_t time_of_day(std::string_view field) {
  if (field.empty()) return -1;
  const int h = digits_at(field, 0, 2), m = digits_at(field, 2, 2), s = digits_at(field, 4, 2);
  if (h < 0 || m < 0 || s < 0 || h > 23 || m > 59 || s > 60 ||
      (field.size() > 6 && (field[6] != '.' || field.size() == 7)))
    throw BadField{"'" + std::string(field) + "': expected a UTC time hhmmss.ss"};
  std::int64_t micro = 0, scale = 100000;
  for (std::size_t i = 7; i < field.size(); ++i, scale /= 10) {
    if (field[i] < '0' || field[i] > '9')
      throw BadField{"'" + std::string(field) + "': expected a UTC time hhmmss.ss"};
    micro += (field[i] - '0') * scale;  // digits past the microsecond add 0
  }
  return ((h * 60 + m) * 60 + s) * std::int64_t{1000000} + micro;
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

std::int64_t date(std::int64_t year, int month, int day, std::string_view text) {
  static const int kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12 || day < 1 || day > kDays[month - 1] || year < 1980 || year > 2200)
    throw BadField{"'" + std::string(text) + "': expected a date"};
  return days_from_civil(year, month, day);
}

/// ddmmyy (RMC): years 80-99 are 1980-1999, 00-79 are 2000-2079 (GPS began in 1980).
std::int64_t rmc_date(std::string_view field) {
  if (field.empty()) return -1;
  const int d = digits_at(field, 0, 2), m = digits_at(field, 2, 2), y = digits_at(field, 4, 2);
  if (field.size() != 6 || d < 0 || m < 0 || y < 0)
    throw BadField{"'" + std::string(field) + "': expected a date ddmmyy"};
  return date(y >= 80 ? 1900 + y : 2000 + y, m, d, field);
}

/// (d)ddmm.mmmm and its hemisphere → signed degrees; NaN when both are empty.
double coordinate(std::string_view value, std::string_view hemisphere, int degree_digits) {
  const char positive = degree_digits == 2 ? 'N' : 'E', negative = degree_digits == 2 ? 'S' : 'W';
  if (value.empty() && hemisphere.empty()) return kNaN;
  const std::string expected =
      degree_digits == 2 ? "a latitude ddmm.mmmm and N or S" : "a longitude dddmm.mmmm and E or W";
  const int degrees = digits_at(value, 0, static_cast<std::size_t>(degree_digits));
  if (degrees < 0 || hemisphere.size() != 1 ||
      (hemisphere[0] != positive && hemisphere[0] != negative))
    throw BadField{"'" + std::string(value) + "," + std::string(hemisphere) + "': expected " +
                   expected};
  double minutes = kNaN;
  try {
    minutes = number(value.substr(static_cast<std::size_t>(degree_digits)), "minutes");
  } catch (const BadField&) {
    minutes = kNaN;  // worded below with the whole field
  }
  const double out = degrees + minutes / 60.0;
  if (!(minutes >= 0.0 && minutes < 60.0) || out > (degree_digits == 2 ? 90.0 : 180.0))
    throw BadField{"'" + std::string(value) + "': expected " + expected};
  return hemisphere[0] == negative ? -out : out;
}

double angle(std::string_view field, const char* what) {
  const double value = number(field, what);
  if (std::isfinite(value) && !(value >= 0.0 && value <= 360.0))
    throw BadField{"'" + std::string(field) + "': expected " + what + " from 0 to 360"};
  return value;
}

double non_negative(std::string_view field, const char* what) {
  const double value = number(field, what);
  if (std::isfinite(value) && value < 0.0)
    throw BadField{"'" + std::string(field) + "': expected " + what + " >= 0"};
  return value;
}

/// Half a unit of a number field's last decimal (0.5 for one without a decimal point).
double half_last_digit(std::string_view field) {
  const std::size_t point = field.find('.');
  const std::size_t decimals = point == std::string_view::npos ? 0 : field.size() - point - 1;
  return 0.5 * std::pow(10.0, -static_cast<double>(std::min<std::size_t>(decimals, 15)));
}

/// A speed in knots and a course from two fields, with their rounding.
void velocity(Sentence& s, std::string_view knots, std::string_view course) {
  s.sog_mps = non_negative(knots, "a speed in knots") * kMetresPerSecondPerKnot;
  s.cog_deg = angle(course, "a course");
  s.sog_rounding_mps = half_last_digit(knots) * kMetresPerSecondPerKnot;
  s.cog_rounding_deg = half_last_digit(course);
}

/// A signed east-positive angle from a magnitude and E/W; NaN when the magnitude is empty.
double east_positive(std::string_view magnitude, std::string_view side, const char* what) {
  const double value = non_negative(magnitude, what);
  if (!std::isfinite(value)) return kNaN;
  if (side != "E" && side != "W")
    throw BadField{"'" + std::string(side) + "': expected E or W after the " + what};
  return side == "W" ? -value : value;
}

/// GNS's mode characters (one per constellation; RMC's single one) → GGA's quality: the best.
double gns_quality(std::string_view mode) {
  static const char kOrder[] = "NEMSADPFR";  // worst to best
  static const double kQuality[] = {0, 6, 7, 8, 1, 2, 3, 5, 4};
  int best = -1;
  for (const char c : mode) {
    const char* at = std::strchr(kOrder, c);
    if (c == '\0' || at == nullptr)
      throw BadField{"'" + std::string(mode) +
                     "': expected mode letters (N, A, D, P, R, F, E, ...)"};
    best = std::max(best, static_cast<int>(at - kOrder));
  }
  return best < 0 ? kNaN : kQuality[best];
}

double require_quality(std::string_view field) {
  const double q = number(field, "a fix quality 0-8");
  if (!std::isfinite(q) || q < 0 || q > 8 || q != std::floor(q))
    throw BadField{"'" + std::string(field) + "': expected a fix quality 0-8"};
  return q;
}

void need(const std::vector<std::string_view>& f, std::size_t count) {
  if (f.size() < count)
    throw BadField{"expected at least " + std::to_string(count - 1) + " fields, got " +
                   std::to_string(f.size() - 1)};
}

void decode_fields(const std::vector<std::string_view>& f, Sentence& s) {
  switch (s.id) {
    case Id::kGga:
    case Id::kGns:
      need(f, 9);
      s.time_of_day_us = time_of_day(f[1]);
      s.lat_deg = coordinate(f[2], f[3], 2);
      s.lon_deg = coordinate(f[4], f[5], 3);
      s.quality = s.id == Id::kGga ? require_quality(f[6]) : gns_quality(f[6]);
      s.hdop = non_negative(f[8], "an HDOP");
      break;
    case Id::kRmc: {
      need(f, 10);
      s.time_of_day_us = time_of_day(f[1]);
      if (f[2] != "A" && f[2] != "V")
        throw BadField{"'" + std::string(f[2]) + "': expected A or V"};
      s.day = rmc_date(f[9]);
      if (f[2] == "V") break;  // the receiver says the fix and velocity are void
      s.lat_deg = coordinate(f[3], f[4], 2);
      s.lon_deg = coordinate(f[5], f[6], 3);
      velocity(s, f[7], f[8]);
      // NMEA 2.3's mode indicator (A autonomous, D differential, ...); without it a valid fix.
      s.quality = f.size() > 12 && !f[12].empty() ? gns_quality(f[12].substr(0, 1)) : 1.0;
      break;
    }
    case Id::kVtg:
      need(f, 5);
      if (f.size() >= 9 && f[2] == "T") {  // NMEA 2.0+: each value followed by its unit letter
        if (f.size() > 9 && f[9] == "N") break;  // mode N: not valid
        velocity(s, f[5], f[1]);
      } else {  // NMEA 1.5: true course, magnetic course, knots, km/h
        velocity(s, f[3], f[1]);
      }
      break;
    case Id::kGst: {
      need(f, 8);
      s.time_of_day_us = time_of_day(f[1]);
      const double sd_lat = non_negative(f[6], "a latitude σ in metres");
      const double sd_lon = non_negative(f[7], "a longitude σ in metres");
      const double sd = std::sqrt(0.5 * (sd_lat * sd_lat + sd_lon * sd_lon));
      s.fix_sd_m = sd > 0.0 ? sd : kNaN;  // 0 is no σ a fix can have
      break;
    }
    case Id::kHdt:
    case Id::kHdm:
      need(f, 2);
      s.heading_deg = angle(f[1], "a heading");
      s.heading_magnetic = s.id == Id::kHdm;
      break;
    case Id::kThs:
      need(f, 3);
      s.heading_deg = f[2] == "A" ? angle(f[1], "a heading") : kNaN;  // E, M, S, V: not measured
      break;
    case Id::kHdg: {
      need(f, 6);
      const double deviation = east_positive(f[2], f[3], "deviation");
      s.heading_deg = angle(f[1], "a heading");
      if (std::isfinite(deviation)) s.heading_deg += deviation;
      s.variation_deg = east_positive(f[4], f[5], "variation");
      s.heading_magnetic = true;
      break;
    }
    case Id::kZda: {
      need(f, 5);
      s.time_of_day_us = time_of_day(f[1]);
      const int d = digits_at(f[2], 0, 2), m = digits_at(f[3], 0, 2), y = digits_at(f[4], 0, 4);
      if (!f[2].empty() || !f[3].empty() || !f[4].empty()) {
        if (f[2].size() != 2 || f[3].size() != 2 || f[4].size() != 4 || d < 0 || m < 0 || y < 0)
          throw BadField{"expected the date as dd,mm,yyyy"};
        s.day = date(y, m, d, f[2]);
      }
      break;
    }
  }
}

bool id_of(std::string_view name, Id& id) {
  static const std::pair<const char*, Id> kIds[] = {
      {"GGA", Id::kGga}, {"GNS", Id::kGns}, {"RMC", Id::kRmc}, {"VTG", Id::kVtg},
      {"GST", Id::kGst}, {"HDT", Id::kHdt}, {"THS", Id::kThs}, {"HDG", Id::kHdg},
      {"HDM", Id::kHdm}, {"ZDA", Id::kZda}};
  for (const auto& [text, value] : kIds)
    if (name == text) {
      id = value;
      return true;
    }
  return false;
}

}  // namespace

Sentence decode(std::string_view line) {
  Sentence s;
  s.lat_deg = s.lon_deg = s.quality = s.hdop = s.fix_sd_m = s.sog_mps = s.cog_deg = s.heading_deg =
      s.variation_deg = kNaN;
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' '))
    line.remove_suffix(1);
  if (!line.empty() && line[0] == '!') {  // encapsulated (AIS VDM, ...): well-formed, not read
    s.verdict = Verdict::kUnknownId;
    s.reason = "an encapsulated sentence ('!'), which jaia-aie does not read";
    return s;
  }
  if (line.empty() || line[0] != '$') {
    s.reason = "expected a sentence beginning with '$'";
    return s;
  }
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos || star + 3 != line.size()) {
    s.verdict = Verdict::kBadChecksum;
    s.reason = "expected '*' and two hex digits of checksum at the end";
    return s;
  }
  const int high = hex_digit(line[star + 1]), low = hex_digit(line[star + 2]);
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
  if (high < 0 || low < 0 || sum != static_cast<unsigned>(high * 16 + low)) {
    char expected[3];
    std::snprintf(expected, sizeof expected, "%02X", sum);
    s.verdict = Verdict::kBadChecksum;
    s.reason = "checksum *" + std::string(line.substr(star + 1)) + ", expected *" + expected;
    return s;
  }
  std::vector<std::string_view> fields;
  const std::string_view body = line.substr(1, star - 1);
  for (std::size_t begin = 0;;) {
    const std::size_t comma = body.find(',', begin);
    fields.push_back(body.substr(begin, comma == std::string_view::npos ? comma : comma - begin));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  const std::string_view address = fields[0];
  // A talker (2 characters) and a sentence id (3); proprietary ones begin with 'P'.
  if (address.size() != 5 || address[0] == 'P' || !id_of(address.substr(2), s.id)) {
    s.verdict = Verdict::kUnknownId;
    s.reason = "sentence '" + std::string(address) + "' is not one jaia-aie reads";
    return s;
  }
  try {
    decode_fields(fields, s);
    s.verdict = Verdict::kDecoded;
  } catch (const BadField& bad) {
    s.verdict = Verdict::kMalformed;
    s.reason = std::string(address) + ": " + bad.what;
  }
  return s;
}

}  // namespace jaia_aie::log::nmea
