#pragma once
// What log_reader_test.cpp and log_reader_columns_test.cpp share: the origin, the tolerances
// and a hand-made log at two sensor rates.
#include <cmath>
#include <string>

#include "log_testing.hpp"

namespace jaia_aie::test {

inline constexpr double kLat0 = 42.0, kLon0 = -71.0;

// Positions come from LocalCartesian Reverse then Forward (round trip ≈ 1e-9 m) and are
// interpolated linearly, which is exact for the linear motions used here: 1e-6 m is far above
// round-off and far below any real error (a misplaced sample moves positions by decimetres).
inline constexpr double kPositionTolerance = 1e-6;
inline constexpr double kAngleTolerance =
    1e-9;  // degrees/radians: a few ulps of interpolated angles

/// Northward at `speed` m/s from (kLat0, kLon0); heading 10 + 2 t degrees; rows every 0.1 s
/// from 0 to `end_s`, a fix on every other row (5 Hz GPS, 10 Hz compass).
inline std::string interleaved_log(double end_s, double speed = 1.0) {
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  const int rows = static_cast<int>(std::lround(end_s / 0.1));
  for (int i = 0; i <= rows; ++i) {
    const double t = 0.1 * i;
    log += fixed(t, 3) + ",";
    if (i % 2 == 0) {
      const auto [lat, lon] = geodetic(kLat0, kLon0, speed * t, 0.0);
      log += fixed(lat, 12) + "," + fixed(lon, 12);
    } else {
      log += ",";
    }
    log += "," + fixed(10.0 + 2.0 * t, 6) + "\n";
  }
  return log;
}

}  // namespace jaia_aie::test
