// The surge input estimate of a boat that goes astern slowly, on a simulator log whose true
// thrust is known (docs/algorithm.md §2, "gps_along_heading"): with the fixes' difference along
// the heading the estimate keeps the thrust's sign; with their distance, signed by
// TravelDirection only once the boat has moved 0.6 m in 2.7 s, the slow astern legs read ahead.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config/config.hpp"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::test {
namespace {

// Four times 30 s ahead at 40 % and 30 s astern at −28 % (just outside the motor's dead band),
// consumer-grade fixes (the simulator's default GPS): astern, the boat makes 0.2–0.4 m per step
// against a fix noise of 1.5 m.
constexpr const char* kSlowAstern = R"({"mission": "legs", "duration_s": 240, "seed": 7,
  "mission_settings": {"initial_heading_deg": 30, "legs": [
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": 40},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": -28},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": 40},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": -28},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": 40},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": -28},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": 40},
    {"duration_s": 30, "heading_deg": 30, "throttle_pct": -28}]}})";

struct InputCorrelation {
  double aie = 0.0, augkf = 0.0;
};

InputCorrelation surge_input_correlation(const std::string& log, SurgeMeasurement measurement) {
  Config config = default_config();
  config = with_surge_measurement(config, measurement);
  EvaluateOptions options;
  options.log_path = log;
  options.warnings = false;
  const nlohmann::json j = run_evaluate(config, options).json;
  const nlohmann::json& surge = j.at("input_correlation").at("surge");
  return {surge.at("aie").get<double>(), surge.at("augkf").get<double>()};
}

TEST(SurgeSign, InputEstimateFollowsTheThrustAstern) {
  ScratchDir dir;
  const std::string path = dir.file("slow_astern.csv");
  {
    std::ofstream out(path, std::ios::binary);
    sim::simulate_to_csv(sim::scenario_from_json_text(kSlowAstern, "slow_astern.json", {}),
                         sim::TimeColumn::kSeconds, out);
  }
  const InputCorrelation distance = surge_input_correlation(path, SurgeMeasurement::kGpsDifference);
  const InputCorrelation along = surge_input_correlation(path, SurgeMeasurement::kGpsAlongHeading);
  // Measured (seed 7; seeds 5, 6, 8 alike within 0.03): along the heading AIE 0.78, augmented
  // KF 0.55; the distance 0.57, 0.26. The bounds sit below the four seeds' lowest (0.76, 0.54)
  // and the gain below their smallest (0.14, 0.27): a fixed seed, so they fail only when the
  // sign of the slow astern legs is lost again.
  EXPECT_GE(along.aie, 0.70);
  EXPECT_GE(along.augkf, 0.45);
  EXPECT_GE(along.aie - distance.aie, 0.10);
  EXPECT_GE(along.augkf - distance.augkf, 0.20);
}

}  // namespace
}  // namespace jaia_aie::test
