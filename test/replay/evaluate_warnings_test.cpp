// What `evaluate` warns of, in both modes (docs/evaluation.md): the warnings replay gives for the
// same run (the filters' fault bits, the navigation filter's), on stderr and in the JSON; with
// --withhold also an input estimate that runs against its command beyond chance, whose band
// (CommandCorrelation::lower_quantile) is checked here against independent AR(1) series.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log_testing.hpp"
#include "replay/evaluation.hpp"
#include "replay/replay.hpp"
#include "replay/withhold.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::test {
namespace {

/// 200 s of 10 s legs, throttle and heading both changing (each command's lag-1
/// autocorrelation on the grid 0.65–0.92), the simulator's consumer-grade GPS; the log's
/// throttle_pct and rudder_pct multiplied by `command_sign`.
std::string legs_log(const ScratchDir& dir, const std::string& name, double command_sign) {
  std::string legs;
  for (int i = 0; i < 20; ++i) {
    const int heading[] = {0, 50, 20, 80}, throttle[] = {30, 60, 45};
    legs += std::string(i == 0 ? "" : ",") + R"({"duration_s": 10, "heading_deg": )" +
            std::to_string(heading[i % 4]) + R"(, "throttle_pct": )" +
            std::to_string(throttle[i % 3]) + "}";
  }
  const std::string scenario = R"({"mission": "legs", "duration_s": 200, "seed": 11,
    "mission_settings": {"initial_heading_deg": 0, "legs": [)" +
                               legs + "]}}";
  const std::string path = dir.file(name);
  {
    std::ofstream out(path, std::ios::binary);
    sim::simulate_to_csv(sim::scenario_from_json_text(scenario, "legs.json", {}),
                         sim::TimeColumn::kSeconds, out);
  }
  std::vector<std::vector<std::string>> rows = read_csv(path);
  const int columns[] = {column_index(rows[0], "throttle_pct"),
                         column_index(rows[0], "rudder_pct")};
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (const int c : columns)
      if (r > 0 && !rows[r][c].empty()) rows[r][c] = fixed(command_sign * std::stod(rows[r][c]), 6);
    for (std::size_t c = 0; c < rows[r].size(); ++c) out << (c == 0 ? "" : ",") << rows[r][c];
    out << '\n';
  }
  return path;
}

// With a GPS σ 13× the simulator's, the GPS's mean NIS falls far below χ²'s band: evaluate says
// so as replay does, per lane when comparing the surge measurements; with the default σ, nothing.
TEST(EvaluateWarnings, TheNavigationFiltersWarningsAreNotPassedOnQuietly) {
  const ScratchDir dir;
  const std::string log = legs_log(dir, "legs.csv", 1.0);
  EvaluateOptions options;
  options.log_path = log;
  options.warnings = false;
  const EvaluateResult plain = run_evaluate(default_config(), options);
  EXPECT_TRUE(plain.warnings.empty()) << plain.warnings.front();
  EXPECT_TRUE(plain.json.at("warnings").empty());

  Config wide = default_config();
  wide.navigation.gps_sd_m = 20.0;
  const EvaluateResult result = run_evaluate(wide, options);
  EXPECT_TRUE(has_warning(result.warnings, "navigation gps: mean NIS")) << result.warnings.size();
  EXPECT_EQ(result.json.at("warnings").get<std::vector<std::string>>(), result.warnings);

  options.compare_measurements = true;
  const EvaluateResult both = run_evaluate(wide, options);
  EXPECT_TRUE(has_warning(both.warnings, "gps_difference: navigation gps: mean NIS"));
  EXPECT_TRUE(has_warning(both.warnings, "sog: navigation gps: mean NIS"));
  EXPECT_TRUE(has_warning(both.json.at("sog").at("warnings").get<std::vector<std::string>>(),
                          "navigation gps: mean NIS"));
}

// The same motion logged with its commands' sign turned: the input estimates do not read the
// commands (the default configuration), so each correlation is exactly the other's negative, and
// only the turned log warns, once per estimate and channel.
TEST(EvaluateWarnings, AnInputEstimateAgainstItsCommandIsWarnedOf) {
  const ScratchDir dir;
  WithholdOptions options;
  options.warnings = false;
  options.log_path = legs_log(dir, "legs.csv", 1.0);
  const WithholdResult logged = run_withheld_evaluation(default_config(), options);
  options.log_path = legs_log(dir, "turned.csv", -1.0);
  const WithholdResult turned = run_withheld_evaluation(default_config(), options);
  const nlohmann::json& a = logged.json.at("command_correlation");
  const nlohmann::json& b = turned.json.at("command_correlation");
  for (const char* pair : {"surge_vs_throttle", "heading_vs_rudder"}) {
    for (const char* filter : {"aie", "augkf"}) {
      // Measured 0.54–0.86: each estimate follows its command, so the turned log's runs against
      // it by as much.
      EXPECT_GT(a.at(pair).at(filter).get<double>(), 0.4) << pair << " " << filter;
      EXPECT_DOUBLE_EQ(b.at(pair).at(filter).get<double>(), -a.at(pair).at(filter).get<double>());
    }
  }
  EXPECT_FALSE(has_warning(logged.warnings, "against its command"));
  for (const char* text : {"aie surge input against the throttle", "augkf surge input against",
                           "aie heading input against the rudder", "augkf heading input against"})
    EXPECT_TRUE(has_warning(turned.warnings, text)) << text;
  EXPECT_EQ(turned.json.at("warnings").get<std::vector<std::string>>(), turned.warnings);
}

/// An AR(1) series x_k = φ x_{k−1} + e_k, started in its stationary distribution.
std::vector<double> ar1(double phi, int n, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  std::vector<double> x(static_cast<std::size_t>(n));
  x[0] = normal(random) / std::sqrt(1.0 - phi * phi);
  for (int k = 1; k < n; ++k) x[k] = phi * x[k - 1] + normal(random);
  return x;
}

// The band against independent AR(1) pairs as autocorrelated as the BlueBoat's (φ 0.9 and 0.8,
// N = 300) and nearly white (0.1, 0.1): an unrelated pair falls below it about 0.1 % of the time.
// Over 4,000 pairs that is 4 expected; 12 or more has a probability of 0.1 % (Poisson(4)), so
// more means the band is too narrow. And it is not vacuous: its implied σ of r, quantile / z,
// is within 25 % of the σ the pairs show (Bartlett's AR(1) formula and the estimated φ are
// approximations; a band twice too wide would fail).
TEST(CommandCorrelation, AnUnrelatedPairFallsBelowTheBandOnePerMille) {
  std::mt19937_64 random(20261225);
  for (const auto& [phi_e, phi_c] : {std::pair{0.9, 0.8}, std::pair{0.1, 0.1}}) {
    int below = 0;
    double sum_squares = 0.0, sum_band = 0.0;
    constexpr int kPairs = 4000, kSteps = 300;
    for (int trial = 0; trial < kPairs; ++trial) {
      const std::vector<double> e = ar1(phi_e, kSteps, random), c = ar1(phi_c, kSteps, random);
      CommandCorrelation correlation;
      for (int k = 0; k < kSteps; ++k) correlation.add(e[k], c[k]);
      const double r = correlation.pearson(), quantile = correlation.lower_quantile();
      ASSERT_TRUE(std::isfinite(r) && std::isfinite(quantile));
      below += r < quantile;
      sum_squares += r * r;
      sum_band += -quantile / 3.090;
    }
    const double sd = std::sqrt(sum_squares / kPairs), band_sd = sum_band / kPairs;
    EXPECT_LT(below, 12) << phi_e << " " << phi_c;
    EXPECT_NEAR(band_sd / sd, 1.0, 0.25) << phi_e << " " << phi_c << ": " << band_sd << " " << sd;
  }
}

// Too few independent pairs to judge: no band (and so no warning), not a band of nothing.
TEST(CommandCorrelation, NoBandWithoutEnoughIndependentPairs) {
  CommandCorrelation ramp;
  for (int k = 0; k < 50; ++k) ramp.add(k, -k);  // φ ≈ 1: one independent pair at most
  EXPECT_NEAR(ramp.pearson(), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(ramp.lower_quantile()));
  CommandCorrelation two;
  two.add(1.0, 2.0);
  two.add(2.0, 1.0);
  EXPECT_TRUE(std::isnan(two.pearson()));
}

}  // namespace
}  // namespace jaia_aie::test
