// The tuner end to end on data whose truth is known: recovery of V2 and q_u from increments the
// augmented KF's own model generated, the too-short log, and independence from true_* columns.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "common/errors.hpp"
#include "jaia_aie/presets.hpp"
#include "scratch_dir.hpp"
#include "synthetic_channel.hpp"
#include "synthetic_log.hpp"
#include "tune/tuner.hpp"

namespace jaia_aie::tune {
namespace {

/// A log in memory whose surge measurements are `y` (heading unmeasured).
TuneLog surge_only_log(const std::vector<double>& y) {
  TuneLog log;
  log.summary.file = "synthetic";
  for (std::size_t k = 0; k < y.size(); ++k) {
    GridStep g;
    g.k = static_cast<std::int64_t>(k);
    g.dS_meas_m = g.dS_gps_difference_m = g.dS_gps_along_heading_m = y[k];
    g.dS_sog_m = std::numeric_limits<double>::quiet_NaN();
    g.dtheta_meas_rad = std::numeric_limits<double>::quiet_NaN();
    log.steps.push_back(g);
  }
  return log;
}

TEST(Tuner, RecoversKnownMeasurementNoiseAndInputRandomWalk) {
  Config base = default_config();
  NoiseSettings<double> truth = base.surge.noise;
  truth.V1 = Eigen::Vector3d(1e-5, 1e-4, 0.0).asDiagonal();
  truth.V2 = 0.25;
  const double q_u = 2e-3;
#ifdef JAIA_AIE_UNDER_SANITIZERS
  const long steps = 2000;  // a third of the search's work; still 5σ inside the bar below
#else
  const long steps = 6000;
#endif
  const test::SyntheticChannel data =
      test::synthetic_channel(base.surge.make_model(base.step_s), truth, q_u, 1.0, steps, 21);
  TuneOptions options;
  options.channels = {Channel::kSurge};
  options.tune_aie = false;  // the augmented KF's model is the one that generated the data
  options.navigation = false;
  const TuneResult result = tune(surge_only_log(data.y), base, options);
  // 6000 (2000) measurements: the maximum-likelihood V2 has a relative standard deviation of
  // about √(2/n) = 2 (3) % here, so 15 % is a real test (the default V2 is 4.46, 18× off).
  EXPECT_NEAR(result.config.surge.noise.V2, truth.V2, 0.15 * truth.V2);
  // q_u is seen only through two integrations of the input into the increments: within a
  // factor of 2 (the default 1e-2 is 5× off).
  EXPECT_GT(result.config.surge.augkf.q_u, 0.5 * q_u);
  EXPECT_LT(result.config.surge.augkf.q_u, 2.0 * q_u);
  EXPECT_GT(result.channels.at(0).augkf_after, result.channels.at(0).augkf_before);
}

TEST(Tuner, TooShortALogIsAClearError) {
  const std::vector<double> y(kMinimumMeasurements - 1, 0.5);
  TuneOptions options;
  options.channels = {Channel::kSurge};
  try {
    (void)tune(surge_only_log(y), default_config(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("synthetic: only 59 grid steps with a surge "
                        "measurement; tune needs at least 60"),
              std::string::npos)
        << error.what();
  }
}

// A converted log's sog_mps column left empty (summary.has_sog, no value in it) is no SOG: tune
// keeps the GPS differences instead of failing with "only 0 grid steps" (issue 25.5).
TEST(Tuner, AnEmptySogColumnIsNoSog) {
  Config base = default_config();
  const test::SyntheticChannel data = test::synthetic_channel(base.surge.make_model(base.step_s),
                                                              base.surge.noise, 2e-3, 1.0, 400, 3);
  TuneLog log = surge_only_log(data.y);
  log.summary.has_sog = true;  // the column exists; every cell is empty (dS_sog_m NaN)
  TuneOptions options;
  options.channels = {Channel::kSurge};
  options.tune_aie = false;
  options.navigation = false;
  options.max_evaluations = 20;
  const TuneResult result = tune(log, base, options);
  // No SOG: the fixes' difference along the heading, signed and unbiased (docs/tuning.md).
  EXPECT_EQ(result.config.surge.measurement, SurgeMeasurement::kGpsAlongHeading);
  EXPECT_EQ(result.channels.at(0).measurements, 400);  // every GPS difference
  // A heading known to be off the keel (an offset tune could not apply) would scale the part
  // along it: the distance is kept.
  options.heading_off_keel = true;
  EXPECT_EQ(tune(log, base, options).config.surge.measurement, SurgeMeasurement::kGpsDifference);
  // So too where "auto" took the part along the heading as the log was read (the reader's choice
  // for a log without SOG); without the offset it stays.
  log.summary.surge_measurement = SurgeMeasurement::kGpsAlongHeading;
  EXPECT_EQ(tune(log, base, options).config.surge.measurement, SurgeMeasurement::kGpsDifference);
  options.heading_off_keel = false;
  EXPECT_EQ(tune(log, base, options).config.surge.measurement, SurgeMeasurement::kGpsAlongHeading);
}

// Under "auto" (the default) tune starts from the measurement the log chose as it was read
// (LogSummary::surge_measurement, the reader's), with --keep-measurement too: the tuned noise is
// that of one measurement, so the settings it writes name it.
TEST(Tuner, AutoStartsFromTheLogsChoice) {
  const Config base = default_config();
  ASSERT_TRUE(base.surge.measurement_from_log);
  const test::SyntheticChannel data = test::synthetic_channel(base.surge.make_model(base.step_s),
                                                              base.surge.noise, 2e-3, 1.0, 400, 3);
  TuneLog log = surge_only_log(data.y);
  for (GridStep& g : log.steps) g.dS_sog_m = g.dS_meas_m;
  log.summary.surge_measurement = SurgeMeasurement::kSog;
  TuneOptions options;
  options.channels = {Channel::kSurge};
  options.tune_aie = false;
  options.navigation = false;
  options.max_evaluations = 20;
  options.prefer_sog = false;  // --keep-measurement
  const TuneResult kept = tune(log, base, options);
  EXPECT_EQ(kept.config.surge.measurement, SurgeMeasurement::kSog);
  EXPECT_FALSE(kept.config.surge.measurement_from_log);
  EXPECT_EQ(tuned_document(kept, base, "synthetic").at("surge").at("measurement"), "sog");
  log.summary.surge_measurement = SurgeMeasurement::kGpsDifference;
  EXPECT_EQ(tune(log, base, options).config.surge.measurement, SurgeMeasurement::kGpsDifference);
}

// Increments that never vary (a boat that never moves) are refused with the reason, not tuned
// into a noise of 1e-298 (issue 28).
TEST(Tuner, IncrementsWithoutMotionAreRefused) {
  TuneOptions options;
  options.channels = {Channel::kSurge};
  options.navigation = false;
  try {
    (void)tune(surge_only_log(std::vector<double>(400, 0.0)), default_config(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("synthetic: the surge increments hardly vary (sd 0.0000 m "
                        "per step, below 0.005 m): the vehicle never moves"),
              std::string::npos)
        << error.what();
  }
}

std::string write_log(const test::ScratchDir& scratch, const std::string& name, bool truth) {
  const std::string path = scratch.file(name);
  std::ofstream out(path);
  SyntheticLogOptions options;
  options.rows = 2600;  // 260 s: 476 grid steps
  options.seed = 5;
  options.truth = truth;
  write_synthetic_log(out, options);
  return path;
}

TEST(Tuner, TruthColumnsChangeNothing) {
  const Config base = default_config();
  LogReadOptions read;
  read.warnings = false;
  const test::ScratchDir scratch;
  const TuneLog with = load_tune_log(write_log(scratch, "with_truth.csv", true), base, read);
  const TuneLog without = load_tune_log(write_log(scratch, "without_truth.csv", false), base, read);
  ASSERT_TRUE(with.summary.has_truth);
  ASSERT_FALSE(without.summary.has_truth);
  TuneOptions options;  // a small grid keeps the test quick; the code path is the same
  options.ne_grid = {2};
  options.nf_grid = {2, 4};
  options.local_searches = 1;
#ifdef JAIA_AIE_UNDER_SANITIZERS
  options.max_evaluations = 20;  // identical results hold for any budget
#else
  options.max_evaluations = 80;
#endif
  const TuneResult a = tune(with, base, options);
  const TuneResult b = tune(without, base, options);
  ASSERT_TRUE(a.navigation.has_value());  // the navigation filter is tuned too (1300 fixes)
  EXPECT_EQ(with.samples.size(), without.samples.size());
  EXPECT_EQ(to_json(a.config), to_json(b.config));
  nlohmann::json ja = a.to_json(), jb = b.to_json();
  ja.erase("wall_time_s");
  jb.erase("wall_time_s");
  EXPECT_EQ(ja, jb);
  // And the tuned file is a configuration the other commands accept as it is.
  EXPECT_EQ(to_json(parse_config(to_json(a.config), "tuned")), to_json(a.config));
}

}  // namespace
}  // namespace jaia_aie::tune
