// The log reader and resampler (src/log/) on hand-made logs.
#include "log/log_reader.hpp"
#include "jaia_aie/angles.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "common/errors.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

constexpr double kLat0 = 42.0, kLon0 = -71.0;

// Positions come from LocalCartesian Reverse then Forward (round trip ≈ 1e-9 m) and are
// interpolated linearly, which is exact for the linear motions used here: 1e-6 m is far above
// round-off and far below any real error (a misplaced sample moves positions by decimetres).
constexpr double kPositionTolerance = 1e-6;
constexpr double kAngleTolerance = 1e-9;  // degrees/radians: a few ulps of interpolated angles

/// Northward at `speed` m/s from (kLat0, kLon0); heading 10 + 2 t degrees; rows every 0.1 s
/// from 0 to `end_s`, a fix on every other row (5 Hz GPS, 10 Hz compass).
std::string interleaved_log(double end_s, double speed = 1.0) {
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

TEST(Grid, InterleavedRatesAreResampledOntoTheGrid) {
  ScratchDir dir;
  LogSummary summary;
  const auto steps =
      read_grid(dir.write("log.csv", interleaved_log(10.0)), default_config(), &summary);
  // Grid 0, 0.546, ..., 9.828 (the last time with both a fix and a heading is 10.0).
  ASSERT_EQ(steps.size(), 19u);
  EXPECT_EQ(summary.grid_steps, 19);
  EXPECT_EQ(summary.rows, 101);
  EXPECT_EQ(summary.fixes, 51);
  EXPECT_EQ(summary.headings, 101);
  EXPECT_EQ(summary.format, "native");
  EXPECT_EQ(summary.time_column, "time_s");
  EXPECT_DOUBLE_EQ(summary.origin_lat_deg, kLat0);
  for (const GridStep& g : steps) {
    const double t = 0.546 * static_cast<double>(g.k);
    EXPECT_NEAR(g.t_s, t, 1e-12);
    EXPECT_NEAR(g.north_meas_m, t, kPositionTolerance) << g.k;
    EXPECT_NEAR(g.east_meas_m, 0.0, kPositionTolerance) << g.k;
    EXPECT_NEAR(g.heading_meas_rad, (10.0 + 2.0 * t) * kDeg, kAngleTolerance) << g.k;
    EXPECT_TRUE(std::isnan(g.throttle_pct) && std::isnan(g.rudder_pct) && std::isnan(g.sog_mps));
    EXPECT_TRUE(std::isnan(g.true_north_m) && std::isnan(g.true_heading_rad));
    if (g.k == 0) {
      EXPECT_TRUE(std::isnan(g.dS_meas_m));
      EXPECT_TRUE(std::isnan(g.dtheta_meas_rad));
    } else {
      EXPECT_NEAR(g.dS_meas_m, 0.546, kPositionTolerance) << g.k;
      EXPECT_NEAR(g.dtheta_meas_rad, 2.0 * 0.546 * kDeg, kAngleTolerance) << g.k;
    }
  }
}

TEST(Grid, GapsLongerThanMaxGapHaveNoMeasurement) {
  // Fixes every 0.2 s except none in (3, 6) (a 3 s gap) and none in (7, 9) (exactly 2 s).
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.2 * i;
    const bool fix = !(t > 3.0 + 1e-9 && t < 6.0 - 1e-9) && !(t > 7.0 + 1e-9 && t < 9.0 - 1e-9);
    log += fixed(t, 3) + ",";
    if (fix) {
      const auto [lat, lon] = geodetic(kLat0, kLon0, t, 0.0);
      log += fixed(lat) + "," + fixed(lon);
    } else {
      log += ",";
    }
    log += ",45\n";
  }
  ScratchDir dir;
  Config config = default_config();
  config.step_s = 0.5;
  LogSummary summary;
  const auto steps = read_grid(dir.write("gap.csv", log), config, &summary);
  ASSERT_EQ(steps.size(), 21u);
  std::int64_t without_position = 0;
  for (const GridStep& g : steps) {
    const bool in_long_gap = g.t_s > 3.0 && g.t_s < 6.0;
    EXPECT_NEAR(g.heading_meas_rad, 45.0 * kDeg, kAngleTolerance);  // the compass has no gap
    if (in_long_gap) {
      EXPECT_TRUE(std::isnan(g.north_meas_m)) << g.t_s;
      EXPECT_TRUE(std::isnan(g.dS_meas_m)) << g.t_s;
      ++without_position;
    } else {
      EXPECT_NEAR(g.north_meas_m, g.t_s, kPositionTolerance) << g.t_s;  // incl. the 2 s gap
    }
    if (g.k > 0) {
      EXPECT_NEAR(g.dtheta_meas_rad, 0.0, kAngleTolerance);
    }
  }
  EXPECT_EQ(without_position, 5);  // 3.5, 4, 4.5, 5, 5.5
  // dS needs both ends: steps 3.5..6.0 (6 steps) and k = 0.
  EXPECT_EQ(summary.steps_without_surge_measurement, 7);
  EXPECT_EQ(summary.steps_without_heading_measurement, 1);
}

