// The navigation filter and smoother in `evaluate` on full-simulator logs (sim/simulator.hpp:
// 3-DOF vehicle with sway, heading PID, motor ramp, current, correlated GPS error, drifting
// compass): the consistency bar on the mission with the hardest manoeuvres. Unlike
// test/core/navigation_consistency_test.cpp, whose truth has the filter's own structure, this
// truth does not, so it catches a process model that is too confident for the real vehicle (it
// failed before the yaw-rate random walk was derived from the vehicle's full-rudder turn:
// pooled 80 %, seed 33 alone 42 %; docs/navigation.md, "Defaults").
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "config/config.hpp"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::test {
namespace {

struct Pooled {
  double inside_smoothed = 0, inside_filtered = 0;
  double compass_heading2 = 0, filter_heading2 = 0, smoother_heading2 = 0;
  int runs = 0;
};

void add_run(const ScratchDir& dir, sim::Mission mission, std::uint64_t seed, Pooled& pooled) {
  sim::Scenario scenario = sim::default_scenario(mission);
  scenario.seed = seed;
  scenario.duration_s = 600.0;
  const std::string path = dir.file("run" + std::to_string(seed) + ".csv");
  {
    std::ofstream out(path, std::ios::binary);
    sim::simulate_to_csv(scenario, sim::TimeColumn::kSeconds, out);
  }
  EvaluateOptions options;
  options.log_path = path;
  options.warnings = false;
  const nlohmann::json j = run_evaluate(default_config(), options).json;
  const nlohmann::json& c = j.at("consistency");
  const nlohmann::json& heading = j.at("rmse").at("heading_deg");
  pooled.inside_smoothed += c.at("smooth").at("position_inside_95_ellipse").get<double>();
  pooled.inside_filtered += c.at("nav").at("position_inside_95_ellipse").get<double>();
  auto squared = [](double v) { return v * v; };
  pooled.compass_heading2 += squared(heading.at("meas").get<double>());
  pooled.filter_heading2 += squared(heading.at("nav").get<double>());
  pooled.smoother_heading2 += squared(heading.at("smooth").get<double>());
  ++pooled.runs;
}

// Four 600 s `turns` runs (45–180° turns every 20–40 s, hard over at 2 m/s). One run holds only
// ~5 independent samples of the fixes' 120 s correlated error, so the fraction is pooled over
// the runs (equal lengths: the mean of the fractions); per run it scatters by several points.
// Measured (seeds 31–34): 99.3 % smoothed, 93.9 % forward; before the fix 80.0 % smoothed.
// The lower bound is the 90 %; the upper bound catches a covariance inflated until
// nothing can be outside (the 99 % of the issue is missed by less than one run's scatter).
// Heading: the forward filter lagged every turn (3.3° RMS against 2.6° for the raw compass
// before; 1.3° after), so it must beat the raw compass, and the smoother the filter.
TEST(NavigationOnSimulatorLogs, TurnsAreConsistentAndBeatTheCompass) {
  const ScratchDir dir;
  Pooled pooled;
  for (std::uint64_t seed = 31; seed <= 34; ++seed)
    add_run(dir, sim::Mission::kTurns, seed, pooled);
  const double n = pooled.runs;
  const double inside = pooled.inside_smoothed / n;
  EXPECT_GE(inside, 0.90);
  EXPECT_LE(inside, 0.999);
  EXPECT_GE(pooled.inside_filtered / n, 0.90);
  EXPECT_LT(pooled.filter_heading2, pooled.compass_heading2);
  EXPECT_LT(pooled.smoother_heading2, pooled.filter_heading2);
  std::printf("turns, seeds 31-34: inside the 95 %% ellipse %.3f smoothed, %.3f forward\n", inside,
              pooled.inside_filtered / n);
}

}  // namespace
}  // namespace jaia_aie::test
