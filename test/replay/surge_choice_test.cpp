// surge.measurement "auto" (the default): the log chooses at its first grid step with a surge
// increment, "sog" where that step has one from the speed over ground, else "gps_along_heading"
// (log/grid_step.hpp, SurgeMeasurementChoice). The replay it gives must be, byte for byte, the
// replay of the measurement it chose, named in summary.json: the filters that wait for the
// choice have seen only steps without an increment by then.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "config/config.hpp"
#include "log/grid_step.hpp"
#include "log/log_reader.hpp"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {
namespace {

constexpr double kNoIncrement = std::numeric_limits<double>::quiet_NaN();

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Replayed {
  std::string estimates;
  nlohmann::json summary;
};

Replayed replay(const Config& config, const std::string& log, const ScratchDir& dir,
                const std::string& name) {
  ReplayOptions options;
  options.log_path = log;
  options.output_dir = dir.file(name);
  options.warnings = false;
  options.trace = true;
  const ReplayResult result = run_replay(config, options);
  return {file_text(dir.file(name + "/estimates.csv")), result.summary};
}

/// The synthetic log with the sog_mps cells of the rows `blank(row)` says (from 0) left empty,
/// the column kept (as in a converted log: all of them).
template <class Blank>
std::string without_sog_values(const std::string& path, const std::string& out_path, Blank blank) {
  return rewrite_csv_column(path, out_path, "sog_mps", [&](int row, const std::string& cell) {
    return blank(row) ? std::string() : cell;
  });
}

std::string without_sog_values(const std::string& path, const std::string& out_path) {
  return without_sog_values(path, out_path, [](int) { return true; });
}

void expect_same_replay(const Replayed& automatic, const Replayed& chosen, const char* name) {
  EXPECT_EQ(automatic.summary.at("surge_measurement"), name);
  EXPECT_EQ(chosen.summary.at("surge_measurement"), name);
  EXPECT_EQ(automatic.summary.at("config").at("surge").at("measurement"), "auto");
  EXPECT_EQ(automatic.summary.at("steps_without_measurement"),
            chosen.summary.at("steps_without_measurement"));
  EXPECT_EQ(automatic.summary.at("status_counts"), chosen.summary.at("status_counts"));
  EXPECT_EQ(automatic.summary.at("innovation_rms"), chosen.summary.at("innovation_rms"));
  EXPECT_TRUE(automatic.estimates == chosen.estimates) << "estimates.csv differ";
}

TEST(SurgeChoice, ALogWithSpeedOverGroundIsReplayedAsSog) {
  const ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 600;
  log.seed = 11;
  const std::string path = write_synthetic_log_file(dir.file("sog.csv"), log);
  const Replayed automatic = replay(default_config(), path, dir, "auto");
  const Replayed sog =
      replay(with_surge_measurement(default_config(), SurgeMeasurement::kSog), path, dir, "sog");
  expect_same_replay(automatic, sog, "sog");
  // The choice matters: the GPS differences give other surge estimates.
  const Replayed gps = replay(
      with_surge_measurement(default_config(), SurgeMeasurement::kGpsDifference), path, dir, "gps");
  EXPECT_FALSE(gps.estimates == sog.estimates);
}

// The reader chooses as the filters do: its dS_meas_m (what `identify log` fits) and the summary.
TEST(SurgeChoice, TheReadersMeasurementIsTheChoice) {
  const ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 300;
  const std::string path = write_synthetic_log_file(dir.file("sog.csv"), log);
  int increments = 0;
  const LogSummary summary = read_log_grid(path, default_config(), [&](const GridStep& g) {
    EXPECT_TRUE(std::isnan(g.dS_meas_m) ? std::isnan(g.dS_sog_m) : g.dS_meas_m == g.dS_sog_m);
    increments += std::isfinite(g.dS_meas_m) && g.dS_meas_m != g.dS_gps_difference_m ? 1 : 0;
  });
  EXPECT_EQ(summary.surge_measurement, SurgeMeasurement::kSog);
  EXPECT_GT(increments, 40);  // the speed's, not the fixes' distance
}

TEST(SurgeChoice, AnEmptyOrMissingSogColumnIsReplayedAsGpsAlongHeading) {
  const ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 600;
  log.seed = 12;
  const std::string path =
      without_sog_values(write_synthetic_log_file(dir.file("sog.csv"), log), dir.file("empty.csv"));
  const Config along = with_surge_measurement(default_config(), SurgeMeasurement::kGpsAlongHeading);
  expect_same_replay(replay(default_config(), path, dir, "auto"), replay(along, path, dir, "along"),
                     "gps_along_heading");
  log.sog = false;
  const std::string no_column = write_synthetic_log_file(dir.file("no_sog.csv"), log);
  expect_same_replay(replay(default_config(), no_column, dir, "auto2"),
                     replay(along, no_column, dir, "along2"), "gps_along_heading");
  // The choice matters: the fixes' distance gives other surge estimates.
  const Config gps = with_surge_measurement(default_config(), SurgeMeasurement::kGpsDifference);
  EXPECT_FALSE(replay(gps, no_column, dir, "gps2").estimates ==
               replay(along, no_column, dir, "along3").estimates);
}

// A choice made at the first increment that does not fit the rest of the log is warned about:
// SOG only in the first 10 s, or only after them (by tune's rule: SOG is data where it has an
// increment on at least half as many steps as the GPS difference).
TEST(SurgeChoice, AChoiceTheRestOfTheLogContradictsIsWarnedAbout) {
  const ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 600;
  const std::string full = write_synthetic_log_file(dir.file("sog.csv"), log);
  auto warnings_of = [&](const std::string& path) {
    ReplayOptions options;
    options.log_path = path;
    options.output_dir = dir.file("out_" + std::filesystem::path(path).stem().string());
    options.warnings = false;
    const ReplayResult result = run_replay(default_config(), options);
    std::string all;
    for (const auto& w : result.summary.at("input").at("warnings")) all += w.get<std::string>();
    return std::make_pair(result.summary.at("surge_measurement").get<std::string>(), all);
  };
  const auto early = warnings_of(
      without_sog_values(full, dir.file("early.csv"), [](int row) { return row >= 100; }));
  EXPECT_EQ(early.first, "sog");
  EXPECT_NE(early.second.find("surge.measurement \"auto\" took the speed over ground"),
            std::string::npos)
      << early.second;
  const auto late = warnings_of(
      without_sog_values(full, dir.file("late.csv"), [](int row) { return row < 100; }));
  EXPECT_EQ(late.first, "gps_along_heading");
  EXPECT_NE(late.second.find("set surge.measurement \"sog\""), std::string::npos) << late.second;
  EXPECT_EQ(warnings_of(full).second.find("surge.measurement"), std::string::npos);
}

GridStep step_with(double gps_difference_m, double sog_m) {
  GridStep g;
  g.dS_gps_difference_m = g.dS_gps_along_heading_m = gps_difference_m;
  g.dS_sog_m = sog_m;
  return g;
}

TEST(SurgeChoice, TheFirstStepWithAnIncrementDecides) {
  SurgeMeasurementChoice gps_first;
  EXPECT_FALSE(
      gps_first.see(step_with(kNoIncrement, kNoIncrement)));  // step 0: no increment of any kind
  EXPECT_EQ(gps_first.measurement(), SurgeSource::kGpsAlongHeading);
  EXPECT_TRUE(gps_first.see(step_with(1.0, kNoIncrement)));
  EXPECT_TRUE(gps_first.see(step_with(1.0, 1.0)));  // SOG appearing later changes nothing
  EXPECT_EQ(gps_first.measurement(), SurgeSource::kGpsAlongHeading);

  SurgeMeasurementChoice sog_first;
  EXPECT_FALSE(sog_first.see(step_with(kNoIncrement, kNoIncrement)));
  EXPECT_TRUE(sog_first.see(step_with(kNoIncrement, 0.5)));  // a fix missing, the speed there
  EXPECT_TRUE(sog_first.see(step_with(1.0, kNoIncrement)));
  EXPECT_EQ(sog_first.measurement(), SurgeSource::kSog);

  SurgeMeasurementChoice both;
  EXPECT_TRUE(both.see(step_with(1.0, 0.5)));
  EXPECT_EQ(both.measurement(), SurgeSource::kSog);
}

}  // namespace
}  // namespace jaia_aie::test
