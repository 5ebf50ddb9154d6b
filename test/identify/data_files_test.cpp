// The simulator's shipped step and ramp tests (data/tank_step.csv, data/yaw_ramp.csv): the
// identified a must lie within 10 % of the simulated vehicle's small-signal value stated in
// data/README.md; with the onset fixed at the known switch time, the fit must agree with the
// README's own t0-known reference (its golden-section fit to the noise-free truth) within the
// seed-to-seed spread it states.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "identify/experiment.hpp"

namespace jaia_aie::identify {
namespace {

std::string data_dir() {
  const char* source = std::getenv("JAIA_AIE_SOURCE_DIR");
  return std::string(source ? source : ".") + "/data/";
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

/// From the README's reference table, the row "| `FILE` | CHANNEL `a` | … |": the first number
/// of cell `cell` after the quantity (0: the t0-known reference), or of the last cell (-1: the
/// vehicle's small-signal value).
std::optional<double> readme_value(const std::string& file, const std::string& channel, int cell) {
  std::ifstream readme(data_dir() + "README.md");
  std::string line;
  while (std::getline(readme, line)) {
    if (line.find("| `" + file + "` | " + channel + " `a`") != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string text;
    while (std::getline(row, text, '|'))
      if (text.find_first_not_of(" ") != std::string::npos) cells.push_back(text);
    // cells[0] is the file, cells[1] the quantity.
    const std::size_t index = cell < 0 ? cells.size() - 1 : static_cast<std::size_t>(2 + cell);
    if (index < 2 || index >= cells.size()) return std::nullopt;
    const std::string& cell_text = cells[index];
    const auto digit = cell_text.find_first_of("0123456789");
    if (digit != std::string::npos) return std::stod(cell_text.substr(digit));
  }
  return std::nullopt;
}

constexpr int kKnownOnsetCell = 0;
constexpr int kSmallSignalCell = -1;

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

  // The README's t0-known reference (a fit to the noise-free truth column, a constant before
  // the step = our fitted v0). The README's spread of this fit over seeds is 0.6 % (1σ): 3 %.
  const auto known_reference = readme_value("tank_step.csv", "surge", kKnownOnsetCell);
  ASSERT_TRUE(known_reference);
  ExperimentOptions known_onset;
  known_onset.t0 = 1.0;
  known_onset.fit_initial_rate = true;
  EXPECT_NEAR(fit_experiment(data, known_onset, {}).a.value, *known_reference,
              0.03 * *known_reference);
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

  // The t0-known reference; the README's spread over seeds is 4 % (1σ): 10 %.
  const auto known_reference = readme_value("yaw_ramp.csv", "heading", kKnownOnsetCell);
  ASSERT_TRUE(known_reference);
  ExperimentOptions known_onset;
  known_onset.t0 = 10.0;
  EXPECT_NEAR(fit_experiment(data, known_onset, {}).a.value, *known_reference,
              0.10 * *known_reference);
}

}  // namespace
}  // namespace jaia_aie::identify