std::string two_heading_log(double from_deg, double to_deg) {
  const auto [lat, lon] = geodetic(kLat0, kLon0, 0.0, 0.0);
  return "time_s,lat_deg,lon_deg,heading_deg,true_lat_deg,true_lon_deg,true_heading_deg\n0," +
         fixed(lat) + "," + fixed(lon) + "," + fixed(from_deg, 3) + "," + fixed(lat) + "," +
         fixed(lon) + "," + fixed(from_deg, 3) + "\n1," + fixed(lat) + "," + fixed(lon) + "," +
         fixed(to_deg, 3) + "," + fixed(lat) + "," + fixed(lon) + "," + fixed(to_deg, 3) + "\n";
}

TEST(Grid, HeadingInterpolatesAlongTheShorterArcAcrossNorth) {
  Config config = default_config();
  config.step_s = 0.25;
  ScratchDir dir;
  {  // 350 -> 10: clockwise through north.
    const auto steps = read_grid(dir.write("cw.csv", two_heading_log(350.0, 10.0)), config);
    ASSERT_EQ(steps.size(), 5u);
    const double expected[] = {350.0, 355.0, 0.0, 5.0, 10.0};
    for (const GridStep& g : steps) {
      EXPECT_NEAR(g.heading_meas_rad, expected[g.k] * kDeg, kAngleTolerance) << g.k;
      EXPECT_NEAR(g.true_heading_rad, expected[g.k] * kDeg, kAngleTolerance) << g.k;
      if (g.k > 0) {
        EXPECT_NEAR(g.dtheta_meas_rad, 5.0 * kDeg, kAngleTolerance) << g.k;
      }
    }
  }
  {  // 10 -> 350: counter-clockwise through north.
    const auto steps = read_grid(dir.write("ccw.csv", two_heading_log(10.0, 350.0)), config);
    ASSERT_EQ(steps.size(), 5u);
    const double expected[] = {10.0, 5.0, 0.0, 355.0, 350.0};
    for (const GridStep& g : steps) {
      EXPECT_NEAR(g.heading_meas_rad, expected[g.k] * kDeg, kAngleTolerance) << g.k;
      if (g.k > 0) {
        EXPECT_NEAR(g.dtheta_meas_rad, -5.0 * kDeg, kAngleTolerance) << g.k;
      }
    }
  }
  {  // Exactly half a turn apart: wrap() into (-π, π] makes it +π.
    EXPECT_NEAR(wrap_pi(kPi<double>), kPi<double>, 1e-15);
    EXPECT_NEAR(wrap_pi(-kPi<double>), kPi<double>, 1e-15);
    EXPECT_NEAR(wrap_pi(3.0 * kPi<double> / 2.0), -kPi<double> / 2.0, 1e-15);
  }
}

TEST(Grid, TimeInMicrosecondsAndSecondsGiveTheSameGrid) {
  const std::string seconds_log = interleaved_log(5.0);
  // The same rows with time_us = 1.7e15 µs + t.
  std::string us_log = "time_us" + seconds_log.substr(seconds_log.find(','));
  std::string converted;
  std::size_t start = 0;
  bool header = true;
  while (start < us_log.size()) {
    const std::size_t end = us_log.find('\n', start);
    std::string line = us_log.substr(start, end - start);
    if (!header) {
      const std::size_t comma = line.find(',');
      const double t = std::stod(line.substr(0, comma));
      line = std::to_string(1700000000000000LL + std::llround(t * 1e6)) + line.substr(comma);
    }
    header = false;
    converted += line + "\n";
    start = end + 1;
  }
  ScratchDir dir;
  LogSummary s_summary, us_summary;
  const auto a = read_grid(dir.write("s.csv", seconds_log), default_config(), &s_summary);
  const auto b = read_grid(dir.write("us.csv", converted), default_config(), &us_summary);
  EXPECT_EQ(us_summary.time_column, "time_us");
  EXPECT_NEAR(us_summary.first_grid_time_s, 1.7e9, 1e-6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].t_s, b[i].t_s, 1e-12);
    EXPECT_NEAR(a[i].north_meas_m, b[i].north_meas_m, kPositionTolerance);
    EXPECT_NEAR(a[i].heading_meas_rad, b[i].heading_meas_rad, kAngleTolerance);
  }
}

