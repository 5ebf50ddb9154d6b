// Logs where longitude and north misbehave (issue 28): across the antimeridian (±180°) the grid
// is that of the same track anywhere else; near a pole, where the meridians turn by more than
// the plausibility layer's 0.5° within the track, the log is refused with the reason, whichever
// pole and direction, while a short track there and a long one at high latitude still read.
#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

/// A straight run of `length_m` metres along `course_deg` in the tangent plane at (lat0, lon0),
/// at 1 m/s: fixes at 5 Hz, a compass at 10 Hz reading the course.
std::string straight_run(double lat0, double lon0, double course_deg, double length_m) {
  std::string text = "time_s,lat_deg,lon_deg,gps_mode,heading_deg\n";
  const double c = course_deg * M_PI / 180.0;
  for (int i = 0; 0.1 * i <= length_m; ++i) {
    const double t = 0.1 * i;
    text += fixed(t, 1) + ",";
    if (i % 2 == 0) {
      const auto [lat, lon] = geodetic(lat0, lon0, t * std::cos(c), t * std::sin(c));
      text += fixed(lat, 10) + "," + fixed(lon, 10) + ",3,";
    } else {
      text += ",,,";
    }
    text += fixed(course_deg, 1) + "\n";
  }
  return text;
}

TEST(Antimeridian, ATrackAcrossItGivesTheGridOfTheSameTrackElsewhere) {
  ScratchDir dir;
  // 45 m west of 180° at 35° N, 120 m east: the longitude jumps from 180 to -180 on the way.
  const std::string across = straight_run(35.0, 179.9995, 90.0, 120.0);
  ASSERT_NE(across.find(",-179.99"), std::string::npos);
  LogSummary summary;
  const std::vector<GridStep> a =
      read_grid(dir.write("across.csv", across), default_config(), &summary);
  const std::vector<GridStep> b =
      read_grid(dir.write("elsewhere.csv", straight_run(35.0, 0.0, 90.0, 120.0)), default_config());
  EXPECT_TRUE(summary.warnings.empty()) << summary.warnings.front();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 100u);
  std::size_t fixes = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isnan(b[k].north_meas_m)) continue;
    ++fixes;
    // The fixes were written with 1e-10° (1 cm of longitude at 35°): the planes agree to that.
    EXPECT_NEAR(a[k].north_meas_m, b[k].north_meas_m, 0.02) << k;
    EXPECT_NEAR(a[k].east_meas_m, b[k].east_meas_m, 0.02) << k;
    EXPECT_EQ(a[k].heading_meas_rad, b[k].heading_meas_rad) << k;
  }
  EXPECT_GT(fixes, 100u);
  EXPECT_GT(a.back().east_meas_m, 100.0);  // east all along: no 40,000 km jump
}

void expect_refused_near_a_pole(const std::string& name, const std::string& log) {
  ScratchDir dir;
  const std::string path = dir.write(name, log);
  try {
    read_grid(path, default_config());
    FAIL() << name << ": expected a refusal";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("near a pole the meridians converge"), std::string::npos) << what;
    EXPECT_NE(what.find("whose north is turned by more than 0.5 deg from the first fix's"),
              std::string::npos)
        << what;
  }
}

TEST(NearAPole, ATrackWhoseNorthTurnsIsRefusedWithTheReason) {
  // At 89.9° a kilometre east turns north by about 5°; south, west and along a diagonal too.
  expect_refused_near_a_pole("north_east.csv", straight_run(89.9, 10.0, 90.0, 1000.0));
  expect_refused_near_a_pole("south_west.csv", straight_run(-89.95, -120.0, 270.0, 600.0));
  expect_refused_near_a_pole("diagonal.csv", straight_run(89.99, 170.0, 45.0, 300.0));
}

TEST(NearAPole, AShortTrackThereAndALongOneAtHighLatitudeRead) {
  ScratchDir dir;
  // 30 m at 89.9°: north turns by 0.15°. 10 km at 70°: 0.25°. Both within 0.5°, and read
  // whole: 30 s and 10,000 s at 1 m/s on the default grid (step_s 0.546 s) are 55 and 18,315
  // steps.
  EXPECT_GT(read_grid(dir.write("short.csv", straight_run(89.9, 0.0, 90.0, 30.0)), default_config())
                .size(),
            50u);
  EXPECT_GT(
      read_grid(dir.write("long.csv", straight_run(70.0, 20.0, 90.0, 10000.0)), default_config())
          .size(),
      18000u);
}

}  // namespace
}  // namespace jaia_aie::test
