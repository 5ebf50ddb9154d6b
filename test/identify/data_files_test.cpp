// The simulator's shipped step and ramp tests (data/tank_step.csv, data/yaw_ramp.csv): the
// identified a must lie within 10 % of the simulated vehicle's small-signal value stated in
// data/README.md; with the onset fixed at the known switch time, the fit must reproduce the
// README's own independent fit (golden-section search on the same least-squares problem).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "identify/experiment.hpp"

namespace jaia_aie::identify {
namespace {

std::string data_dir() {
  const char* source = std::getenv("JAIA_AIE_SOURCE_DIR");
  return std::string(source ? source : ".") + "/data/";
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

/// From the README's reference table, the row "| `FILE` | CHANNEL `a` | … |": the number at
/// the start of cell `cell` (0-based after the file cell).
std::optional<double> readme_value(const std::string& file, const std::string& channel, int cell) {
  std::ifstream readme(data_dir() + "README.md");
  std::string line;
  while (std::getline(readme, line)) {
    if (line.find("| `" + file + "` | " + channel + " `a`") != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string text;
    while (std::getline(row, text, '|')) cells.push_back(text);
    // cells[0] is empty (leading '|'), cells[1] the file, cells[2] the quantity.
    const auto index = static_cast<std::size_t>(3 + cell);
    if (index >= cells.size()) return std::nullopt;
    std::smatch match;
    if (std::regex_search(cells[index], match, std::regex(R"(([0-9]+\.[0-9]+))")))
      return std::stod(match[1]);
  }
  return std::nullopt;
}

constexpr int kNoisyFitCell = 1;
constexpr int kSmallSignalCell = 2;

TEST(ShippedData, TankStepRecoversTheSmallSignalA) {
  const std::string path = data_dir() + "tank_step.csv";
  if (!exists(path)) GTEST_SKIP() << path << " not shipped yet";
  const auto small_signal = readme_value("tank_step.csv", "surge", kSmallSignalCell);
  ASSERT_TRUE(small_signal) << "no small-signal surge a in data/README.md";
  const ExperimentData data = load_step_data(CsvTable::read(path), std::nullopt);
  EXPECT_DOUBLE_EQ(data.input, 0.4);  // from the input column
  const FitReport report = fit_experiment(data, {}, {});
  EXPECT_NEAR(report.a.value, *small_signal, 0.10 * *small_signal);
  std::cout << "tank_step: a = " << report.a.value << " (small-signal " << *small_signal << ")\n";

  // The README's fit: t0 known (1.0 s), a constant before the step (our fitted v0).
  const auto noisy_fit = readme_value("tank_step.csv", "surge", kNoisyFitCell);
  ASSERT_TRUE(noisy_fit);
  ExperimentOptions known_onset;
  known_onset.t0 = 1.0;
  known_onset.fit_initial_rate = true;
  EXPECT_NEAR(fit_experiment(data, known_onset, {}).a.value, *noisy_fit, 0.005 * *noisy_fit);
}

TEST(ShippedData, YawRampRecoversTheSmallSignalA) {
  const std::string path = data_dir() + "yaw_ramp.csv";
  if (!exists(path)) GTEST_SKIP() << path << " not shipped yet";
  const auto small_signal = readme_value("yaw_ramp.csv", "heading", kSmallSignalCell);
  ASSERT_TRUE(small_signal) << "no small-signal heading a in data/README.md";
  const ExperimentData data = load_ramp_data(CsvTable::read(path), std::nullopt);
  const FitReport report = fit_experiment(data, {}, {});
  EXPECT_NEAR(report.a.value, *small_signal, 0.10 * *small_signal);
  std::cout << "yaw_ramp: a = " << report.a.value << " (small-signal " << *small_signal << ")\n";

  const auto noisy_fit = readme_value("yaw_ramp.csv", "heading", kNoisyFitCell);
  ASSERT_TRUE(noisy_fit);
  ExperimentOptions known_onset;
  known_onset.t0 = 10.0;
  EXPECT_NEAR(fit_experiment(data, known_onset, {}).a.value, *noisy_fit, 0.005 * *noisy_fit);
}

}  // namespace
}  // namespace jaia_aie::identify