TEST(Grid, MissingCellsOfEveryKindAreNoSample) {
  // Rows at 0.5 s; the fix at 1.0 and the heading at 1.5 are missing in four spellings; the
  // values there come from interpolating the neighbours.
  const auto p = [](double north) {
    const auto [lat, lon] = geodetic(kLat0, kLon0, north, 0.0);
    return fixed(lat) + "," + fixed(lon);
  };
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,sog_mps\n"
      "0," +
      p(0.0) +
      ",10,1\n"
      "0.5," +
      p(0.5) +
      ",20,\n"
      "1.0,,nan,30,NaN\n"
      "1.5,NaN,null,null,null\n"
      "2.0,null,," +
      "50,nan\n"
      "2.5," +
      p(2.5) +
      ",NULL,1\n"
      "3.0," +
      p(3.0) + ",70,1\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  const auto steps = read_grid(dir.write("missing.csv", log), config);
  ASSERT_EQ(steps.size(), 7u);
  for (const GridStep& g : steps) {
    EXPECT_NEAR(g.north_meas_m, g.t_s, kPositionTolerance) << g.k;  // bracket 0.5..2.5 = 2 s
    EXPECT_NEAR(g.heading_meas_rad, (10.0 + 20.0 * g.t_s) * kDeg, kAngleTolerance) << g.k;
  }
  EXPECT_TRUE(std::isnan(steps[1].sog_mps));  // bracket 0..2.5 exceeds max_gap_s = 2
}

TEST(Grid, JdvExportColumnNamesAreRecognised) {
  const auto [lat1, lon1] = geodetic(kLat0, kLon0, 1.0, 0.0);
  const auto [lat2, lon2] = geodetic(kLat0, kLon0, 2.0, 0.0);
  const std::string header =
      "Time,_utime_,jaiabot::bot_status/BotStatus/location/lat,"
      "jaiabot::bot_status/BotStatus/location/lon,"
      "frontseat::node_status/NodeStatus/global_fix/lat,"
      "frontseat::node_status/NodeStatus/global_fix/lon,"
      "jaiabot::imu/IMUData/euler_angles/heading,frontseat::node_status/NodeStatus/pose/heading,"
      "frontseat::node_status/NodeStatus/speed/over_ground,"
      "jaiabot::low_control/LowControl/control_surfaces/motor,"
      "jaiabot::low_control/LowControl/control_surfaces/rudder,jaiabot::bot_status/BotStatus/"
      "mission_state\n";
  const std::string log = header + "2024-06-01 12:00:00,1717243200000000,1,1," + fixed(kLat0) +
                          "," + fixed(kLon0) + ",300,20,1.0,30,-5,IN_MISSION__UNDERWAY\n" +
                          "2024-06-01 12:00:01,1717243201000000,null,null," + fixed(lat1) + "," +
                          fixed(lon1) + ",310,30,1.0,null,null,IN_MISSION__UNDERWAY\n" +
                          "2024-06-01 12:00:02,1717243202000000,null,null," + fixed(lat2) + "," +
                          fixed(lon2) + ",320,40,1.0,40,5,IN_MISSION__UNDERWAY\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("jdv.csv", log), config, &summary);
  EXPECT_EQ(summary.format, "jdv");
  EXPECT_EQ(summary.time_column, "time_us");
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "frontseat::node_status/NodeStatus/global_fix/lat");
  EXPECT_EQ(summary.columns_used.at("heading_deg"),
            "frontseat::node_status/NodeStatus/pose/heading");  // true, not the IMU's magnetic
  EXPECT_EQ(summary.columns_used.at("sog_mps"),
            "frontseat::node_status/NodeStatus/speed/over_ground");
  EXPECT_EQ(summary.columns_used.at("throttle_pct"),
            "jaiabot::low_control/LowControl/control_surfaces/motor");
  EXPECT_EQ(summary.columns_ignored.size(), 5u);  // Time, BotStatus lat/lon, IMU, mission_state
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_NE(summary.warnings.back().find("sample-and-hold"), std::string::npos);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_NEAR(steps[2].north_meas_m, 1.0, kPositionTolerance);
  EXPECT_NEAR(steps[3].heading_meas_rad, 35.0 * kDeg, kAngleTolerance);
  EXPECT_DOUBLE_EQ(steps[3].throttle_pct, 30.0);  // sample-and-hold over the null
  EXPECT_DOUBLE_EQ(steps[4].throttle_pct, 40.0);
  EXPECT_DOUBLE_EQ(steps[3].rudder_pct, -5.0);
}

