// End to end: data/scenarios/real_boat.json (crab, drift, an astern leg, RTK fixed → float →
// autonomous → no fix and back; docs/simulator.md "Real-boat effects") simulated and replayed
// with the default configuration. The navigation filter must keep each stretch's fixes' worth,
// beat the compass, and the input estimates must keep their sign astern.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "jaia_aie/angles.hpp"
#include "log_testing.hpp"
#include "replay/evaluation.hpp"
#include "replay/replay.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace jaia_aie::sim {
namespace {

/// The truth at `time_s`, interpolated between the log's rows (10–15 per second: at 1.8 m/s
/// the chord of a turn differs from the arc by well under a millimetre).
struct TruthTrack {
  explicit TruthTrack(const std::vector<LogRow>& rows) : rows_(rows) {}
  void at(double time_s, double& north_m, double& east_m, double& heading_deg) {
    while (next_ + 1 < rows_.size() && rows_[next_].time_s < time_s) ++next_;
    const LogRow& b = rows_[next_];
    const LogRow& a = rows_[next_ == 0 ? 0 : next_ - 1];
    const double w = b.time_s > a.time_s ? (time_s - a.time_s) / (b.time_s - a.time_s) : 0.0;
    north_m = a.true_north_m + w * (b.true_north_m - a.true_north_m);
    east_m = a.true_east_m + w * (b.true_east_m - a.true_east_m);
    heading_deg = a.true_heading_deg + w * wrap_180(b.true_heading_deg - a.true_heading_deg);
  }
  const std::vector<LogRow>& rows_;
  std::size_t next_ = 0;
};

struct ErrorRms {
  double sum2 = 0.0, max = 0.0;
  int count = 0;
  void add(double error) {
    sum2 += error * error;
    max = std::max(max, std::abs(error));
    ++count;
  }
  double value() const { return std::sqrt(sum2 / count); }
};

struct SignMean {
  double sum = 0.0;
  int count = 0;
  void add(double value) {
    if (std::isnan(value)) return;
    sum += value;
    ++count;
  }
  double value() const { return sum / count; }
};

/// Whether the filter at `time_s` is fed by fixes: the last one at most 1 s old (5 Hz) and the
/// last drop-out over at least 5 s ago. Across a gap the forward filter coasts on its model and
/// says so (its σ grows from 0.015 to 0.28 m over a 3.4 s gap under RTK), so the fixes' σ is no
/// bound there.
class FixCoverage {
 public:
  explicit FixCoverage(const std::vector<LogRow>& rows) {
    for (const LogRow& row : rows) {
      if (row.kind != RowKind::kGps) continue;
      if (!fix_times_s_.empty() && row.time_s - fix_times_s_.back() > kMaxAgeS)
        gap_ends_s_.push_back(row.time_s);
      fix_times_s_.push_back(row.time_s);
    }
  }
  bool fed(double time_s) const {
    const auto fix = std::upper_bound(fix_times_s_.begin(), fix_times_s_.end(), time_s);
    if (fix == fix_times_s_.begin() || time_s - *std::prev(fix) > kMaxAgeS) return false;
    const auto gap = std::upper_bound(gap_ends_s_.begin(), gap_ends_s_.end(), time_s);
    return gap == gap_ends_s_.begin() || time_s - *std::prev(gap) >= kSettleS;
  }

 private:
  static constexpr double kMaxAgeS = 1.0, kSettleS = 5.0;
  std::vector<double> fix_times_s_, gap_ends_s_;
};

/// A stretch of one fix quality, its first 15 s left out: the filter's covariance needs a few
/// fixes to come down to a better quality's σ, and its state to leave the previous error.
struct QualityStretch {
  double from_s, to_s, fixes_rms_m;
  ErrorRms forward, smoothed;
};

void replay_seed(const Scenario& file_scenario, std::uint64_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  Scenario scenario = file_scenario;
  scenario.seed = seed;
  const SimulationResult result = simulate(scenario);
  const ::jaia_aie::test::ScratchDir dir;
  const std::string path = dir.file("real_boat.csv");
  {
    std::ofstream out(path, std::ios::binary);
    write_csv(result, TimeColumn::kSeconds, out);
  }

  // A filter fed fixes is no worse than they are: in each stretch its horizontal RMS error is
  // at most that of the stretch's own fixes (RTK fixed 0.02 m and float 0.3 m white per axis,
  // autonomous the M8 budget's 2.12 m, so about √2 times those). Outliers (15 m, 0.2 % of the
  // fixes) are left out of the fixes' figure: the filter's gate is there to reject them.
  std::vector<QualityStretch> stretches;
  const auto& changes = scenario.gps.fix_quality_changes;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (changes[i].quality == 0) continue;
    const double to_s = i + 1 < changes.size() ? changes[i + 1].from_s : scenario.duration_s;
    ErrorRms fixes;
    for (const LogRow& row : result.rows) {
      if (row.kind == RowKind::kGps && !row.gps_outlier && row.time_s >= changes[i].from_s + 15.0 &&
          row.time_s < to_s)
        fixes.add(std::hypot(row.gps_north_m - row.true_north_m, row.gps_east_m - row.true_east_m));
    }
    stretches.push_back({changes[i].from_s + 15.0, to_s, fixes.value(), {}, {}});
  }
  ASSERT_EQ(stretches.size(), 6u);

