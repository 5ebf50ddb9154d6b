// The firmware's IncrementBuilder (jaia_aie/increment_builder.hpp) fed a log's raw samples row by
// row gives replay's grid (read_log_grid) to the last bit: a shipped log, and a small log with
// every rule in it (a pause of the rows, a sensor drop-out, duplicated and irregular times,
// headings across 0/360, fixes with gps_mode < 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "jaia_aie/increment_builder.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

std::string source_dir() {
  const char* dir = std::getenv("JAIA_AIE_SOURCE_DIR");
  return dir != nullptr ? dir : JAIA_AIE_SOURCE_DIR_FALLBACK;
}

/// Same double, NaN or not (any NaN matches any NaN: both mean "none").
::testing::AssertionResult same_bits(double a, double b, const char* what, std::int64_t k) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  if (x == y || (std::isnan(a) && std::isnan(b))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << " at k = " << k << ": builder " << a << ", replay " << b;
}

double cell(const std::vector<std::string>& cells, const std::map<std::string, std::size_t>& at,
            const char* name) {
  const auto found = at.find(name);
  if (found == at.end() || found->second >= cells.size() || cells[found->second].empty())
    return std::nan("");
  return std::strtod(cells[found->second].c_str(), nullptr);
}

/// The log's samples through the builder, row by row as replay reads them (the test's own CSV
/// reading: time_s, lat/lon, gps_mode, heading, sog).
std::vector<GridIncrements> build(const std::string& path, const IncrementBuilderSettings& s,
                                  bool& overflowed) {
  auto builder = IncrementBuilder<64>::create(s);
  EXPECT_TRUE(builder.has_value());
  std::vector<GridIncrements> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> at;
  {
    std::stringstream header(line);
    std::string name;
    for (std::size_t c = 0; std::getline(header, name, ','); ++c) at[name] = c;
  }
  bool have_first = false;
  double first = 0.0;
  GridIncrements step;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string value;
    while (std::getline(row, value, ',')) cells.push_back(value);
    const double seconds = cell(cells, at, "time_s");
    if (!have_first) first = seconds;
    have_first = true;
    const double t = seconds - first;  // replay's relative clock
    EXPECT_TRUE(builder->advance_to(t));
    const double lat = cell(cells, at, "lat_deg"), lon = cell(cells, at, "lon_deg");
    const double mode = cell(cells, at, "gps_mode");
    if (std::isfinite(lat) && std::isfinite(lon) && !(std::isfinite(mode) && mode < 2.0)) {
      EXPECT_TRUE(builder->push_fix(t, lat, lon));
    }
    const double heading = cell(cells, at, "heading_deg");
    if (std::isfinite(heading)) {
      EXPECT_TRUE(builder->push_heading(t, heading));
    }
    const double sog = cell(cells, at, "sog_mps");
    if (std::isfinite(sog)) {
      EXPECT_TRUE(builder->push_sog(t, sog));
    }
    while (builder->pop(step)) out.push_back(step);
  }
  builder->finish();
  while (builder->pop(step)) out.push_back(step);
  overflowed = builder->overflowed();
  return out;
}