TEST(Grid, JdvBotStatusLocationIsUsedWhenItIsTheOnlyFix) {
  const std::string log =
      "Time,_utime_,jaiabot::bot_status/BotStatus/location/lat,"
      "jaiabot::bot_status/BotStatus/location/lon,jaiabot::bot_status/BotStatus/attitude/heading\n"
      "a,1000000,42,-71,10\nb,2000000,42,-71,20\n";
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("jdv.csv", log), default_config(), &summary);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "jaiabot::bot_status/BotStatus/location/lat");
  EXPECT_EQ(summary.columns_used.at("heading_deg"),
            "jaiabot::bot_status/BotStatus/attitude/heading");
  EXPECT_EQ(steps.size(), 2u);
}

TEST(Grid, UserColumnMappingIsApplied) {
  const std::string log = "t,Latitude,Longitude,Hdg,lat_deg\n0,42,-71,10,0\n1,42.00001,-71,20,0\n";
  Config config = default_config();
  config.step_s = 1.0;
  config.columns = {
      {"time_s", "t"}, {"lat_deg", "Latitude"}, {"lon_deg", "Longitude"}, {"heading_deg", "Hdg"}};
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("mapped.csv", log), config, &summary);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "Latitude");  // the mapping beats the native name
  ASSERT_EQ(summary.columns_ignored.size(), 1u);
  EXPECT_EQ(summary.columns_ignored[0], "lat_deg");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(steps[1].north_meas_m, 1.1107, 1e-3);  // 1e-5 degree of latitude at 42° N

  config.columns["heading_deg"] = "Heading";
  try {
    read_grid(dir.write("mapped.csv", log), config);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("mapped.csv:1: config.columns maps 'heading_deg' to "
                        "column 'Heading'"),
              std::string::npos)
        << error.what();
  }
}

TEST(Grid, DuplicateTimesAreToleratedAndTheLaterRowWins) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg\n0,42,-71,10\n1,42,-71,99\n1,,,20\n2,42,-71,30\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  const auto steps = read_grid(dir.write("dup.csv", log), config);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_NEAR(steps[1].heading_meas_rad, 15.0 * kDeg, kAngleTolerance);
  EXPECT_NEAR(steps[2].heading_meas_rad, 20.0 * kDeg, kAngleTolerance);
}

TEST(Grid, CommandsAreSampledAndHeld) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,throttle_pct,rudder_pct\n"
      "0,42,-71,0,,\n0.2,,,0,10,\n1.2,,,0,50,-20\n2,42,-71,0,,\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("cmd.csv", log), config, &summary);
  EXPECT_TRUE(summary.has_commands);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_TRUE(std::isnan(steps[0].throttle_pct));  // before the first command
  EXPECT_DOUBLE_EQ(steps[1].throttle_pct, 10.0);
  EXPECT_DOUBLE_EQ(steps[2].throttle_pct, 10.0);
  EXPECT_DOUBLE_EQ(steps[3].throttle_pct, 50.0);
  EXPECT_DOUBLE_EQ(steps[4].throttle_pct, 50.0);
  EXPECT_TRUE(std::isnan(steps[2].rudder_pct));
  EXPECT_DOUBLE_EQ(steps[3].rudder_pct, -20.0);
}

TEST(Grid, GridRunsFromTheFirstToTheLastTimeWithBothAFixAndAHeading) {
  // Headings 0..3 s, fixes 1..4 s: grid 1..3.
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg\n0,,,5\n1,42,-71,\n2,42,-71,5\n3,42,-71,5\n4,42,-71,\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("span.csv", log), config, &summary);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_DOUBLE_EQ(summary.first_grid_time_s, 1.0);
  EXPECT_DOUBLE_EQ(steps.back().t_s, 2.0);
}