  const GeographicLib::LocalCartesian frame(scenario.origin.lat_deg, scenario.origin.lon_deg,
                                            scenario.origin.height_m);
  TruthTrack truth(result.rows);
  const FixCoverage coverage(result.rows);
  ErrorRms heading_forward, heading_smoothed;
  SignMean aie_ahead, aie_astern, augkf_ahead, augkf_astern, ds_astern, speed_astern;
  ReplayRecordsOptions options;
  options.log_path = path;
  options.warnings = false;
  run_replay_records(default_config(), options, [&](const EstimateRecord& record) {
    const double t = record.log_time_s;
    double north = 0.0, east = 0.0, heading = 0.0;
    truth.at(t, north, east, heading);
    const auto position_error = [&](const NavigationPoint& point) {
      double x = 0.0, y = 0.0, z = 0.0;
      frame.Forward(point.lat_deg, point.lon_deg, 0.0, x, y, z);
      return std::hypot(y - north, x - east);
    };
    for (QualityStretch& stretch : stretches) {
      if (t < stretch.from_s || t >= stretch.to_s || !coverage.fed(t)) continue;
      stretch.forward.add(position_error(record.nav.nav));
      stretch.smoothed.add(position_error(record.nav.smooth));
    }
    if (t >= 30.0) {
      heading_forward.add(wrap_180(record.nav.nav.heading_deg - heading));
      heading_smoothed.add(wrap_180(record.nav.smooth.heading_deg - heading));
    }
    // Legs: ahead at 40 % from 0 to 90 s; astern at −35 % from 210 to 250 s (5 s to turn).
    if (t >= 15.0 && t < 90.0) {
      aie_ahead.add(record.e.surge.input[kAie]);
      augkf_ahead.add(record.e.surge.input[kAugkf]);
    } else if (t >= 215.0 && t < 250.0) {
      aie_astern.add(record.e.surge.input[kAie]);
      augkf_astern.add(record.e.surge.input[kAugkf]);
      ds_astern.add(record.e.surge.increment[kMeasured]);
      speed_astern.add(record.nav.nav.speed_mps);
    }
  });

  for (const QualityStretch& stretch : stretches) {
    ASSERT_GT(stretch.forward.count, 20) << stretch.from_s;
    EXPECT_LE(stretch.forward.value(), stretch.fixes_rms_m) << "forward from " << stretch.from_s;
    EXPECT_LE(stretch.smoothed.value(), stretch.fixes_rms_m) << "smoothed from " << stretch.from_s;
    std::printf("seed %llu, fixes from %5.1f s (raw RMS %.3f m): forward %.3f m, smoothed %.3f m\n",
                static_cast<unsigned long long>(seed), stretch.from_s, stretch.fixes_rms_m,
                stretch.forward.value(), stretch.smoothed.value());
  }

  // Heading: never worse than the raw compass it fuses (issue 25's goal under way), and no
  // excursion beyond 10° after the first 30 s.
  ErrorRms compass;
  for (const LogRow& row : result.rows) {
    if (row.kind == RowKind::kCompass && row.time_s >= 30.0)
      compass.add(wrap_180(row.heading_deg - row.true_heading_deg));
  }
  EXPECT_LE(heading_forward.value(), compass.value());
  EXPECT_LE(heading_smoothed.value(), compass.value());
  EXPECT_LE(heading_forward.max, 10.0);
  EXPECT_LE(heading_smoothed.max, 10.0);
  std::printf("seed %llu, heading RMS: compass %.2f°, forward %.2f° (max %.2f°), smoothed %.2f°\n",
              static_cast<unsigned long long>(seed), compass.value(), heading_forward.value(),
              heading_forward.max, heading_smoothed.value());