void expect_replay_grid(const std::string& path, SurgeMeasurement surge) {
  const Config config = with_surge_measurement(default_config(), surge);
  const std::vector<GridStep> replay = read_grid(path, config);
  IncrementBuilderSettings settings;
  settings.step_s = config.step_s;
  settings.max_gap_s = config.max_gap_s;
  settings.surge = surge;
  bool overflowed = true;
  const std::vector<GridIncrements> built = build(path, settings, overflowed);
  EXPECT_FALSE(overflowed);
  ASSERT_GT(replay.size(), 10u);
  // Replay's grid ends at the last time with both a fix and a heading; the vehicle, which does
  // not know the end, also has the few steps after it.
  ASSERT_GE(built.size(), replay.size());
  for (std::size_t i = replay.size(); i < built.size(); ++i)
    EXPECT_GT(built[i].t_s, replay.back().t_s);
  for (std::size_t i = 0; i < replay.size(); ++i) {
    const GridStep& r = replay[i];
    const GridIncrements& b = built[i];
    ASSERT_EQ(b.k, r.k) << i;
    ASSERT_TRUE(same_bits(b.t_s, r.t_s, "t_s", r.k));
    ASSERT_TRUE(same_bits(b.north_m, r.north_meas_m, "north", r.k));
    ASSERT_TRUE(same_bits(b.east_m, r.east_meas_m, "east", r.k));
    ASSERT_TRUE(same_bits(b.heading_rad, r.heading_meas_rad, "heading", r.k));
    ASSERT_TRUE(same_bits(b.sog_mps, r.sog_mps, "sog", r.k));
    ASSERT_TRUE(same_bits(b.held_north_m, r.held_north_m, "held north", r.k));
    ASSERT_TRUE(same_bits(b.held_east_m, r.held_east_m, "held east", r.k));
    ASSERT_TRUE(same_bits(b.held_heading_rad, r.held_heading_rad, "held heading", r.k));
    ASSERT_TRUE(same_bits(b.dS_gps_difference_m, r.dS_gps_difference_m, "dS gps", r.k));
    ASSERT_TRUE(same_bits(b.dS_sog_m, r.dS_sog_m, "dS sog", r.k));
    ASSERT_TRUE(same_bits(b.dS_gps_along_heading_m, r.dS_gps_along_heading_m, "dS along", r.k));
    ASSERT_TRUE(same_bits(b.dS_m, r.dS_meas_m, "dS", r.k));
    ASSERT_TRUE(same_bits(b.dtheta_rad, r.dtheta_meas_rad, "dtheta", r.k));
  }
}

TEST(IncrementBuilder, ShippedLogGivesReplaysGridBitForBit) {
  // 600 s at 5 Hz GPS / 10 Hz compass with drop-outs, outliers and a few gps_mode < 2 fixes.
  expect_replay_grid(source_dir() + "/data/lake_turns.csv", SurgeMeasurement::kGpsDifference);
  expect_replay_grid(source_dir() + "/data/straight_run.csv", SurgeMeasurement::kSog);
}

TEST(IncrementBuilder, EveryGridRuleGivesReplaysGrid) {
  // 200 rows at irregular times: heading from 350° turning through 0°, a 2.5 s compass
  // drop-out (> max_gap_s = 2), duplicated rows, fixes with gps_mode 1, and a 6 s pause of all
  // rows (a gap: steps skipped).
  std::ostringstream log;
  log << "time_s,lat_deg,lon_deg,sog_mps,gps_mode,heading_deg\n";
  double t = 100.0;
  for (int i = 0; i < 200; ++i) {
    t += i == 120 ? 6.0 : 0.1 + 0.05 * ((i * 7) % 3);
    const double north = 1.5 * (t - 100.0), heading = 350.0 + 2.0 * (t - 100.0);
    log.precision(17);
    log << t << ',';
    if (i % 2 == 0)
      log << 42.0 + north / 111000.0 << ',' << -71.0 + 0.00001 * i << ',' << 1.5 + 0.01 * (i % 5)
          << ',' << (i % 17 == 0 ? 1 : 3);
    else
      log << ",,,";
    log << ',';
    if (!(i > 50 && i < 65)) log << heading;
    log << '\n';
    if (i % 23 == 0) log << t << ",,,1.7,," << heading + 0.5 << '\n';  // same time: replaces
  }
  ScratchDir dir;
  const std::string path = dir.write("rules.csv", log.str());
  expect_replay_grid(path, SurgeMeasurement::kGpsDifference);
  expect_replay_grid(path, SurgeMeasurement::kSog);
  LogSummary summary;
  read_grid(path, default_config(), &summary);
  EXPECT_EQ(summary.gaps, 1);  // the rule is exercised, not only agreed on
}

