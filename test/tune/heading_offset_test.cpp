// The heading offset (log/heading_offset.hpp, navigation.heading_offset_deg): recovered from
// COG and from the fixes' course where the truth is known, robust to runs astern, absent for a
// drifting boat; and the configured offset reaches every heading the reader gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/geodesy.hpp"
#include "common/random.hpp"
#include "jaia_aie/angles.hpp"
#include "log/heading_offset.hpp"
#include "log/log_reader.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie::tune {
namespace {

/// 200 s at 5 Hz: a boat on course 30° + 0.2°/s at `speed`, its compass reading the course minus
/// `offset_deg` plus white noise of 2°, COG with 1° of noise; `astern` of the samples (every
/// fifth, from the start) go backwards (course = heading − offset + 180°).
std::vector<LogSample> samples(double offset_deg, double speed, double astern, bool cog) {
  RandomStream noise(5, 1);
  const LocalPlane plane(60.0, 10.0);
  std::vector<LogSample> out;
  double north = 0.0, east = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.2 * i;
    const double heading = 30.0 + 0.2 * t;
    const bool backwards = i < static_cast<int>(astern * 1000.0);
    const double course = heading + offset_deg + (backwards ? 180.0 : 0.0);
    north += 0.2 * speed * std::cos(course * kRadiansPerDegree);
    east += 0.2 * speed * std::sin(course * kRadiansPerDegree);
    double lat = 0.0, lon = 0.0;
    plane.reverse(north, east, lat, lon);
    out.push_back(HeadingSample{t, wrap_360(heading + 2.0 * noise.normal())});
    out.push_back(FixSample{t, lat, lon});
    if (cog) {
      out.push_back(SogSample{t, speed});
      out.push_back(CogSample{t, wrap_360(course + noise.normal())});
    }
  }
  return out;
}

// Replay feeds every sample of a log of any length: past kMaximumKeptComparisons the comparisons
// are thinned evenly, so memory stays bounded and the median stays the run's. 250,000 COG
// comparisons (14 h under way at 5 Hz) of 30° plus noise uniform in ±10°: 62,500 are kept
// (every fourth). The median of n such values has a standard error of 1 / (2 f √n) with the
// density f = 1/20 per degree: 0.04° for the kept, 0.02° for all, so 0.15° is about 4σ of
// their difference; the spread (the MAD, 5° for a uniform ±10°) alike.
TEST(HeadingOffset, ADaysComparisonsAreThinnedEvenly) {
  RandomStream noise(11, 2);
  HeadingOffsetComparisons comparisons;
  std::vector<double> all;
  for (int i = 0; i < 250000; ++i) {
    const double t = 0.2 * i, difference = 30.0 + 20.0 * (noise.uniform() - 0.5);
    all.push_back(difference);
    comparisons.add(HeadingSample{t, 0.0});
    comparisons.add(SogSample{t, 1.5});
    comparisons.add(CogSample{t, difference});
  }
  const auto estimate = comparisons.estimate();
  ASSERT_TRUE(estimate.has_value());
  EXPECT_LT(estimate->samples,
            static_cast<std::int64_t>(HeadingOffsetComparisons::kMaximumKeptComparisons));
  EXPECT_EQ(estimate->samples, 62500);
  auto middle = all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2);
  std::nth_element(all.begin(), middle, all.end());
  EXPECT_NEAR(estimate->offset_deg, *middle, 0.15);
  EXPECT_NEAR(estimate->spread_deg, 5.0, 0.15);  // the MAD of a uniform ±10°
}

TEST(HeadingOffset, RecoveredFromCogAndFromFixes) {
  for (const bool cog : {true, false}) {
    for (const double offset : {68.4, -5.0, 179.0}) {
      const auto estimate = estimate_heading_offset(samples(offset, 1.5, 0.0, cog));
      ASSERT_TRUE(estimate.has_value()) << cog << " " << offset;
      EXPECT_EQ(estimate->from_cog, cog);
      // The median of ~1000 comparisons with 2.2° of noise (2° compass, 1° COG; the fixes'
      // course over 3 m is exact here): its standard error is ~0.1°, so 0.5° is 5σ.
      EXPECT_NEAR(angle_difference_deg(estimate->offset_deg, offset), 0.0, 0.5)
          << cog << " " << offset;
      EXPECT_GT(estimate->samples, 900);
    }
  }
}

TEST(HeadingOffset, RunsAsternDoNotMoveItAndDriftGivesNone) {
  // 20 % of the run astern: the median stays with the 80 %.
  const auto estimate = estimate_heading_offset(samples(68.4, 1.5, 0.2, true));
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->offset_deg, 68.4, 1.0);  // the astern minority shifts the median ~0.5°
  // Drifting at 0.3 m/s (below kUnderWaySpeedMps): no comparison.
  EXPECT_FALSE(estimate_heading_offset(samples(68.4, 0.3, 0.0, true)).has_value());
  EXPECT_FALSE(estimate_heading_offset(samples(68.4, 0.3, 0.0, false)).has_value());
}

TEST(HeadingOffset, TheConfiguredOffsetReachesEveryHeading) {
  const test::ScratchDir scratch;
  const std::string path = scratch.file("offset.csv");
  {
    std::ofstream out(path);
    out << "time_s,lat_deg,lon_deg,heading_deg\n";
    for (int i = 0; i < 50; ++i) out << 0.2 * i << ",60.0," << 10.0 + 1e-6 * i << ",350\n";
  }
  Config config = default_config();
  config.navigation.heading_offset_deg = 20.0;
  std::vector<double> grid, raw;
  LogReadOptions options;
  options.warnings = false;
  options.on_sample = [&raw](const LogSample& s) {
    if (const HeadingSample* heading = std::get_if<HeadingSample>(&s))
      raw.push_back(heading->heading_deg);
  };
  read_log_grid(
      path, config, [&grid](const GridStep& g) { grid.push_back(g.heading_meas_rad); }, options);
  ASSERT_GT(grid.size(), 10u);
  ASSERT_GT(raw.size(), 10u);
  for (double h : grid) EXPECT_NEAR(h, 10.0 * kRadiansPerDegree, 1e-12);  // 350° + 20°, wrapped
  for (double h : raw) EXPECT_NEAR(h, 10.0, 1e-12);
}

}  // namespace
}  // namespace jaia_aie::tune

namespace jaia_aie::tune {
namespace {

// A course that has nothing to do with the heading (a drifting boat whose course is its fixes'
// noise) gives an estimate of wide spread, which tune does not write (kMaximumOffsetSpreadDeg).
TEST(HeadingOffset, ACourseUnrelatedToTheHeadingHasAWideSpread) {
  std::mt19937_64 random(41);  // fixed seed
  std::uniform_real_distribution<double> any_course(0.0, 360.0);
  std::vector<LogSample> log;
  for (int i = 0; i < 400; ++i) {
    const double t = 0.2 * i;
    log.push_back(HeadingSample{t, 90.0});
    log.push_back(SogSample{t, 1.0});
    log.push_back(CogSample{t, any_course(random)});
  }
  const auto estimate = estimate_heading_offset(log);
  ASSERT_TRUE(estimate.has_value());
  // Uniform differences have a median absolute deviation of 90° (a crab's is a few degrees).
  EXPECT_GT(estimate->spread_deg, 60.0);
  EXPECT_GT(estimate->spread_deg, kMaximumOffsetSpreadDeg);
}

}  // namespace
}  // namespace jaia_aie::tune