  // Astern: the signed ΔS, the filter's speed along the heading and both input estimates are
  // negative; ahead, the inputs are positive.
  EXPECT_LT(ds_astern.value(), 0.0);
  EXPECT_LT(speed_astern.value(), 0.0);
  EXPECT_GT(aie_ahead.value(), 0.0);
  EXPECT_GT(augkf_ahead.value(), 0.0);
  EXPECT_LT(aie_astern.value(), 0.0);
  EXPECT_LT(augkf_astern.value(), 0.0);
  std::printf("seed %llu, surge input ahead/astern: AIE %.3f / %.3f, augmented KF %.3f / %.3f\n",
              static_cast<unsigned long long>(seed), aie_ahead.value(), aie_astern.value(),
              augkf_ahead.value(), augkf_astern.value());
}

// The file's seed and two more (none was used to choose anything in the scenario or the filter).
TEST(RealBoatReplay, FilterCopesWithCrabDriftAsternAndFixQuality) {
  const char* source = std::getenv("JAIA_AIE_SOURCE_DIR");
  if (!source) GTEST_SKIP() << "JAIA_AIE_SOURCE_DIR unset: data/scenarios/real_boat.json unknown";
  const Scenario scenario =
      load_scenario(std::string(source) + "/data/scenarios/real_boat.json", ScenarioOverrides{});
  for (const std::uint64_t seed : {scenario.seed, std::uint64_t{2}, std::uint64_t{3}})
    replay_seed(scenario, seed);
}

// The throttle's schedule of the speed noise (docs/navigation.md, "The speed-noise schedule"):
// this scenario's legs change the throttle five times (40, 0, −35, 40, 30 %), the goal
// missions never. Pooled over three seeds no choice saw, the forward position against the
// truth with the schedule is well below the unscheduled filter's (development seeds 61–80:
// 0.30 against 0.81 m, per seed 0.14–1.00×); the bound leaves room for a pool twice as unlucky.
// The heading may not pay for it.
TEST(RealBoatReplay, TheThrottleScheduleFollowsTheLegs) {
  const char* source = std::getenv("JAIA_AIE_SOURCE_DIR");
  if (!source) GTEST_SKIP() << "JAIA_AIE_SOURCE_DIR unset: data/scenarios/real_boat.json unknown";
  const Scenario file_scenario =
      load_scenario(std::string(source) + "/data/scenarios/real_boat.json", ScenarioOverrides{});
  const Config on = default_config();
  const Config off = parse_config(
      nlohmann::json::parse(R"({"navigation": {"speed_noise_schedule": {"enabled": false}}})"),
      "off.json");
  double position2[2] = {0.0, 0.0}, heading2[2] = {0.0, 0.0};
  for (const std::uint64_t seed : {file_scenario.seed, std::uint64_t{2}, std::uint64_t{3}}) {
    Scenario scenario = file_scenario;
    scenario.seed = seed;
    const ::jaia_aie::test::ScratchDir dir;
    const std::string path = dir.file("real_boat.csv");
    {
      std::ofstream out(path, std::ios::binary);
      write_csv(simulate(scenario), TimeColumn::kSeconds, out);
    }
    for (int i = 0; i < 2; ++i) {
      EvaluateOptions options;
      options.log_path = path;
      options.warnings = false;
      const nlohmann::json rmse = run_evaluate(i == 0 ? on : off, options).json.at("rmse");
      position2[i] += std::pow(rmse.at("position_m").at("nav").get<double>(), 2);
      heading2[i] += std::pow(rmse.at("heading_deg").at("nav").get<double>(), 2);
    }
  }
  std::printf(
      "forward position RMS over seeds: schedule %.3f m, off %.3f m; heading %.3f / %.3f°\n",
      std::sqrt(position2[0] / 3), std::sqrt(position2[1] / 3), std::sqrt(heading2[0] / 3),
      std::sqrt(heading2[1] / 3));
  EXPECT_LT(std::sqrt(position2[0] / position2[1]), 0.75);
  EXPECT_LE(std::sqrt(heading2[0] / heading2[1]), 1.01);
}

}  // namespace
}  // namespace jaia_aie::sim