TEST(Grid, SpeedOverGroundMeasurementIsTheTrapezoidOfTheInterpolatedSpeeds) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,sog_mps\n0,42,-71,0,1\n1,42,-71,0,2\n2,42,-71,0,2\n";
  Config config = default_config();
  config.step_s = 0.5;
  config.surge.measurement = SurgeMeasurement::kSog;
  ScratchDir dir;
  const auto steps = read_grid(dir.write("sog.csv", log), config);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_NEAR(steps[1].dS_meas_m, 0.5 * (1.0 + 1.5) / 2.0, 1e-12);
  EXPECT_NEAR(steps[3].dS_meas_m, 0.5 * 2.0, 1e-12);
  EXPECT_NEAR(steps[3].dS_gps_difference_m, 0.0, 1e-12);  // both measurements are reported

  const std::string no_sog = "time_s,lat_deg,lon_deg,heading_deg\n0,42,-71,0\n";
  EXPECT_THROW(read_grid(dir.write("nosog.csv", no_sog), config), InputError);
}

TEST(Grid, SpeedOverGroundIncrementIntegratesEverySampleInsideTheStep) {
  // Steps of 1 s; sog samples at 0, 0.2, 0.5, 1.0 (1, 3, 1, 1 m/s) and 1.6, 2.0 (1, 2 m/s).
  // By hand, ∫ over [0, 1] of the piecewise-linear speed: 0.2·(1+3)/2 + 0.3·(3+1)/2 + 0.5·1
  // = 0.4 + 0.6 + 0.5 = 1.5 m (the end-point trapezoid would say 1.0); over [1, 2]:
  // 0.6·1 + 0.4·(1+2)/2 = 1.2 m (trapezoid: 1.5).
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,sog_mps\n0,42,-71,0,1\n0.2,,,,3\n0.5,,,,1\n"
      "1,42,-71,0,1\n1.6,,,,1\n2,42,-71,0,2\n";
  Config config = default_config();
  config.step_s = 1.0;
  config.surge.measurement = SurgeMeasurement::kSog;
  ScratchDir dir;
  const auto steps = read_grid(dir.write("sog_inside.csv", log), config);
  ASSERT_EQ(steps.size(), 3u);
  // 1e-12: a handful of additions of numbers of order 1.
  EXPECT_NEAR(steps[1].dS_meas_m, 1.5, 1e-12);
  EXPECT_NEAR(steps[2].dS_meas_m, 1.2, 1e-12);
  EXPECT_NEAR(steps[2].dS_sog_m, 1.2, 1e-12);
}

TEST(Grid, TruthIsInterpolatedLikeTheSensors) {
  const auto [lat, lon] = geodetic(kLat0, kLon0, 0.0, 0.0);
  const auto [lat2, lon2] = geodetic(kLat0, kLon0, 10.0, -4.0);
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,true_lat_deg,true_lon_deg,true_heading_deg,"
      "true_speed_mps,true_thrust_n,true_yaw_torque_nm\n"
      "0," +
      fixed(lat) + "," + fixed(lon) + ",0," + fixed(lat) + "," + fixed(lon) + ",350,1,2,3\n" +
      "2," + fixed(lat) + "," + fixed(lon) + ",0," + fixed(lat2) + "," + fixed(lon2) +
      ",30,3,4,5\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("truth.csv", log), config, &summary);
  EXPECT_TRUE(summary.has_truth && summary.has_truth_position && summary.has_truth_heading);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_NEAR(steps[1].true_north_m, 2.5, kPositionTolerance);
  EXPECT_NEAR(steps[1].true_east_m, -1.0, kPositionTolerance);
  EXPECT_NEAR(steps[1].true_heading_rad, 0.0, kAngleTolerance);
  EXPECT_NEAR(steps[2].true_heading_rad, 10.0 * kDeg, kAngleTolerance);
  EXPECT_NEAR(steps[2].true_speed_mps, 2.0, 1e-12);
  EXPECT_NEAR(steps[2].true_thrust_n, 3.0, 1e-12);
  EXPECT_NEAR(steps[2].true_yaw_torque_nm, 4.0, 1e-12);
}

