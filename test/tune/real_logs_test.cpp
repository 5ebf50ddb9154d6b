// `tune` on every BlueBoat run of ../shared/realdata (issue 25.5): each tunes, takes the fixes'
// difference along the heading (their sog_mps column is empty), and leaves the navigation filter
// calibrated.
// Skipped where the folder is absent (a fresh clone; the logs carry no licence).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tune/tuner.hpp"

namespace jaia_aie::tune {
namespace {

TEST(RealLogs, TuneWorksOnEveryBlueBoatRun) {
  const std::filesystem::path dir = std::filesystem::path(JAIA_AIE_REALDATA_DIR) / "blueboat";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  std::vector<std::filesystem::path> runs;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().rfind("blueboat_", 0) == 0) runs.push_back(entry.path());
  ASSERT_FALSE(runs.empty());
  // Shortest first: under the sanitizers the runs stop after the first whose navigation filter
  // is tuned too (the same code paths in a fraction of the 27 s that all six take there).
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
    return std::filesystem::file_size(a) < std::filesystem::file_size(b);
  });
  for (const auto& run : runs) {
    TuneOptions options;
    options.max_evaluations = 100;  // the CI budget: each run in well under a second
    LogReadOptions read;
    read.warnings = false;
    const TuneResult result = tune_file(run.string(), default_config(), options, read);
    EXPECT_EQ(result.config.surge.measurement, SurgeMeasurement::kGpsAlongHeading) << run;
    EXPECT_EQ(result.channels.size(), 2u) << run;
    if (result.navigation) {
      EXPECT_GE(result.navigation->coverage_after,
                std::min(kRequiredWithheldCoverage, result.navigation->coverage_before))
          << run;
      EXPECT_GE(result.navigation->withheld_after, result.navigation->withheld_before) << run;
    }
    // The autopilot's yaw is along the keel: a few degrees of crab, not written.
    EXPECT_EQ(result.config.navigation.heading_offset_deg, 0.0) << run;
#ifdef JAIA_AIE_UNDER_SANITIZERS
    if (result.navigation) break;
#endif
  }
}

}  // namespace
}  // namespace jaia_aie::tune