TEST(IncrementBuilder, ReversingBoatGivesReplaysSignedGrid) {
  // 60 s at 5 Hz, heading 40° throughout: 20 s ahead at 1.2 m/s, 20 s astern at 0.8 m/s, 20 s
  // ahead again; SOG is unsigned, as a GPS gives it.
  std::ostringstream log;
  log.precision(17);
  log << "time_s,lat_deg,lon_deg,sog_mps,heading_deg\n";
  const double heading = 40.0 * kRadiansPerDegree;
  double along = 0.0;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.2 * i;
    const double speed = t < 20.0 ? 1.2 : t < 40.0 ? -0.8 : 1.2;
    if (i > 0) along += 0.2 * speed;
    log << t << ',' << 42.0 + along * std::cos(heading) / 111000.0 << ','
        << -71.0 + along * std::sin(heading) / 82000.0 << ',' << std::fabs(speed) << ",40\n";
  }
  ScratchDir dir;
  const std::string path = dir.write("reversing.csv", log.str());
  expect_replay_grid(path, SurgeMeasurement::kGpsDifference);
  expect_replay_grid(path, SurgeMeasurement::kSog);
  expect_replay_grid(path, SurgeMeasurement::kGpsAlongHeading);
  // The sign rule is exercised, not only agreed on: astern steps are negative.
  int negative = 0, along_negative = 0, along_exact = 0;
  for (const GridStep& g : read_grid(path, default_config())) {
    if (g.dS_sog_m < 0.0 && g.dS_gps_difference_m < 0.0) ++negative;
    if (g.dS_gps_along_heading_m < 0.0) ++along_negative;
    // Away from the two reversals the fixes move at a constant velocity along the heading, so
    // the projection is ±speed × T, to 2 %: the file's degrees are 111 000 and 82 000 m, within
    // 1 % of WGS-84's at 42° N, which scales the step and turns it off the heading by < 0.5°.
    const double t = g.t_s;
    const bool steady = (t > 0.6 && t < 19.4) || (t > 20.6 && t < 39.4) || t > 40.6;
    if (steady && std::isfinite(g.dS_gps_along_heading_m)) {
      const double expected = (t > 20.0 && t < 40.0 ? -0.8 : 1.2) * 0.546;
      if (std::fabs(g.dS_gps_along_heading_m - expected) < 0.02 * std::fabs(expected))
        ++along_exact;
    }
  }
  EXPECT_GT(negative, 20);  // of ~37 astern steps, less the detection's lag
  // The projection needs no detection: every astern step but the two that span a reversal.
  EXPECT_GE(along_negative, 35);
  EXPECT_LE(along_negative, 37);
  EXPECT_GE(along_exact, 100);  // ~110 grid steps, less the ~6 around the reversals
}

TEST(IncrementBuilder, RefusesWhatReplayWouldReject) {
  auto builder = IncrementBuilder<64>::create(IncrementBuilderSettings{});
  ASSERT_TRUE(builder.has_value());
  EXPECT_TRUE(builder->push_fix(10.0, 42.0, -71.0));
  EXPECT_FALSE(builder->push_heading(9.0, 10.0));  // time went backwards
  EXPECT_FALSE(builder->push_heading(std::nan(""), 10.0));
  EXPECT_FALSE(builder->push_sog(11.0, std::nan("")));
  EXPECT_TRUE(builder->push_heading(10.0, 370.0));  // same time: one row
  EXPECT_TRUE(builder->started());
  EXPECT_EQ(builder->grid_t0(), 10.0);
  Validation why;
  IncrementBuilderSettings s;
  s.max_gap_s = 100.0;  // 183 steps could wait: more than 64 hold
  EXPECT_FALSE(IncrementBuilder<64>::create(s, &why).has_value());
  EXPECT_STREQ(why.error, "increment builder: Capacity must be >= 2 (max_gap_s / step_s + 4)");
  EXPECT_TRUE(IncrementBuilder<512>::create(s, &why).has_value());
}

}  // namespace
}  // namespace jaia_aie::test
