// `evaluate --withhold` (replay/withhold.hpp) on a synthetic log without truth: the hidden fixes
// are exactly those of the documented blocks, are hidden from the filter (hiding more changes
// the forward filter's error against them), the straight line between fixes is scored, and the
// commands' correlations are there; with a driven surge input the increment filters lose them
// too; an impossible pattern is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "replay/withhold.hpp"
#include "scratch_dir.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie {
namespace {

std::string synthetic_path(const test::ScratchDir& scratch) {
  SyntheticLogOptions options;
  options.rows = 3000;  // 300 s at 10 Hz, a fix every 0.2 s
  options.seed = 9;
  options.truth = false;
  return write_synthetic_log_file(scratch.file("withhold.csv"), options);
}

TEST(WithheldEvaluation, ScoresTheHiddenBlocks) {
  WithholdOptions options;
  const test::ScratchDir scratch;
  options.log_path = synthetic_path(scratch);
  options.warnings = false;
  const WithholdResult result = run_withheld_evaluation(default_config(), options);
  const nlohmann::json& w = result.json.at("withheld");
  // Blocks [50, 60), [110, 120), ... [290, 300) s of the grid clock at 5 Hz: 5 blocks of 50
  // fixes, less the last block's fixes after the log's end (the grid starts at the first row).
  EXPECT_GE(w.at("fixes").get<int>(), 4 * 50);
  EXPECT_LE(w.at("fixes").get<int>(), 5 * 50);
  EXPECT_GT(w.at("scored").get<int>(), 150);
  // 0.5 m of fix noise per axis: each error is at least the hidden fix's own noise (RMS 0.71 m
  // in 2-D), and a filter that kept fusing would not drift beyond a few metres in 10 s.
  for (const char* estimate : {"nav", "smooth", "raw_interpolation"}) {
    const double rmse = w.at("position_rmse_m").at(estimate).get<double>();
    EXPECT_GT(rmse, 0.4) << estimate;
    EXPECT_LT(rmse, 20.0) << estimate;
  }
  const double inside = w.at("inside_95_ellipse").at("smooth").get<double>();
  EXPECT_GE(inside, 0.0);
  EXPECT_LE(inside, 1.0);
  EXPECT_TRUE(result.json.at("mean_nis").contains("heading"));
  EXPECT_TRUE(result.json.at("command_correlation").contains("surge_vs_throttle"));
  EXPECT_TRUE(result.json.at("command_correlation").contains("heading_vs_rudder"));
  EXPECT_NE(result.table.find("raw interpolation"), std::string::npos);

  // Longer blocks hide more and the forward filter's error over them grows (it only predicts).
  WithholdOptions longer = options;
  longer.block_s = 30.0;
  const nlohmann::json l = run_withheld_evaluation(default_config(), longer).json.at("withheld");
  EXPECT_GT(l.at("fixes").get<int>(), 2 * w.at("fixes").get<int>());
  EXPECT_GT(l.at("position_rmse_m").at("nav").get<double>(),
            w.at("position_rmse_m").at("nav").get<double>());
}

// When the surge input drives the navigation filter, the increment filters lose the hidden
// fixes too (the input would carry their motion into it): the same fixes are scored, the surge
// input estimates change and the heading's, estimated from the compass alone, do not. With SOG
// as the surge measurement the fixes drive nothing but the navigation filter and nothing changes;
// so too under "auto" (the default), which takes SOG on this log.
TEST(WithheldEvaluation, ADrivenSurgeInputLosesTheHiddenFixesToo) {
  WithholdOptions options;
  const test::ScratchDir scratch;
  // 280 s: the last block, [230, 240) s, has fixes after it. The grid of a log ends at its last
  // fix, so with the fixes hidden from the grid a block at the very end would not be scored.
  SyntheticLogOptions log;
  log.rows = 2800;
  log.seed = 9;
  log.truth = false;
  options.log_path = write_synthetic_log_file(scratch.file("withhold.csv"), log);
  options.warnings = false;
  const Config gps = with_surge_measurement(default_config(), SurgeMeasurement::kGpsDifference);
  const nlohmann::json kinematic = run_withheld_evaluation(gps, options).json;
  Config driven = gps;
  driven.navigation.input_source.surge = InputSource::kAie;
  const nlohmann::json hidden = run_withheld_evaluation(driven, options).json;
  EXPECT_EQ(hidden.at("withheld").at("fixes"), kinematic.at("withheld").at("fixes"));
  EXPECT_EQ(hidden.at("withheld").at("scored"), kinematic.at("withheld").at("scored"));
  EXPECT_TRUE(hidden.at("withheld").at("hidden_from_increment_filters").get<bool>());
  EXPECT_FALSE(kinematic.at("withheld").at("hidden_from_increment_filters").get<bool>());
  const nlohmann::json& c = hidden.at("command_correlation");
  const nlohmann::json& k = kinematic.at("command_correlation");
  for (const char* filter : {"aie", "augkf"}) {
    EXPECT_NE(c.at("surge_vs_throttle").at(filter), k.at("surge_vs_throttle").at(filter));
    EXPECT_EQ(c.at("heading_vs_rudder").at(filter), k.at("heading_vs_rudder").at(filter));
  }

  Config sog = with_surge_measurement(default_config(), SurgeMeasurement::kSog);
  const nlohmann::json sog_kinematic = run_withheld_evaluation(sog, options).json;
  sog.navigation.input_source.surge = InputSource::kAie;
  const nlohmann::json sog_driven = run_withheld_evaluation(sog, options).json;
  EXPECT_FALSE(sog_driven.at("withheld").at("hidden_from_increment_filters").get<bool>());
  EXPECT_EQ(sog_driven.at("command_correlation"), sog_kinematic.at("command_correlation"));
  Config automatic = default_config();
  automatic.navigation.input_source.surge = InputSource::kAie;
  const nlohmann::json auto_driven = run_withheld_evaluation(automatic, options).json;
  EXPECT_FALSE(auto_driven.at("withheld").at("hidden_from_increment_filters").get<bool>());
  EXPECT_EQ(auto_driven.at("command_correlation"), sog_kinematic.at("command_correlation"));
  EXPECT_EQ(auto_driven.at("withheld"), sog_driven.at("withheld"));
}

TEST(WithheldEvaluation, RefusesAPatternThatHidesNothingOrEverything) {
  WithholdOptions options;
  const test::ScratchDir scratch;
  options.log_path = synthetic_path(scratch);
  options.warnings = false;
  options.block_s = 60.0;  // block = period: every fix hidden
  EXPECT_THROW(run_withheld_evaluation(default_config(), options), InputError);
  options.block_s = 10.0;
  options.period_s = 1000.0;  // the first block ends after the log
  EXPECT_THROW(run_withheld_evaluation(default_config(), options), InputError);
}

}  // namespace
}  // namespace jaia_aie
