// The plausibility checks (log/plausibility.cpp) stay silent on the project's own logs: the
// shipped CSV samples, every simulator mission, and, when ../shared/realdata is present, the
// real BlueBoat logs (native conversions, and the published tables read with
// data/configs/blueboat_csv.json, which must give the native conversion's grid).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "log/plausibility.hpp"
#include "log_testing.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::test {
namespace {

using sim::Mission;
using sim::TimeColumn;

std::string project_dir() {
  const char* dir = std::getenv("JAIA_AIE_SOURCE_DIR");
  return dir != nullptr ? dir : JAIA_AIE_SOURCE_DIR_FALLBACK;
}

std::string plausibility_warnings(const LogSummary& summary) {
  std::string out;
  for (const std::string& w : summary.warnings)
    if (w.find(log::kPlausibilityPrefix) != std::string::npos) out += w + "\n";
  return out;
}

TEST(PlausibilityShipped, NoneFiresOnTheSamplesInData) {
  int logs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(project_dir() + "/data")) {
    if (entry.path().extension() != ".csv") continue;
    std::ifstream in(entry.path());
    std::string header;
    std::getline(in, header);
    if (header.find("lat_deg") == std::string::npos) continue;  // a tank log, for identify
    LogSummary summary;
    read_grid(entry.path().string(), default_config(), &summary);
    EXPECT_EQ(plausibility_warnings(summary), "") << entry.path();
    ++logs;
  }
  EXPECT_GE(logs, 2);  // lake_turns, straight_run (the others are tank logs)
}

TEST(PlausibilityShipped, NoneFiresOnTheSimulatorsMissions) {
  ScratchDir dir;
  // The tank missions have no fixes (identify logs): not replayed.
  for (const Mission mission :
       {Mission::kTurns, Mission::kStraight, Mission::kZigzag, Mission::kSurvey}) {
    for (const TimeColumn time : {TimeColumn::kSeconds, TimeColumn::kUnixMicroseconds}) {
      std::ostringstream text;
      sim::simulate_to_csv(sim::default_scenario(mission), time, text);
      const std::string path = dir.write(sim::mission_name(mission) + ".csv", text.str());
      LogSummary summary;
      read_grid(path, default_config(), &summary);
      EXPECT_EQ(plausibility_warnings(summary), "") << sim::mission_name(mission);
    }
  }
}

std::filesystem::path blueboat_dir() {
  return std::filesystem::path(project_dir()) / ".." / "shared" / "realdata" / "blueboat";
}

TEST(PlausibilityShipped, NoneFiresOnTheRealBlueBoatLogs) {
  if (!std::filesystem::is_directory(blueboat_dir()))
    GTEST_SKIP() << blueboat_dir() << " absent (real logs are kept outside the repository)";
  const Config foreign = load_config(project_dir() + "/data/configs/blueboat_csv.json");
  int logs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(blueboat_dir())) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".csv") continue;
    LogSummary summary;
    read_grid(entry.path().string(), name.rfind("fixed_", 0) == 0 ? foreign : default_config(),
              &summary);
    EXPECT_EQ(plausibility_warnings(summary), "") << name;
    ++logs;
  }
  EXPECT_GE(logs, 2);
}

// docs/configuration.md shows the shipped configuration: the same JSON.
TEST(BlueBoatCsv, DocsShowTheShippedConfiguration) {
  std::ifstream docs(project_dir() + "/docs/configuration.md");
  const std::string text((std::istreambuf_iterator<char>(docs)), std::istreambuf_iterator<char>());
  const std::size_t link = text.find("(../data/configs/blueboat_csv.json)");
  ASSERT_NE(link, std::string::npos);
  const std::size_t start = text.find("```json\n", link);
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = text.find("```", start + 8);
  std::ifstream shipped(project_dir() + "/data/configs/blueboat_csv.json");
  EXPECT_EQ(nlohmann::json::parse(text.substr(start + 8, end - start - 8)),
            nlohmann::json::parse(shipped));
}

TEST(BlueBoatCsv, PublishedTableReplaysAsItsNativeConversion) {
  const auto published = blueboat_dir() / "fixed_00000235.csv";
  const auto native = blueboat_dir() / "blueboat_235.csv";
  if (!std::filesystem::exists(published) || !std::filesystem::exists(native))
    GTEST_SKIP() << blueboat_dir() << " absent (real logs are kept outside the repository)";
  const auto a = read_grid(native.string(), default_config());
  const auto b =
      read_grid(published.string(), load_config(project_dir() + "/data/configs/blueboat_csv.json"));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 500u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    // The conversion rounded the time to 1 ms (the table's ms carry .825: a constant 0.175 ms,
    // gone in t_s, which counts from the first grid time) and kept lat/lon as published.
    EXPECT_NEAR(a[k].t_s, b[k].t_s, 1e-9) << k;
    EXPECT_NEAR(a[k].log_time_s, b[k].log_time_s, 0.5e-3) << k;
    // The same fixes at the same relative times: only round-off differs (1e-9 m).
    EXPECT_NEAR(a[k].north_meas_m, b[k].north_meas_m, 1e-6) << k;
    EXPECT_NEAR(a[k].east_meas_m, b[k].east_meas_m, 1e-6) << k;
    // The conversion wrote the heading with 4 decimals: ≤ 5e-5° of rounding.
    EXPECT_NEAR(a[k].heading_meas_rad, b[k].heading_meas_rad, 6e-5 * kDeg) << k;
    // Commands: PWM integers → multiples of 0.125 %, exact in binary; the conversion printed
    // them in full.
    EXPECT_NEAR(a[k].throttle_pct, b[k].throttle_pct, 1e-9) << k;
    EXPECT_NEAR(a[k].rudder_pct, b[k].rudder_pct, 1e-9) << k;
  }
}

}  // namespace
}  // namespace jaia_aie::test
