#pragma once
// An NMEA 0183 fixture writer for the tests: sentences with checksums computed here (the XOR of
// the characters between '$' and '*', IEC 61162-1), and a boat's track as a receiver logs it.
#include <cmath>
#include <cstdio>
#include <string>

#include "log_testing.hpp"

namespace jaia_aie::test::nmea_fixture {

/// "$BODY*HH\r\n" with BODY's checksum.
inline std::string sentence(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
  return "$" + body + tail;
}

/// hhmmss.ss of a time of day in seconds (wrapped at midnight).
inline std::string time_field(double time_of_day_s) {
  const double t = std::fmod(time_of_day_s + 86400.0, 86400.0);
  const long long centi = std::llround(t * 100.0) % 8640000;
  char out[16];
  std::snprintf(out, sizeof out, "%02lld%02lld%02lld.%02lld", centi / 360000, centi / 6000 % 60,
                centi / 100 % 60, centi % 100);
  return out;
}

/// (d)ddmm.mmmmmmmm,H of a signed latitude (degree_digits 2) or longitude (3).
inline std::string coordinate_fields(double deg, int degree_digits) {
  const double a = std::fabs(deg);
  const int whole = static_cast<int>(a);
  char out[32];
  std::snprintf(out, sizeof out, "%0*d%011.8f,%c", degree_digits, whole, (a - whole) * 60.0,
                degree_digits == 2 ? (deg < 0 ? 'S' : 'N') : (deg < 0 ? 'W' : 'E'));
  return out;
}

inline std::string gga(double tod_s, double lat, double lon, int quality, double hdop = 0.9,
                       const std::string& talker = "GP") {
  return sentence(talker + "GGA," + time_field(tod_s) + "," + coordinate_fields(lat, 2) + "," +
                  coordinate_fields(lon, 3) + "," + std::to_string(quality) + ",16," +
                  fixed(hdop, 1) + ",3.4,M,-1.3,M,,");
}

/// RMC with SOG in knots, COG in degrees and the date ddmmyy.
inline std::string rmc(double tod_s, double lat, double lon, double sog_knots, double cog_deg,
                       const std::string& ddmmyy, const std::string& talker = "GP") {
  return sentence(talker + "RMC," + time_field(tod_s) + ",A," + coordinate_fields(lat, 2) + "," +
                  coordinate_fields(lon, 3) + "," + fixed(sog_knots, 3) + "," + fixed(cog_deg, 2) +
                  "," + ddmmyy + ",3.4,W,A");
}

inline std::string vtg(double cog_deg, double sog_knots, const std::string& talker = "GN") {
  return sentence(talker + "VTG," + fixed(cog_deg, 3) + ",T,,M," + fixed(sog_knots, 5) + ",N," +
                  fixed(sog_knots * 1.852, 5) + ",K,D");
}

inline std::string gst(double tod_s, double sd_lat_m, double sd_lon_m) {
  return sentence("GPGST," + time_field(tod_s) + ",0.02,0.03,0.02,45.0," + fixed(sd_lat_m, 4) +
                  "," + fixed(sd_lon_m, 4) + ",0.05");
}

inline std::string hdt(double heading_deg, const std::string& talker = "GN") {
  return sentence(talker + "HDT," + fixed(heading_deg, 4) + ",T");
}

/// HDG: the sensor's reading, its deviation and the variation (east positive; NaN: empty).
inline std::string hdg(double sensor_deg, double deviation_deg, double variation_deg) {
  const auto signed_field = [](double v) {
    return std::isnan(v) ? std::string(",") : fixed(std::fabs(v), 1) + (v < 0 ? ",W" : ",E");
  };
  return sentence("HCHDG," + fixed(sensor_deg, 1) + "," + signed_field(deviation_deg) + "," +
                  signed_field(variation_deg));
}

inline std::string hdm(double magnetic_deg) {
  return sentence("HCHDM," + fixed(magnetic_deg, 1) + ",M");
}

inline std::string ths(double heading_deg, char mode) {
  return sentence("GPTHS," + fixed(heading_deg, 2) + "," + std::string(1, mode));
}

/// A boat at `speed` m/s on a course of `course_deg` from (lat0, lon0): its position at t.
struct StraightTrack {
  double lat0 = 22.5, lon0 = 114.5, speed = 2.0, course_deg = 40.0;
  std::pair<double, double> at(double t) const {
    const double c = course_deg * kDeg;
    return geodetic(lat0, lon0, speed * t * std::cos(c), speed * t * std::sin(c));
  }
};

}  // namespace jaia_aie::test::nmea_fixture
