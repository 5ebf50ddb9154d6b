// What the real boats showed (issue 25, docs/simulator.md "Real-boat effects"): a crab from the
// hull, the current and the wind; drift when stopped; going astern; the GGA fix quality changing
// along a run. Each effect is measured in the simulated log against the value it was asked for,
// and the off values are shown to leave a log's bytes unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.hpp"
#include "jaia_aie/angles.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "sim/vehicle.hpp"
#include "sim_test_support.hpp"

namespace jaia_aie::sim {
namespace {

double wrapped_difference_deg(double a, double b) { return wrap_180(a - b); }

/// Course of the true track between the first and last row in [from_s, to_s] minus the mean
/// true heading there: the crab without any sensor noise.
double true_crab_deg(const SimulationResult& result, double from_s, double to_s) {
  const LogRow* first = nullptr;
  const LogRow* last = nullptr;
  double heading_sum = 0.0;
  int count = 0;
  for (const LogRow& row : result.rows) {
    if (row.time_s < from_s || row.time_s > to_s) continue;
    if (!first) first = &row;
    last = &row;
    heading_sum += wrapped_difference_deg(row.true_heading_deg, first->true_heading_deg);
    ++count;
  }
  const double course =
      std::atan2(last->true_east_m - first->true_east_m, last->true_north_m - first->true_north_m) *
      kDegreesPerRadian;
  return wrapped_difference_deg(course, first->true_heading_deg + heading_sum / count);
}

struct Mean {
  double sum = 0.0;
  int count = 0;
  void add(double value) {
    sum += value;
    ++count;
  }
  double value() const { return sum / count; }
};

Scenario calm_straight(double duration_s) {
  Scenario scenario = test::calm(Mission::kStraight, duration_s);
  scenario.gps.dropouts_per_hour = 0.0;
  scenario.gps.outlier_probability = 0.0;
  return scenario;
}

// The hull's crab: on a straight course in still water the track is crab_deg to starboard of
// the heading. The truth is exact in the steady state (the sway force is the drag of
// u·tan(crab)); the GPS course over ground carries 0.05 m/s per axis, 0.05 / 1.81 rad = 1.6° per
// fix, so the mean of 250 fixes has a standard error of 0.1° and 4 of them is the tolerance.
TEST(RealBoatEffects, HullCrabShowsAsCourseMinusHeading) {
  Scenario scenario = calm_straight(80.0);
  scenario.vehicle.crab_deg = 4.0;
  const SimulationResult result = simulate(scenario);
  EXPECT_NEAR(true_crab_deg(result, 30.0, 80.0), 4.0, 0.01);
  Mean course_minus_heading;
  Mean rudder;
  for (const LogRow& row : result.rows) {
    if (row.kind != RowKind::kGps || row.time_s < 30.0) continue;
    course_minus_heading.add(wrapped_difference_deg(row.cog_deg, row.true_heading_deg));
    rudder.add(row.rudder_pct);
  }
  ASSERT_GE(course_minus_heading.count, 240);
  EXPECT_NEAR(course_minus_heading.value(), 4.0, 4.0 * 1.6 / std::sqrt(250.0));
  // The Munk moment of the crab's sway is cancelled: the boat needs no rudder trim to hold
  // its heading (a quarter of a per cent is 0.4° of heading error through Kp 0.7).
  EXPECT_LT(std::abs(rudder.value()), 0.25);
}

// A cross current gives a crab of atan(c / u): at the steady 1.808 m/s of 40 % throttle, a
// 0.1 m/s current from port is 3.17° to starboard, and half the speed doubles it (nearly).
TEST(RealBoatEffects, CrossCurrentCrabShrinksWithSpeed) {
  for (const double throttle : {40.0, 30.0}) {
    Scenario scenario = calm_straight(80.0);
    scenario.environment.current_speed_mps = 0.1;
    scenario.environment.current_toward_deg = 90.0;  // heading 0: from port to starboard
    scenario.controller.throttle_pct_per_mps = throttle / scenario.mission_settings.speed_mps;
    const double surge =
        steady_surge_speed(scenario.vehicle, thrust_from_motor(scenario.actuators, throttle));
    const SimulationResult result = simulate(scenario);
    EXPECT_NEAR(true_crab_deg(result, 30.0, 80.0), std::atan2(0.1, surge) * kDegreesPerRadian, 0.01)
        << throttle << " %";
  }
}

// A steady cross wind pushes the hull sideways: sway drag Y_v v + Y_v|v| v² = F gives the
// sway v and a crab of atan(v / u). The wind's small Munk moment turns the heading by ~2° until
// the PID's integral takes it up, which changes sin(90° − 2°) by 0.06 % and adds 0.014 N of
// thrust (0.4 % of the surge): 2 % covers both.
TEST(RealBoatEffects, CrossWindCrabIsItsSwayDrag) {
  Scenario scenario = calm_straight(80.0);
  scenario.environment.wind_force_n = 0.4;
  scenario.environment.wind_toward_deg = 90.0;
  const SimulationResult result = simulate(scenario);
  const VehicleParameters& p = scenario.vehicle;
  const double linear = p.sway_linear_drag_n_s_per_m, quadratic = p.sway_quadratic_drag_n_s2_per_m2;
  const double sway = 2.0 * 0.4 / (linear + std::sqrt(linear * linear + 4.0 * quadratic * 0.4));
  const double surge = steady_surge_speed(p, thrust_from_motor(scenario.actuators, 40.0));
  const double expected = std::atan2(sway, surge) * kDegreesPerRadian;
  EXPECT_NEAR(true_crab_deg(result, 30.0, 80.0), expected, 0.02 * expected);
}

Scenario legs_scenario(std::vector<MissionLeg> legs) {
  Scenario scenario = test::calm(Mission::kLegs, 0.0);
  scenario.mission_settings.legs = std::move(legs);
  scenario.duration_s = 0.0;
  for (const MissionLeg& leg : scenario.mission_settings.legs)
    scenario.duration_s += leg.duration_s;
  scenario.gps.dropouts_per_hour = 0.0;
  scenario.gps.outlier_probability = 0.0;
  return scenario;
}

// Stopped (throttle 0, inside the motor's dead band) the boat goes with the current: its
// surge decays in ~1/0.6 s, so after 20 s its ground velocity is the current's. The Doppler
// velocity (0.05 m/s per axis) shows it: the mean of 500 fixes has a standard error of 0.0022
// m/s per axis, and 0.01 is 4.5 of them.
TEST(RealBoatEffects, StoppedBoatDriftsWithTheCurrent) {
  Scenario scenario = legs_scenario({{40.0, 0.0, 40.0}, {120.0, 0.0, 0.0}});
  scenario.environment.current_speed_mps = 0.2;
  scenario.environment.current_toward_deg = 120.0;
  const SimulationResult result = simulate(scenario);
  Mean north, east, true_speed;
  for (const LogRow& row : result.rows) {
    if (row.time_s < 60.0) continue;
    true_speed.add(std::abs(row.true_speed_mps));
    if (row.kind != RowKind::kGps) continue;
    north.add(row.sog_mps * std::cos(row.cog_deg / kDegreesPerRadian));
    east.add(row.sog_mps * std::sin(row.cog_deg / kDegreesPerRadian));
  }
  EXPECT_NEAR(true_speed.value(), 0.2, 1e-3);
  EXPECT_NEAR(north.value(), 0.2 * std::cos(120.0 / kDegreesPerRadian), 0.01);
  EXPECT_NEAR(east.value(), 0.2 * std::sin(120.0 / kDegreesPerRadian), 0.01);
}

// Astern (throttle −35 %): the surge is the steady speed of the negative thrust, the course is
// the heading's reverse and the fixes' displacement along the heading is negative — what a
// signed ΔS must show. The displacement over 30 s is −1.6 m/s · 30 s ≈ −48 m; two fixes' errors
// differ by at most 4 · √2 · 2.12 m per axis (4σ of the M8 budget).
TEST(RealBoatEffects, AsternLegGoesBackwards) {
  const Scenario scenario = legs_scenario({{40.0, 0.0, 40.0}, {40.0, 0.0, -35.0}});
  const double astern =
      steady_surge_speed(scenario.vehicle, thrust_from_motor(scenario.actuators, -35.0));
  ASSERT_LT(astern, -1.0);
  const SimulationResult result = simulate(scenario);
  const LogRow* first_fix = nullptr;
  const LogRow* last_fix = nullptr;
  Mean course_minus_heading;
  for (const LogRow& row : result.rows) {
    if (row.time_s < 55.0) continue;  // 15 s after the switch: e^(−0.6·15) of the transient
    EXPECT_NEAR(row.true_surge_mps, astern, 0.01 * std::abs(astern)) << row.time_s;
    EXPECT_NEAR(row.true_speed_mps, astern, 0.01 * std::abs(astern)) << row.time_s;
    if (row.kind != RowKind::kGps) continue;
    if (!first_fix) first_fix = &row;
    last_fix = &row;
    course_minus_heading.add(std::abs(wrapped_difference_deg(row.cog_deg, row.true_heading_deg)));
  }
  ASSERT_NE(first_fix, nullptr);
  EXPECT_NEAR(course_minus_heading.value(), 180.0, 2.0);
  const double heading = first_fix->true_heading_deg / kDegreesPerRadian;
  const double along = (last_fix->gps_north_m - first_fix->gps_north_m) * std::cos(heading) +
                       (last_fix->gps_east_m - first_fix->gps_east_m) * std::sin(heading);
  const double true_along = astern * (last_fix->time_s - first_fix->time_s);
  EXPECT_NEAR(along, true_along, 4.0 * std::sqrt(2.0) * 2.12);
  EXPECT_LT(along, 0.0);
}

// The schedule of real_boat.json in short: RTK fixed, float, autonomous, no fix, autonomous.
std::vector<FixQualityChange> quality_schedule() {
  FixQualityChange fixed{20.0, 4, 0.02, 0.0, 0.7, FixQualityChange::kUnset};
  FixQualityChange float_fix{80.0, 5, 0.3, 0.0, 0.8, 0.3};
  FixQualityChange autonomous{140.0, 1};
  FixQualityChange none{200.0, 0};
  FixQualityChange back{215.0, 1};
  return {fixed, float_fix, autonomous, none, back};
}

// The gps_quality column follows the schedule fix by fix (quality 1 before the first change), no
// fix is written while the quality is 0, and each stretch's error has the asked σ: the sample
// standard deviation of N white errors has a relative standard error of 1/√(2N); 4 of them with
// N ≥ 400 (both axes) is 14 %, far from the next quality's σ.
TEST(RealBoatEffects, FixQualityFollowsTheSchedule) {
  Scenario scenario = calm_straight(260.0);
  scenario.gps.fix_quality_changes = quality_schedule();
  const SimulationResult result = simulate(scenario);
  struct Stretch {
    double from_s, to_s;
    int quality;
    double sd_m;
  };
  constexpr double kNotChecked = LogRow::kMissing;
  // Autonomous: the default white 1.49 m and correlated 1.5 m (τ 120 s) per axis; over 60 s the
  // correlated part moves little, so its σ is checked only through the white part's bound.
  const std::vector<Stretch> stretches = {{20.0, 80.0, 4, 0.02},
                                          {80.0, 140.0, 5, 0.3},
                                          {140.0, 200.0, 1, kNotChecked},
                                          {215.0, 260.0, 1, kNotChecked}};
  for (const Stretch& stretch : stretches) {
    double sum2 = 0.0;
    int count = 0;
    for (const LogRow& row : result.rows) {
      if (row.kind != RowKind::kGps || row.time_s < stretch.from_s || row.time_s >= stretch.to_s)
        continue;
      EXPECT_EQ(row.gps_quality, stretch.quality) << row.time_s;
      const double reported = stretch.quality == 5 ? 0.3 : LogRow::kMissing;
      if (std::isnan(reported)) {
        EXPECT_TRUE(std::isnan(row.fix_sd_m)) << row.time_s;
      } else {
        EXPECT_EQ(row.fix_sd_m, reported) << row.time_s;
      }
      const double north = row.gps_north_m - row.true_north_m;
      const double east = row.gps_east_m - row.true_east_m;
      sum2 += north * north + east * east;
      count += 2;
    }
    ASSERT_GE(count, 2 * 200) << stretch.from_s;
    if (!std::isnan(stretch.sd_m)) {
      EXPECT_NEAR(std::sqrt(sum2 / count), stretch.sd_m,
                  4.0 * stretch.sd_m / std::sqrt(2.0 * count))
          << stretch.from_s;
    } else {
      EXPECT_GT(std::sqrt(sum2 / count), 1.0) << stretch.from_s;  // metres, not centimetres
    }
  }
  int before = 0;
  for (const LogRow& row : result.rows) {
    if (row.kind != RowKind::kGps) continue;
    EXPECT_FALSE(row.time_s >= 200.0 && row.time_s < 215.0) << "a fix at " << row.time_s;
    if (row.time_s < 20.0) {
      EXPECT_EQ(row.gps_quality, 1);
      ++before;
    }
  }
  EXPECT_GE(before, 95);
  const test::Table table = test::parse_csv(test::to_csv(result));
  const int quality_column = table.column("gps_quality");
  ASSERT_EQ(quality_column, table.column("gps_mode") + 1);
  ASSERT_EQ(table.column("fix_sd_m"), quality_column + 1);
}

// The off values are off: a scenario that names every new key at its default writes the very
// bytes of one that does not (the shipped logs' regeneration in sim_cli shows the same for them).
TEST(RealBoatEffects, OffValuesLeaveTheLogUnchanged) {
  const ScenarioOverrides none;
  const Scenario plain = scenario_from_json_text(R"({"duration_s": 120})", "plain.json", none);
  const Scenario named = scenario_from_json_text(
      R"({"duration_s": 120, "vehicle": {"crab_deg": 0},
          "environment": {"wind_force_n": 0, "wind_toward_deg": 30},
          "gps": {"fix_quality_changes": []}, "mission_settings": {"legs": []}})",
      "named.json", none);
  const std::string plain_csv = test::to_csv(simulate(plain));
  EXPECT_EQ(plain_csv, test::to_csv(simulate(named)));
  EXPECT_EQ(plain_csv.substr(0, plain_csv.find('\n')),
            "time_s,lat_deg,lon_deg,sog_mps,cog_deg,hdop,gps_mode,heading_deg,throttle_pct,"
            "rudder_pct,true_lat_deg,true_lon_deg,true_heading_deg,true_speed_mps,true_thrust_n,"
            "true_yaw_torque_nm");
}