TEST(Grid, FixesWithoutAGpsFixModeAreDropped) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,gps_mode\n0,42,-71,0,3\n1,43,-71,0,1\n2,42,-71,0,2\n";
  Config config = default_config();
  config.step_s = 1.0;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("mode.csv", log), config, &summary);
  EXPECT_EQ(summary.fixes_rejected_gps_mode, 1);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_NEAR(steps[1].north_meas_m, 0.0, kPositionTolerance);
}

TEST(Grid, UnknownColumnsAreListedOnceAndStdinNameIsReadable) {
  ScratchDir dir;
  LogSummary summary;
  read_grid(dir.write("u.csv", "time_s,foo,lat_deg,lon_deg,heading_deg,bar\n0,1,42,-71,0,2\n"),
            default_config(), &summary);
  ASSERT_EQ(summary.warnings.size(), 1u);
  EXPECT_NE(summary.warnings[0].find("foo, bar"), std::string::npos) << summary.warnings[0];
}

// A sensor silent for longer than the steps kept in memory: the waiting steps are spilled to a
// temporary file and come back in order.
std::string compass_outage_log(bool heading_resumes) {
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  for (int i = 0; i <= 1000; ++i) {  // 100 s at 10 Hz; no heading in (10, 90) s
    const double t = 0.1 * i;
    const bool heading = t <= 10.0 + 1e-9 || (heading_resumes && t >= 90.0 - 1e-9);
    log += fixed(t, 1) + ",42,-71," + (heading ? std::string("45") : std::string()) + "\n";
  }
  return log;
}

TEST(Grid, LongSensorOutagesKeepTheStepsInOrder) {
  Config config = default_config();
  config.step_s = 0.01;  // 8000 steps wait for the compass: more than are kept in memory
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("outage.csv", compass_outage_log(true)), config, &summary);
  ASSERT_EQ(steps.size(), 10001u);
  std::int64_t without_heading = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    ASSERT_EQ(steps[i].k, static_cast<std::int64_t>(i));
    if (std::isnan(steps[i].heading_meas_rad)) ++without_heading;
  }
  EXPECT_EQ(without_heading, 7999);  // (10, 90) s exclusive
  EXPECT_NEAR(steps[5000].north_meas_m, 0.0, kPositionTolerance);

  // The compass never comes back: the grid ends at its last sample.
  const auto ended = read_grid(dir.write("ended.csv", compass_outage_log(false)), config);
  ASSERT_EQ(ended.size(), 1001u);
  EXPECT_NEAR(ended.back().t_s, 10.0, 1e-9);
}

TEST(Grid, AGapLongerThanMaxGapCreatesNoStepsInside) {
  // One day without any row (issue 11: a gap, or a corrupt timestamp, used to cost one step per
  // 0.546 s, and a 1e12 s jump ran until killed). The steps inside the gap could carry no
  // interpolated sample; the grid now skips them in O(1): k jumps from 1 to the first grid time
  // at or after 86401 s, ceil(86401 / 0.546) = 158244, and the step after the gap has no
  // increment measurement (its predecessor is a day earlier).
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg\n0,42,-71,10\n1,42,-71,10\n86401,42,-71,10\n"
      "86402,42,-71,12\n";
  ScratchDir dir;
  std::vector<GridStep> steps;
  LogReadOptions options;
  options.warnings = false;
  const LogSummary summary = read_log_grid(
      dir.write("jump.csv", log), default_config(), [&](const GridStep& g) { steps.push_back(g); },
      options);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].k, 0);
  EXPECT_EQ(steps[1].k, 1);
  EXPECT_EQ(steps[2].k, 158244);
  EXPECT_EQ(steps[3].k, 158245);
  EXPECT_TRUE(std::isnan(steps[2].dtheta_meas_rad));
  EXPECT_TRUE(std::isnan(steps[2].dS_meas_m));
  EXPECT_TRUE(std::isfinite(steps[2].heading_meas_rad));  // bracketed by 86401 and 86402
  EXPECT_TRUE(std::isfinite(steps[3].dtheta_meas_rad));
  EXPECT_EQ(summary.grid_steps, 4);
  EXPECT_EQ(summary.gaps, 1);
  EXPECT_EQ(summary.grid_steps_skipped, 158244 - 2);
  ASSERT_EQ(summary.warnings.size(), 1u);
  EXPECT_NE(summary.warnings[0].find("1 gap(s) longer than max_gap_s = 2 s"), std::string::npos);

  // A jump to 1e12 s costs as little; the row after it going back is the error.
  const std::string corrupt =
      "time_s,lat_deg,lon_deg,heading_deg\n0,42,-71,10\n1e12,42,-71,10\n2,42,-71,10\n";
  try {
    read_log_grid(
        dir.write("corrupt.csv", corrupt), default_config(), [](const GridStep&) {}, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("corrupt.csv:4:1: time goes backwards"),
              std::string::npos)
        << error.what();
  }
}

