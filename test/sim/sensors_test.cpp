// Sensors and the written log: determinism, rates, noise statistics, drop-outs, outliers, and
// truth consistency. Statistical tolerances are 4 standard errors of the estimator (a false
// failure rate below 1e-4 per check for a fixed seed that is anyway deterministic).
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "jaia_aie/angles.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "sim_test_support.hpp"

namespace jaia_aie::sim {
namespace {

using test::parse_csv;
using test::Table;
using test::to_csv;

struct Moments {
  double mean = 0.0;
  double variance = 0.0;
  std::size_t count = 0;
};

Moments moments(const std::vector<double>& values) {
  Moments m;
  m.count = values.size();
  for (const double value : values) m.mean += value;
  m.mean /= static_cast<double>(m.count);
  for (const double value : values) m.variance += (value - m.mean) * (value - m.mean);
  m.variance /= static_cast<double>(m.count - 1);
  return m;
}

/// Standard error of a Gaussian sample variance: σ² √(2 / (n − 1)).
double variance_standard_error(double variance, std::size_t count) {
  return variance * std::sqrt(2.0 / static_cast<double>(count - 1));
}

TEST(Log, SameSeedGivesTheSameBytesAndOtherSeedsDiffer) {
  Scenario scenario = default_scenario(Mission::kTurns);
  scenario.duration_s = 120.0;
  const std::string first = to_csv(simulate(scenario));
  const std::string second = to_csv(simulate(scenario));
  EXPECT_EQ(first, second);
  scenario.seed = 2;
  EXPECT_NE(first, to_csv(simulate(scenario)));
}

TEST(Log, NativeHeaderAndRowLayout) {
  Scenario scenario = default_scenario(Mission::kSurvey);
  scenario.duration_s = 60.0;
  const Table table = parse_csv(to_csv(simulate(scenario)));
  const std::vector<std::string> expected = {
      "time_s",           "lat_deg",        "lon_deg",       "sog_mps",
      "cog_deg",          "hdop",           "gps_mode",      "heading_deg",
      "throttle_pct",     "rudder_pct",     "true_lat_deg",  "true_lon_deg",
      "true_heading_deg", "true_speed_mps", "true_thrust_n", "true_yaw_torque_nm"};
  ASSERT_EQ(table.header, expected);
  double previous_time = -1.0;
  for (const auto& row : table.rows) {
    ASSERT_EQ(row.size(), expected.size());
    const double time = std::stod(row[0]);
    EXPECT_GE(time, previous_time) << "rows interleaved in time order";
    previous_time = time;
    const bool is_gps = !row[1].empty();
    const bool is_compass = !row[7].empty();
    EXPECT_NE(is_gps, is_compass) << "one sensor per row";
    for (int column = 1; column <= 6; ++column) EXPECT_EQ(row[column].empty(), !is_gps);
    if (is_gps) {
      EXPECT_EQ(row[6], "3");
      // Quantised to 1e-7°, written with 7 decimals.
      EXPECT_EQ(row[1].size() - row[1].find('.') - 1, 7u);
      EXPECT_EQ(row[2].size() - row[2].find('.') - 1, 7u);
    } else {
      const double heading = std::stod(row[7]);
      EXPECT_GE(heading, 0.0);
      EXPECT_LT(heading, 360.0);
      EXPECT_EQ(row[7].size() - row[7].find('.') - 1, 1u);
    }
    for (std::size_t column = 8; column < row.size(); ++column) EXPECT_FALSE(row[column].empty());
  }
}

TEST(Log, TimeInMicrosecondsFromTheScenarioStart) {
  Scenario scenario = default_scenario(Mission::kStraight);
  scenario.duration_s = 2.0;
  scenario.gps.timestamp_jitter_s = 0.0;
  const Table table = parse_csv(to_csv(simulate(scenario), TimeColumn::kUnixMicroseconds));
  ASSERT_EQ(table.header.front(), "time_us");
  EXPECT_EQ(table.rows.front()[0], "1718452800000000");
  EXPECT_EQ(table.rows.back()[0], "1718452802000000");
  scenario.start_time_s = 100.0;
  const Table shifted = parse_csv(to_csv(simulate(scenario)));
  EXPECT_EQ(shifted.rows.front()[0], "100");
  EXPECT_EQ(shifted.rows.back()[0], "102");
}

TEST(Log, ReducedFormatsOfTheIdentificationTests) {
  const Table tank = parse_csv(to_csv(simulate(default_scenario(Mission::kTankStep))));
  EXPECT_EQ(tank.header,
            (std::vector<std::string>{"time_s", "distance_m", "speed_mps", "input", "throttle_pct",
                                      "true_distance_m", "true_speed_mps", "true_thrust_n"}));
  EXPECT_EQ(tank.rows.size(), 151u);  // 15 s at 10 Hz, both ends included
  EXPECT_EQ(tank.rows.front()[3], "0");
  EXPECT_EQ(tank.rows.back()[3], "0.4");
  const Table yaw = parse_csv(to_csv(simulate(default_scenario(Mission::kYawRamp))));
  EXPECT_EQ(yaw.header, (std::vector<std::string>{"time_s", "heading_deg", "input", "throttle_pct",
                                                  "rudder_pct", "true_heading_deg",
                                                  "true_speed_mps", "true_yaw_torque_nm"}));
  EXPECT_EQ(yaw.rows.front()[2], "0");
  EXPECT_EQ(yaw.rows.back()[2], "0.15");
}

TEST(Sensors, NoiseFreeSensorsEqualTheTruth) {
  Scenario scenario = default_scenario(Mission::kTurns);
  scenario.duration_s = 300.0;
  scenario.gps.noise_variance_m2 = 0.0;
  scenario.gps.bias_std_m = 0.0;
  scenario.gps.quantization_deg = 0.0;
  scenario.gps.dropouts_per_hour = 0.0;
  scenario.gps.outlier_probability = 0.0;
  scenario.gps.sog_noise_std_mps = 0.0;
  scenario.gps.timestamp_jitter_s = 0.0;
  scenario.compass.noise_std_deg = 0.0;
  scenario.compass.bias_deg = 0.0;
  scenario.compass.bias_drift_std_deg = 0.0;
  scenario.compass.quantization_deg = 0.0;
  scenario.compass.timestamp_jitter_s = 0.0;
  const Table table = parse_csv(to_csv(simulate(scenario)));
  std::size_t gps_rows = 0, compass_rows = 0;
  for (const auto& row : table.rows) {
    if (!row[1].empty()) {
      ++gps_rows;
      EXPECT_EQ(row[1], row[10]) << "lat_deg = true_lat_deg";
      EXPECT_EQ(row[2], row[11]) << "lon_deg = true_lon_deg";
      EXPECT_NEAR(std::stod(row[3]), std::stod(row[13]), 1e-12) << "sog_mps = true_speed_mps";
    } else {
      ++compass_rows;
      EXPECT_EQ(row[7], row[12]) << "heading_deg = true_heading_deg";
    }
  }
  EXPECT_EQ(gps_rows, 1501u);  // 300 s at 5 Hz, no drop-outs
  EXPECT_EQ(compass_rows, 3001u);
}

TEST(Sensors, RatesNoiseAndJitterMatchTheConfiguration) {
  Scenario scenario = default_scenario(Mission::kTurns);
  scenario.duration_s = 7200.0;
  scenario.gps.bias_std_m = 0.0;  // white noise alone, measured against the truth
  scenario.gps.outlier_probability = 0.0;
  scenario.gps.dropouts_per_hour = 0.0;
  scenario.compass.bias_drift_std_deg = 0.0;  // white noise about the constant bias
  const SimulationResult result = simulate(scenario);
  const Table table = parse_csv(to_csv(result));
  GeographicLib::LocalCartesian local(scenario.origin.lat_deg, scenario.origin.lon_deg, 0.0);

  std::vector<double> north_error, east_error, sog_error, heading_error, gps_times, compass_times;
  for (const auto& row : table.rows) {
    const double time = std::stod(row[0]);
    if (!row[1].empty()) {
      gps_times.push_back(time);
      double east, north, up, true_east, true_north;
      local.Forward(std::stod(row[1]), std::stod(row[2]), 0.0, east, north, up);
      local.Forward(std::stod(row[10]), std::stod(row[11]), 0.0, true_east, true_north, up);
      north_error.push_back(north - true_north);
      east_error.push_back(east - true_east);
      if (time > 20.0) sog_error.push_back(std::stod(row[3]) - std::stod(row[13]));
    } else {
      compass_times.push_back(time);
      heading_error.push_back(angle_difference_deg(std::stod(row[7]), std::stod(row[12]) + 1.5));
    }
  }
  // Rates: every nominal instant k / rate in [0, T] produces one sample (the last one may be
  // jittered past the end).
  EXPECT_GE(gps_times.size(), 36000u);
  EXPECT_LE(gps_times.size(), 36001u);
  EXPECT_GE(compass_times.size(), 72000u);
  EXPECT_LE(compass_times.size(), 72001u);
  double largest_jitter = 0.0;
  for (std::size_t k = 0; k < compass_times.size(); ++k) {
    largest_jitter =
        std::max(largest_jitter, std::abs(compass_times[k] - 0.1 * static_cast<double>(k)));
  }
  EXPECT_LE(largest_jitter, 0.003 + 1e-6);
  EXPECT_GT(largest_jitter, 0.002) << "a few ms of jitter is there";

  // GPS white noise: variance 2.23 m² per axis (plus 1e-7° quantisation, ≈1e-5 m²).
  for (const auto* errors : {&north_error, &east_error}) {
    const Moments m = moments(*errors);
    EXPECT_NEAR(m.variance, 2.23, 4.0 * variance_standard_error(2.23, m.count));
    EXPECT_NEAR(m.mean, 0.0, 4.0 * std::sqrt(2.23 / static_cast<double>(m.count)));
  }
  // Compass: std 1° plus 0.1° quantisation (variance q²/12), about the 1.5° bias.
  const double compass_variance = 1.0 + 0.01 / 12.0;
  const Moments heading = moments(heading_error);
  EXPECT_NEAR(heading.variance, compass_variance,
              4.0 * variance_standard_error(compass_variance, heading.count));
  EXPECT_NEAR(heading.mean, 0.0,
              4.0 * std::sqrt(compass_variance / static_cast<double>(heading.count)));
  // Speed over ground: per-axis velocity noise 0.05 m/s projects onto the track as 0.05 m/s;
  // the cross-track part adds a second-order σ²/(2v) term that the mean absorbs.
  const Moments sog = moments(sog_error);
  EXPECT_NEAR(std::sqrt(sog.variance), 0.05, 0.05 * 0.05);
}

TEST(Sensors, DropoutsAndOutliersMatchTheConfiguration) {
  Scenario scenario = default_scenario(Mission::kTurns);
  scenario.duration_s = 7200.0;
  scenario.gps.dropouts_per_hour = 600.0;  // one gap per 6 s of fix on average
  scenario.gps.dropout_mean_s = 1.0;
  scenario.gps.outlier_probability = 0.01;
  const SimulationResult result = simulate(scenario);
  std::size_t fixes = 0, outliers = 0;
  for (const LogRow& row : result.rows) {
    if (row.kind != RowKind::kGps) continue;
    ++fixes;
    if (row.gps_outlier) ++outliers;
  }
  const double nominal = 36001.0;
  // Up and down periods alternate (exponential, means 1/rate and L): the long-run fraction of
  // time without fix is L / (1/rate + L). Its standard error over n ≈ T / (1/rate + L) cycles
  // (renewal-reward) is √(((1−f)² L² + f² / rate²) / n) / (1/rate + L).
  const double up_mean = 3600.0 / 600.0;
  const double down_mean = 1.0;
  const double cycle = up_mean + down_mean;
  const double expected_fraction = down_mean / cycle;
  const double cycles = scenario.duration_s / cycle;
  const double fraction_se = std::sqrt((std::pow((1 - expected_fraction) * down_mean, 2) +
                                        std::pow(expected_fraction * up_mean, 2)) /
                                       cycles) /
                             cycle;
  const double missing_fraction = 1.0 - static_cast<double>(fixes) / nominal;
  EXPECT_NEAR(missing_fraction, expected_fraction, 4.0 * fraction_se);
  // Outliers: binomial with p = 0.01 over the fixes present.
  const double n = static_cast<double>(fixes);
  EXPECT_NEAR(static_cast<double>(outliers), 0.01 * n, 4.0 * std::sqrt(n * 0.01 * 0.99));
}

TEST(Sensors, GpsBiasWandersWithTheConfiguredSpreadInASimulatedRun) {
  // With the white noise off, fix − truth is the Gauss–Markov error (stationary std σ, default
  // 1.5 m). Its samples are correlated over τ = 120 s, so 2 h hold about T / (2τ) = 30
  // independent samples per axis; the pooled std of 60 has a standard error σ / √(2 · 60)
  // ≈ 0.091 σ, and 4 of those is 0.37 σ. (test/sim/error_models_test.cpp checks the model
  // itself far more tightly; this checks that the simulator's fixes carry it.)
  Scenario scenario = default_scenario(Mission::kTurns);
  scenario.duration_s = 7200.0;
  scenario.gps.noise_variance_m2 = 0.0;
  scenario.gps.outlier_probability = 0.0;
  const double sigma = scenario.gps.bias_std_m;
  const SimulationResult result = simulate(scenario);
  std::vector<double> errors;
  for (const LogRow& row : result.rows) {
    if (row.kind != RowKind::kGps) continue;
    errors.push_back(row.gps_north_m - row.true_north_m);
    errors.push_back(row.gps_east_m - row.true_east_m);
  }
  double sum_squares = 0.0;
  for (const double e : errors) sum_squares += e * e;
  EXPECT_NEAR(std::sqrt(sum_squares / static_cast<double>(errors.size())), sigma,
              4.0 * sigma / std::sqrt(2.0 * 60.0));
}

}  // namespace
}  // namespace jaia_aie::sim
