// The NMEA reader on the real RTK USV logs in ../shared/realdata/rtk-usv (not part of the
// project: skipped when absent). Every file reads; the 5 Hz receiver gives a fix in nearly every
// epoch with the quality its README states (4 RTK fixed as logged, 1 in the consumer copies);
// no bad sentence beyond the capture's cut first and last lines. The figures are printed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "log/log_reader.hpp"

namespace jaia_aie::test {
namespace {

std::filesystem::path rtk_usv_dir() {
  const char* dir = std::getenv("JAIA_AIE_SOURCE_DIR");
  return std::filesystem::path(dir != nullptr ? dir : JAIA_AIE_SOURCE_DIR_FALLBACK) / ".." /
         "shared" / "realdata" / "rtk-usv";
}

TEST(NmeaRealData, EveryRtkUsvLogReadsWithPlausibleFixCounts) {
  const std::filesystem::path dir = rtk_usv_dir();
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".nmea") continue;
    ++files;
    const std::string path = entry.path().string();
    const bool consumer = path.find("_consumer") != std::string::npos;
    LogReadOptions options;
    options.warnings = false;
    std::int64_t quality_matches = 0, fix_samples = 0;
    options.on_sample = [&](const LogSample& s) {
      const FixSample* fix = std::get_if<FixSample>(&s);
      if (!fix) return;
      ++fix_samples;
      if (fix->gps_quality == (consumer ? 1.0f : 4.0f)) ++quality_matches;
    };
    const LogSummary summary = read_log_grid(
        path, Config{}, [](const GridStep&) {}, options);
    const auto& counts = summary.format_counts;
    const double seconds = static_cast<double>(summary.grid_steps) * summary.step_s;
    std::cout << entry.path().filename().string() << ": " << counts.at("epochs") << " epochs, "
              << summary.fixes << " fixes, " << summary.headings << " headings, " << seconds
              << " s, bad " << counts.at("bad_checksum") + counts.at("malformed") << ", spread "
              << counts.at("headings_spread") << "\n";
    EXPECT_EQ(summary.format, "nmea");
    // 5 Hz: ~5 epochs per second of grid. The consumer copies drop 3-15 s of fixes (6-23 % of
    // the time here, more than their README's ~4 %) while their 10 Hz compass goes on: its
    // headings, spread over each drop-out, keep 10 per second.
    const double epoch_rate = static_cast<double>(counts.at("epochs")) / seconds;
    if (consumer) {
      EXPECT_GT(epoch_rate, 3.5) << path;
      EXPECT_NEAR(static_cast<double>(summary.headings) / seconds, 10.0, 0.5) << path;
    } else {
      EXPECT_NEAR(epoch_rate, 5.0, 0.25) << path;
    }
    EXPECT_GE(static_cast<double>(summary.fixes), 0.9 * static_cast<double>(counts.at("epochs")));
    // An epoch whose GGA the capture cut keeps RMC's fix, of RMC's mode (D: quality 2).
    EXPECT_GE(quality_matches, fix_samples - 2) << path;
    EXPECT_EQ(counts.at("bad_checksum") + counts.at("malformed") + counts.at("not_sentence"), 0)
        << path;
    // The consumer compass is 10 Hz: two HDT in most epochs, one spread after its epoch's time.
    if (consumer) EXPECT_GT(counts.at("headings_spread"), counts.at("epochs") / 2);
  }
  EXPECT_GE(files, 2);
}

}  // namespace
}  // namespace jaia_aie::test