// ---- Errors: FILE:LINE:COLUMN (column = 1-based character where the cell begins; past the
// line's end for a missing cell) and what was expected (common/csv.hpp) ----

void expect_error(const std::string& name, const std::string& log, const std::string& expected,
                  const Config& config = default_config()) {
  ScratchDir dir;
  const std::string path = dir.write(name, log);
  try {
    read_grid(path, config);
    ADD_FAILURE() << "expected InputError for " << name;
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path + expected, 0), 0u)
        << error.what() << "\n  expected to start with " << path + expected;
  }
}

TEST(GridErrors, NameFileLineColumnAndWhatWasExpected) {
  const std::string header = "time_s,lat_deg,lon_deg,heading_deg\n";
  expect_error(
      "number.csv", header + "0,42,-71,0\n1,4x2,-71,0\n",
      ":3:3: column 'lat_deg': expected a finite number (or an empty/nan/null/na cell), got "
      "'4x2'");
  expect_error(
      "inf.csv", header + "0,42,-71,inf\n",
      ":2:10: column 'heading_deg': expected a finite number (or an empty/nan/null/na cell), "
      "got 'inf'");
  expect_error("required.csv", "time_s,lat_deg,heading_deg\n0,42,0\n",
               ":1: missing required column: expected 'lon_deg'");
  expect_error("notime.csv", "lat_deg,lon_deg,heading_deg\n42,-71,0\n",
               ":1: missing required column: expected 'time_s'");
  expect_error("backwards.csv", header + "0,42,-71,0\n1,42,-71,0\n1,42,-71,0\n0.5,42,-71,0\n",
               ":5:1: time goes backwards: 0.5 after 1");
  expect_error("backwards_us.csv",
               "time_us,lat_deg,lon_deg,heading_deg\n2000000,42,-71,0\n1000000,42,-71,0\n",
               ":3:1: time goes backwards: 1000000 after 2000000");
  expect_error("lat.csv", header + "0,42,-71,0\n1,90.5,-71,0\n",
               ":3:3: column 'lat_deg': 90.5 is outside the plausible range -90..90 deg");
  expect_error("lon.csv", header + "0,42,-181,0\n",
               ":2:6: column 'lon_deg': -181 is outside the plausible range -180..180 deg");
  expect_error("nofix.csv", header + "0,,,0\n1,null,nan,0\n", ":3: no usable fix in the log");
  expect_error("noheading.csv", header + "0,42,-71,\n", ":2: no heading in the log");
  expect_error("ragged_long.csv", header + "0,42,-71,0\n1,42,-71,0,5\n",
               ":3:12: expected 4 fields as in the header, found more");
  expect_error("ragged_short.csv", header + "0,42,-71\n",
               ":2:9: expected 4 fields as in the header, found 3");
  expect_error("missing_time.csv", header + "0,42,-71,0\n,42,-71,0\n",
               ":3:1: expected a time in column 'time_s'");
  expect_error("empty.csv", "", ":1: empty log");
  Config sog = default_config();
  sog.surge.measurement = SurgeMeasurement::kSog;
  expect_error("sog.csv", header + "0,42,-71,0\n",
               ":1: surge.measurement is \"sog\" but the log has no speed over ground column", sog);
}

// The elapsed time overflowed std::int64_t (undefined behaviour; UBSan in fuzz_log_reader).
TEST(GridErrors, TimeUsSpanBeyondInt64IsAnInputError) {
  expect_error("us_overflow.csv",
               "time_us,lat_deg,lon_deg,heading_deg\n-9000000000000000000,42,-71,10\n"
               "9000000000000000000,42,-71,10\n",
               // The range check (log/schema.hpp, ±1e18 us) now stops the first row, so no
               // difference of two times can overflow (the fuzz finding's regression input).
               ":2:1: column 'time_us': -9e+18 is outside the plausible range");
}

TEST(GridErrors, MissingFileIsAnInputError) {
  EXPECT_THROW(read_grid("/nonexistent/log.csv", default_config()), InputError);
}

}  // namespace
}  // namespace jaia_aie::test