std::string scenario_error(const std::string& text) {
  try {
    scenario_from_json_text(text, "scenario.json", {});
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(RealBoatEffects, ListsAreCheckedEntryByEntry) {
  EXPECT_EQ(scenario_error(R"({"mission": "legs"})"),
            "scenario.json: mission 'legs' needs mission_settings.legs (a list of {duration_s, "
            "heading_deg, throttle_pct})");
  EXPECT_EQ(scenario_error(R"({"mission_settings": {"legs": {"duration_s": 1}}})"),
            "scenario.json: key 'mission_settings.legs': expected a list of legs {\"duration_s\", "
            "\"heading_deg\", \"throttle_pct\"}, got {\"duration_s\":1}");
  EXPECT_EQ(scenario_error(R"({"mission_settings": {"legs": [{}, {"throttle_pct": 150}]}})"),
            "scenario.json: key 'mission_settings.legs[1].throttle_pct': expected a number from "
            "-100 to 100, got 150");
  EXPECT_EQ(scenario_error(R"({"gps": {"fix_quality_changes": [{"quality": 9}]}})"),
            "scenario.json: key 'gps.fix_quality_changes[0].quality': expected an integer from 0 "
            "to 8, got 9");
  EXPECT_EQ(
      scenario_error(R"({"gps": {"fix_quality_changes": [{"from_s": 5}, {"from_s": 5}]}})"),
      "scenario.json: gps.fix_quality_changes: from_s must increase from one change to the next "
      "(entry 1)");
  const Scenario legs = scenario_from_json_text(
      R"({"mission": "legs", "mission_settings": {"legs": [{"throttle_pct": -30}]}})",
      "scenario.json", {});
  ASSERT_EQ(legs.mission_settings.legs.size(), 1u);
  EXPECT_EQ(legs.mission_settings.legs[0].throttle_pct, -30.0);
  EXPECT_EQ(legs.mission_settings.legs[0].duration_s, 60.0);
}

}  // namespace
}  // namespace jaia_aie::sim
