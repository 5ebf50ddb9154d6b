// The log reader and resampler (src/log/) on hand-made logs: the grid, interpolation, gaps and
// outages (the columns and errors: log_reader_columns_test.cpp).
#include "log/log_reader.hpp"
#include "jaia_aie/angles.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "log_reader_testing.hpp"

namespace jaia_aie::test {
namespace {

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
      // The log has no SOG, so "auto" takes the part along the heading halfway through the step
      // (the boat goes north, its heading turns from 10°); the distance is the whole step.
      const double mid_heading = (10.0 + 2.0 * (t - 0.5 * 0.546)) * kDeg;
      EXPECT_NEAR(g.dS_meas_m, 0.546 * std::cos(mid_heading), kPositionTolerance) << g.k;
      EXPECT_NEAR(g.dS_gps_difference_m, 0.546, kPositionTolerance) << g.k;
      EXPECT_NEAR(g.dtheta_meas_rad, 2.0 * 0.546 * kDeg, kAngleTolerance) << g.k;
    }
  }
  EXPECT_EQ(summary.surge_measurement, SurgeMeasurement::kGpsAlongHeading);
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

// The rudder command reaches the navigation filter as a sample at its own time, and only when
// it changes (a command is held): before the grid starts the newest is kept, as for a sensor;
// an empty cell or a repeat forwards nothing.
TEST(Grid, ForwardsEachChangeOfTheRudderCommandAtItsTime) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,rudder_pct\n"
      "0,,,10,5\n0.1,,,10,7\n0.2,42,-71,10,7\n0.3,,,11,7\n0.4,42,-71,11,-3\n0.5,,,12,\n"
      "0.6,42,-71,12,-3\n0.7,,,12,0\n0.8,42,-71,12,0\n1.2,42,-71,12,0\n1.6,42,-71,12,0\n";
  ScratchDir dir;
  std::vector<CommandSample> commands;
  std::vector<double> sensor_times;
  LogReadOptions options;
  options.warnings = false;
  options.on_sample = [&](const LogSample& sample) {
    if (const CommandSample* command = std::get_if<CommandSample>(&sample))
      commands.push_back(*command);
    else
      sensor_times.push_back(sample_time(sample));
  };
  read_log_grid(
      dir.write("rudder.csv", log), default_config(), [](const GridStep&) {}, options);
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[0].rudder_pct, 7.0);
  EXPECT_EQ(commands[1].rudder_pct, -3.0);
  EXPECT_EQ(commands[2].rudder_pct, 0.0);
  // On the grid's clock, like the sensors' samples: 0.3 s apart as in the log.
  EXPECT_NEAR(commands[1].t_s - commands[0].t_s, 0.3, 1e-12);
  EXPECT_NEAR(commands[2].t_s - commands[1].t_s, 0.3, 1e-12);
  ASSERT_FALSE(sensor_times.empty());
  EXPECT_NEAR(commands[2].t_s - sensor_times.back(), 0.7 - 1.6, 1e-12);
}

