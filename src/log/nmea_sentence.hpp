#pragma once
// One NMEA 0183 sentence (IEC 61162-1), checked and decoded into what the log reader uses: the
// epoch grouping and the clock are nmea_source.cpp's (docs/formats.md, "NMEA 0183").
#include <cstdint>
#include <string>
#include <string_view>

namespace jaia_aie::log::nmea {

/// Why a line is not a usable sentence (Sentence::reason words it).
enum class Verdict {
  kDecoded,      ///< a sentence the reader uses, decoded
  kUnknownId,    ///< a well-formed sentence of an id the reader does not use (GSV, GSA, TXT, ...)
  kNotSentence,  ///< no '$', or no talker and id
  kBadChecksum,  ///< no '*hh' checksum, or one that does not match
  kMalformed,    ///< a field that is not what its sentence defines
};

enum class Id { kGga, kGns, kRmc, kVtg, kGst, kHdt, kThs, kHdg, kHdm, kZda };

/// A decoded sentence. NaN (or a negative time) where the sentence leaves a field empty or the
/// receiver says it is not valid.
struct Sentence {
  Verdict verdict = Verdict::kNotSentence;
  Id id = Id::kGga;
  std::string reason;  ///< for a verdict other than kDecoded: what was expected
  /// UTC time of day [µs] (GGA, GNS, RMC, GST, ZDA); -1: none.
  std::int64_t time_of_day_us = -1;
  /// Days since 1970-01-01 of the UTC date (RMC, ZDA); -1: none.
  std::int64_t day = -1;
  double lat_deg, lon_deg;
  /// GGA's fix quality (GNS's mode and RMC's status mapped onto it): 0 invalid, 1 autonomous,
  /// 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 dead reckoning, 7 manual, 8 simulation.
  double quality;
  double hdop;
  double fix_sd_m;  ///< GST: √((σ_lat² + σ_lon²) / 2), the σ per axis
  double sog_mps, cog_deg;
  /// Half a unit of the last decimal the speed and course fields give (RMC, VTG): what two
  /// sentences of one epoch may differ by through rounding alone.
  double sog_rounding_mps = 0.0, cog_rounding_deg = 0.0;
  /// HDT, THS: true heading; HDG, HDM: magnetic (HDG's deviation applied), in degrees.
  double heading_deg;
  bool heading_magnetic = false;
  double variation_deg;  ///< HDG's magnetic variation, east positive (NaN: not given)
};

/// Decodes one line (its end-of-line characters removed).
Sentence decode(std::string_view line);

}  // namespace jaia_aie::log::nmea
