// Each fix's own uncertainty (navigation.fix_quality, log/log_sample.hpp): an RTK log written as
// NMEA keeps its centimetres through replay's smoother, where the one u-blox M8 budget for every
// fix blurred it; GST's σ overrides the quality's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "config/config.hpp"
#include "log_testing.hpp"
#include "nmea_testing.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"

namespace jaia_aie::test {
namespace {

namespace nf = nmea_fixture;
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

constexpr double kRadius = 25.0, kSpeed = 2.0, kFixSd = 0.01;  // m, m/s, m per axis
constexpr double kStart = 10 * 3600.0, kSeconds = 120.0;

/// The circle's true position (north, east) at t: from the origin, course ωt clockwise.
void circle(double t, double& north, double& east) {
  const double w = kSpeed / kRadius;
  north = kRadius * std::sin(w * t);
  east = kRadius * (1.0 - std::cos(w * t));
}

/// An RTK receiver (quality 4, white noise kFixSd per axis) and a dual-antenna heading on the
/// circle at 5 Hz; with `gst`, each epoch's GST gives σ = gst_sd. Its Doppler velocity carries
/// the u-blox class's 0.05 m/s per axis (the filter's sog_sd_mps), so that the track is not
/// given for free by a perfect velocity: the fixes' own σ decides how close it stays.
std::string rtk_log(const nf::StraightTrack& origin, bool gst = false, double gst_sd = 0.0) {
  std::mt19937_64 random(25), velocity_random(26);  // fixed seeds
  std::normal_distribution<double> noise(0.0, kFixSd), velocity_noise(0.0, 0.05);
  std::string log;
  for (int i = 0; i * 0.2 <= kSeconds + 1e-9; ++i) {
    const double t = 0.2 * i;
    double north = 0.0, east = 0.0;
    circle(t, north, east);
    const double n = north + noise(random);
    const double e = east + noise(random);
    const auto [lat, lon] = geodetic(origin.lat0, origin.lon0, n, e);
    const double course = std::fmod(kSpeed / kRadius * t / kDeg, 360.0);
    const double vn = kSpeed * std::cos(course * kDeg) + velocity_noise(velocity_random);
    const double ve = kSpeed * std::sin(course * kDeg) + velocity_noise(velocity_random);
    const double knots = std::hypot(vn, ve) * 3600.0 / 1852.0;
    const double measured_course = std::fmod(std::atan2(ve, vn) / kDeg + 360.0, 360.0);
    log += nf::gga(kStart + t, lat, lon, 4, 0.8);
    if (gst) log += nf::gst(kStart + t, gst_sd, gst_sd);
    log += nf::rmc(kStart + t, lat, lon, knots, measured_course, "071224");
    log += nf::hdt(course);
  }
  return log;
}

/// RMS [m] of the smoothed (or forward) track against the true circle at every fix time, after
/// the first 10 s (the start-up, before the heading and speed have settled).
double track_rms(const std::string& dir, const nf::StraightTrack& origin, const char* est) {
  const auto rows = read_csv(dir + "/navigation_samples.csv");
  const int t_col = column_index(rows[0], "t_s");
  const int lat_col = column_index(rows[0], std::string("lat_") + est + "_deg");
  const int lon_col = column_index(rows[0], std::string("lon_") + est + "_deg");
  double sum = 0.0;
  int count = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double t = std::stod(rows[r][static_cast<std::size_t>(t_col)]);
    const double fix_index = t / 0.2;
    if (t < 10.0 || std::fabs(fix_index - std::round(fix_index)) > 1e-6) continue;
    double north = 0.0, east = 0.0;
    circle(t, north, east);
    const auto [lat, lon] = geodetic(origin.lat0, origin.lon0, north, east);
    const double dn = (std::stod(rows[r][static_cast<std::size_t>(lat_col)]) - lat) * 111320.0;
    const double de = (std::stod(rows[r][static_cast<std::size_t>(lon_col)]) - lon) * 111320.0 *
                      std::cos(lat * kDeg);
    sum += dn * dn + de * de;
    ++count;
  }
  EXPECT_GT(count, 400);
  return std::sqrt(sum / count);
}

double replay_rms(const ScratchDir& dir, const std::string& name, const std::string& log,
                  const Config& config, const char* est = "smooth") {
  ReplayOptions options;
  options.log_path = dir.write(name + ".nmea", log);
  options.output_dir = dir.file(name);
  options.warnings = false;
  options.every_sample = true;
  run_replay(config, options);
  return track_rms(options.output_dir, nf::StraightTrack{}, est);
}

TEST(FixVariance, AnRtkLogKeepsItsCentimetres) {
  ScratchDir dir;
  const nf::StraightTrack origin;
  const std::string log = rtk_log(origin);
  // RTK fixed: σ 0.02 m, no GPS-bias state. Fixes of σ 1 cm per axis (1.4 cm in 2-D) at 5 Hz on
  // a smooth circle: the smoother averages several of them, so its error is below one fix's
  // 2-D error; 0.02 m leaves room for the motion model's curvature error between fixes.
  const double rtk = replay_rms(dir, "rtk", log, default_config());
  EXPECT_LT(rtk, 0.02) << rtk;
  // The u-blox M8 budget for every fix (1.49 m white + the 1.5 m GPS-bias state), as before
  // navigation.fix_quality: the fixes barely pull the track, which cuts the circle's corners.
  Config m8 = default_config();
  m8.navigation.fix_quality[4] = FixQualityRule{};
  const double blurred = replay_rms(dir, "m8", log, m8);
  EXPECT_GT(blurred, 3.0 * rtk) << "rtk " << rtk << " m, M8 budget " << blurred << " m";
}

double gps_mean_nis(const ScratchDir& dir, const std::string& name, const std::string& log,
                    const Config& config) {
  ReplayOptions options;
  options.log_path = dir.write(name + ".nmea", log);
  options.output_dir = dir.file(name);
  options.warnings = false;
  const ReplayResult result = run_replay(config, options);
  return result.summary["navigation"]["sensors"]["gps"]["mean_nis"].get<double>();
}

TEST(FixVariance, GstSigmaOverridesTheQualitysUnlessSwitchedOff) {
  ScratchDir dir;
  const nf::StraightTrack origin;
  // A receiver claiming σ 2 m in GST for its 1 cm fixes. Per axis the NIS is ν² / S with
  // E ν² ≈ σ_true² + P and S = σ² + P: with σ = 2 m (P of centimetres) it is ~1e-4 / 4, far
  // below 0.01; with the quality's 0.02 m (fix_sd_from_log off) it is of order one.
  const std::string log = rtk_log(origin, true, 2.0);
  EXPECT_LT(gps_mean_nis(dir, "gst", log, default_config()), 0.01);
  Config quality_only = default_config();
  quality_only.navigation.fix_sd_from_log = false;
  const double nis = gps_mean_nis(dir, "nogst", log, quality_only);
  EXPECT_GT(nis, 0.1);
  EXPECT_LT(nis, 10.0);
}

TEST(FixVariance, TheQualityTableIsConfiguredByNameAndChecked) {
  const Config c = parse_config(nlohmann::json::parse(R"({"navigation": {"fix_quality": {
      "rtk_fixed": {"sd_m": 0.05, "gps_bias": true}, "dead_reckoning": {"use": true}},
      "hdop_reference": 1.0}})"),
                                "quality.json");
  const NavigationConfig& n = c.navigation;
  EXPECT_EQ(n.fix_quality[4].sd_m, 0.05);
  EXPECT_TRUE(n.fix_quality[4].gps_bias);
  EXPECT_TRUE(n.fix_quality[6].use);
  EXPECT_FALSE(n.fix_quality[7].use);  // untouched: the default
  // fix_use: the quality's σ, its own (GST) σ first, HDOP scaling only of the quality's σ.
  EXPECT_EQ(fix_use(n, 4.0, kNoValue, 0.8).sd_m, 0.05);
  EXPECT_EQ(fix_use(n, 4.0, 0.01, 3.0).sd_m, 0.01);
  EXPECT_DOUBLE_EQ(fix_use(n, 1.0, kNoValue, 2.0).sd_m, 2.0 * kFixWhiteSdM);
  EXPECT_EQ(fix_use(n, kNoValue, kNoValue, kNoValue).sd_m, kFixWhiteSdM);  // no quality: autonomous
  EXPECT_FALSE(fix_use(n, 0.0, 0.01, 1.0).use);
  EXPECT_FALSE(fix_use(default_config().navigation, 6.0, kNoValue, 1.0).use);
  EXPECT_FALSE(fix_use(default_config().navigation, 4.0, kNoValue, 1.0).gps_bias);
  expect_navigation_value_refused("fix_quality", R"({"invalid": {"use": true}})",
                                  "fix_quality.invalid");
  expect_navigation_value_refused("fix_quality", R"({"rtk_float": {"sd_m": -1}})",
                                  "fix_quality.rtk_float.sd_m");
  expect_navigation_value_refused("hdop_reference", "0", "hdop_reference");
}

}  // namespace
}  // namespace jaia_aie::test