// The throttle rides in the same command sample: a change of either forwards both as they are
// then (NaN for a column the log lacks), a row where neither changed forwards nothing.
TEST(Grid, ForwardsEachChangeOfTheThrottleWithTheRudder) {
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,throttle_pct,rudder_pct\n"
      "0,42,-71,10,40,5\n0.1,,,10,40,5\n0.2,42,-71,10,100,5\n0.3,,,11,100,-2\n"
      "0.4,42,-71,11,0,0\n0.5,,,12,0,0\n0.6,42,-71,12,0,0\n";
  const std::string throttle_only =
      "time_s,lat_deg,lon_deg,heading_deg,throttle_pct\n"
      "0,42,-71,10,40\n0.2,42,-71,10,40\n0.4,42,-71,10,60\n0.6,42,-71,10,60\n";
  ScratchDir dir;
  auto commands_of = [&](const std::string& name, const std::string& text) {
    std::vector<CommandSample> commands;
    LogReadOptions options;
    options.warnings = false;
    options.on_sample = [&](const LogSample& sample) {
      if (const CommandSample* command = std::get_if<CommandSample>(&sample))
        commands.push_back(*command);
    };
    read_log_grid(
        dir.write(name, text), default_config(), [](const GridStep&) {}, options);
    return commands;
  };
  const std::vector<CommandSample> both = commands_of("both.csv", log);
  ASSERT_EQ(both.size(), 4u);  // 0 s, 0.2 s (throttle), 0.3 s (rudder), 0.4 s (both)
  EXPECT_EQ(both[0].throttle_pct, 40.0);
  EXPECT_EQ(both[1].throttle_pct, 100.0);
  EXPECT_EQ(both[1].rudder_pct, 5.0);
  EXPECT_EQ(both[2].throttle_pct, 100.0);
  EXPECT_EQ(both[2].rudder_pct, -2.0);
  EXPECT_EQ(both[3].throttle_pct, 0.0);
  EXPECT_NEAR(both[1].t_s - both[0].t_s, 0.2, 1e-12);
  const std::vector<CommandSample> alone = commands_of("throttle.csv", throttle_only);
  ASSERT_EQ(alone.size(), 2u);
  EXPECT_EQ(alone[1].throttle_pct, 60.0);
  EXPECT_TRUE(std::isnan(alone[1].rudder_pct));
}

// Each canonical column reaches the field of its unit: a fix carries its row's quality, σ and
// HDOP; the heading has the mounting offset and both angles are wrapped into [0, 360); a row's
// SOG is followed by its COG (the feed fuses the two as one velocity vector only so).
TEST(Grid, EachColumnReachesItsTypedSample) {
  std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,sog_mps,cog_deg,hdop,gps_quality,"
      "fix_sd_m,rudder_pct\n";
  for (int i = 0; i < 6; ++i)
    log += std::to_string(0.2 * i) + ",42," + std::to_string(-71.0 + 1e-5 * i) +
           ",-10,1.5,370,0.9,4,0.02,12\n";
  ScratchDir dir;
  Config config = default_config();
  config.navigation.heading_offset_deg = 5.0;
  std::vector<LogSample> samples;
  LogReadOptions options;
  options.warnings = false;  // the wrapped angles' warning
  options.on_sample = [&](const LogSample& sample) { samples.push_back(sample); };
  read_log_grid(
      dir.write("typed.csv", log), config, [](const GridStep&) {}, options);
  // Per row a fix, a heading, SOG, COG; the command once (a repeated one is not news).
  ASSERT_EQ(samples.size(), 6u * 4u + 1u);
  int commands = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::visit(Overloaded{[](const FixSample& fix) {
                            EXPECT_EQ(fix.latitude_deg, 42.0);
                            EXPECT_NEAR(fix.longitude_deg, -71.0 + 1e-5 * (fix.t_s / 0.2), 1e-9);
                            EXPECT_EQ(fix.gps_quality, 4.0f);
                            EXPECT_EQ(fix.fix_sd_m, 0.02f);
                            EXPECT_EQ(fix.hdop, 0.9f);
                          },
                          [](const HeadingSample& heading) {
                            EXPECT_NEAR(heading.heading_deg, 355.0, 1e-12);  // -10 + 5
                          },
                          [&](const SogSample& sog) {
                            EXPECT_EQ(sog.sog_mps, 1.5);
                            ASSERT_LT(i + 1, samples.size());
                            const CogSample* cog = std::get_if<CogSample>(&samples[i + 1]);
                            ASSERT_NE(cog, nullptr);
                            EXPECT_EQ(cog->t_s, sog.t_s);
                          },
                          [](const CogSample& cog) { EXPECT_NEAR(cog.cog_deg, 10.0, 1e-12); },
                          [&](const CommandSample& command) {
                            EXPECT_EQ(command.rudder_pct, 12.0);
                            ++commands;
                          }},
               samples[i]);
  }
  EXPECT_EQ(commands, 1);
}

}  // namespace
}  // namespace jaia_aie::test
