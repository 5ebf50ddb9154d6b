// The header-only tangent plane (jaia_aie/tangent_plane.hpp) against GeographicLib's
// LocalCartesian, the independent reference, over ±20 km at latitudes 0, 42, 70 and 89.9°.
#include <gtest/gtest.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <random>
#include <string>

#include "common/geodesy.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/tangent_plane.hpp"

namespace jaia_aie::test {
namespace {

// Both compute geodetic → ECEF → ENU in double. GeographicLib subtracts two Earth-sized ECEF
// vectors (ulp ≈ 1e-9 m at 6.4e6 m), so the two agree to a few 1e-9 m; 1e-6 m leaves room for
// its trigonometry while catching any error in the formulas (a wrong e² term is metres off at
// 20 km, a sign error kilometres).
constexpr double kAgreementM = 1e-6;
// The round trip is closed form both ways: ~1e-14° in practice. 1e-9° (0.1 mm) is the brief's
// bound. Longitude is compared as an arc (× cos φ): near the pole a degree of longitude is a
// short distance and longitude itself is undefined at the pole.
constexpr double kRoundTripDeg = 1e-9;

struct Origin {
  double lat, lon;
};

class TangentPlaneAgainstGeographicLib : public ::testing::TestWithParam<Origin> {};

TEST_P(TangentPlaneAgainstGeographicLib, ForwardReverseAndRoundTrip) {
  const Origin origin = GetParam();
  const TangentPlane plane(origin.lat, origin.lon);
  const GeographicLib::LocalCartesian reference(origin.lat, origin.lon, 0.0,
                                                GeographicLib::Geocentric::WGS84());
  int points = 0;
  for (double north = -20000.0; north <= 20000.0; north += 2500.0) {
    for (double east = -20000.0; east <= 20000.0; east += 2500.0) {
      // A point of the ellipsoid: reverse, checked by the reference's forward.
      double lat = 0.0, lon = 0.0;
      ASSERT_TRUE(plane.reverse(north, east, lat, lon)) << north << ' ' << east;
      double ref_east = 0.0, ref_north = 0.0, ref_up = 0.0;
      reference.Forward(lat, lon, 0.0, ref_east, ref_north, ref_up);
      EXPECT_NEAR(ref_north, north, kAgreementM) << lat << ' ' << lon;
      EXPECT_NEAR(ref_east, east, kAgreementM) << lat << ' ' << lon;
      // Forward against the reference's forward.
      double n = 0.0, e = 0.0;
      plane.forward(lat, lon, n, e);
      EXPECT_NEAR(n, ref_north, kAgreementM);
      EXPECT_NEAR(e, ref_east, kAgreementM);
      // Round trip in degrees.
      double lat2 = 0.0, lon2 = 0.0;
      ASSERT_TRUE(plane.reverse(n, e, lat2, lon2));
      EXPECT_NEAR(lat2, lat, kRoundTripDeg);
      EXPECT_NEAR(angle_difference_deg(lon2, lon) * std::cos(lat * kRadiansPerDegree), 0.0,
                  kRoundTripDeg);
      ++points;
    }
  }
  EXPECT_EQ(points, 17 * 17);
}

std::string origin_name(const ::testing::TestParamInfo<Origin>& param) {
  static const char* const kNames[] = {"Equator", "Lat42", "Lat70", "Lat89_9", "Antimeridian"};
  return kNames[param.index];
}

INSTANTIATE_TEST_SUITE_P(Latitudes, TangentPlaneAgainstGeographicLib,
                         ::testing::Values(Origin{0.0, 0.0}, Origin{42.0, -71.0},
                                           Origin{70.0, 25.0}, Origin{89.9, 135.0},
                                           Origin{-42.0, 179.9}),
                         origin_name);

TEST(TangentPlane, OriginAndAntimeridian) {
  const TangentPlane plane(-42.0, 179.9);
  double north = 1.0, east = 1.0;
  plane.forward(-42.0, 179.9, north, east);
  // At the origin every term cancels in exact arithmetic; what is left is the rounding of
  // Earth-radius-sized intermediates (6.4e6 m × 2.2e-16 ≈ 1.4e-9 m per operation). GCC's
  // evaluation happens to give exactly 0, clang's 6e-13 m.
  EXPECT_NEAR(north, 0.0, 2e-9);
  EXPECT_NEAR(east, 0.0, 2e-9);
  // 20 km east of 179.9° crosses the antimeridian: the longitude comes back in [-180, 180].
  double lat = 0.0, lon = 0.0;
  ASSERT_TRUE(plane.reverse(0.0, 20000.0, lat, lon));
  EXPECT_LT(lon, -179.0);
  plane.forward(lat, lon, north, east);
  EXPECT_NEAR(east, 20000.0, kAgreementM);
  EXPECT_NEAR(north, 0.0, kAgreementM);
}

TEST(TangentPlane, ReverseRefusesWhatNoPointProjectsTo) {
  const TangentPlane plane(42.0, -71.0);
  double lat = 7.0, lon = 8.0;
  EXPECT_FALSE(plane.reverse(2.0e7, 0.0, lat, lon));  // beyond the Earth's radius
  EXPECT_FALSE(plane.reverse(std::nan(""), 0.0, lat, lon));
  EXPECT_EQ(lat, 7.0);  // untouched
  EXPECT_EQ(lon, 8.0);
  // Replay's LocalPlane reports NaN there instead.
  const LocalPlane local(42.0, -71.0);
  local.reverse(2.0e7, 0.0, lat, lon);
  EXPECT_TRUE(std::isnan(lat) && std::isnan(lon));
}

// angle_difference_deg (jaia_aie/angles.hpp, the one helper the plane's longitude, the grid's
// heading interpolation, the log checks, tune and identify use): the turn is (a - b) plus a whole
// number of turns, in (-180, 180], and for headings in [0, 360) it has the bits of the
// hand-written "±360 once" rule it replaced (both are exact: remainder() is, and so is d ∓ 360
// for 180 < |d| < 720 by Sterbenz's lemma), so replay's outputs keep their bits.
TEST(AngleDifference, IsTheShorterTurnWithTheBitsOfTheOneTurnRule) {
  EXPECT_EQ(angle_difference_deg(0.0, 180.0), 180.0);  // half a turn: +180, as wrap_pi gives +π
  EXPECT_EQ(angle_difference_deg(180.0, 0.0), 180.0);
  EXPECT_EQ(angle_difference_deg(1.0, 359.0), 2.0);
  EXPECT_EQ(angle_difference_deg(359.0, 1.0), -2.0);
  EXPECT_EQ(angle_difference_deg(-170.0, 170.0), 20.0);
  EXPECT_EQ(angle_difference_deg(725.0, 0.0), 5.0);  // more than one turn
  std::mt19937_64 random(20261223);
  std::uniform_real_distribution<double> heading(0.0, 360.0);
  for (int i = 0; i < 100000; ++i) {
    const double to = heading(random), from = heading(random);
    const double turn = angle_difference_deg(to, from);
    ASSERT_TRUE(turn > -180.0 && turn <= 180.0) << to << " " << from;
    double one_turn_rule = to - from;
    if (one_turn_rule > 180.0) one_turn_rule -= 360.0;
    if (one_turn_rule <= -180.0) one_turn_rule += 360.0;
    ASSERT_EQ(turn, one_turn_rule) << to << " " << from;
    EXPECT_EQ(angle_difference_rad(to * kRadiansPerDegree, from * kRadiansPerDegree),
              wrap_pi(to * kRadiansPerDegree - from * kRadiansPerDegree));
  }
}

// A step's signed length: its sign is that of the step's component along the heading halfway
// along it (the shorter turn, also across ±π), its size the plain distance.
TEST(SignedPlaneDistance, IsNegativeAsternOfTheMidStepHeading) {
  const double pi = kPi<double>;
  EXPECT_DOUBLE_EQ(signed_plane_distance(3.0, 4.0, 0.0, 0.0), 5.0);           // ahead, north
  EXPECT_DOUBLE_EQ(signed_plane_distance(-3.0, -4.0, 0.0, 0.0), -5.0);        // astern
  EXPECT_DOUBLE_EQ(signed_plane_distance(0.0, -2.0, -pi / 2, -pi / 2), 2.0);  // heading west
  // From 179° to −179°: halfway is 180° (south), not 0°, so a step south is ahead.
  const double deg = kRadiansPerDegree;
  EXPECT_DOUBLE_EQ(signed_plane_distance(-1.0, 0.0, 179.0 * deg, -179.0 * deg), 1.0);
  EXPECT_DOUBLE_EQ(signed_plane_distance(1.0, 0.0, 179.0 * deg, -179.0 * deg), -1.0);
  // A heading turned by 100° within the step: halfway (50°) decides, not either end.
  EXPECT_GT(signed_plane_distance(std::cos(50.0 * deg), std::sin(50.0 * deg), 0.0, 100.0 * deg),
            0.0);
  // No heading: the distance, as before headings were known.
  EXPECT_DOUBLE_EQ(signed_plane_distance(-3.0, -4.0, std::nan(""), 0.0), 5.0);
  EXPECT_DOUBLE_EQ(mid_angle_rad(179.0 * deg, -179.0 * deg), 180.0 * deg);
}

}  // namespace
}  // namespace jaia_aie::test
