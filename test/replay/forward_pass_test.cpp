// The forward pass's offers beyond reading a log (replay/forward_pass.hpp): a log recorded in
// memory runs through the lanes to the numbers the read gave, bit for bit; a sample its observer
// hides is as if the navigation filter never had it (the reference: a NavigationTrack fed by
// hand, on this thread, without it); a fix it hides from the grid is as if the log never had it
// (the reference: the same log written without it).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "replay/forward_pass.hpp"
#include "replay/navigation_track.hpp"
#include "scratch_dir.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie {
namespace {

/// Both channels drive the navigation filter, so that the inputs' hand-on is under test too.
Config driven_config() {
  Config config = default_config();
  config.navigation.input_source.surge = InputSource::kAie;
  config.navigation.input_source.heading = InputSource::kAie;
  return config;
}

std::string forward_pass_log(const test::ScratchDir& scratch) {
  SyntheticLogOptions options;
  options.rows = 1500;  // 150 s at 10 Hz, a fix every 0.2 s
  options.seed = 4;
  options.truth = false;
  return write_synthetic_log_file(scratch.file("forward_pass.csv"), options);
}

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// The numbers of a point that the outputs carry, as bit patterns (NaN equals NaN).
std::vector<std::uint64_t> point_bits(const NavigationPoint& p) {
  return {bits(p.north_m),    bits(p.east_m),    bits(p.heading_rad),    bits(p.speed_mps),
          bits(p.sd_north_m), bits(p.sd_east_m), bits(p.sd_heading_deg), bits(p.cov_north_east_m2),
          p.status.bits};
}

/// Everything a pass hands its observer, and the log as a RecordedLog.
class Recording : public ForwardPassObserver {
 public:
  bool on_sample(const LogSample& sample) override {
    log.samples.push_back(sample);
    return true;
  }
  void on_step(std::size_t /*lane*/, const GridStep& g, const StepEstimates& e,
               const ReplayPipeline& /*pipeline*/) override {
    log.steps.push_back(g);
    inputs.push_back({bits(e.surge.input[kAie]), bits(e.heading.input[kAugkf]),
                      bits(e.surge.increment[kAie]), bits(e.heading.increment[kAie])});
  }
  void on_smoothed(std::size_t /*lane*/, std::int64_t /*k*/,
                   const NavigationEstimates& nav) override {
    forward.push_back(point_bits(nav.nav));
    smoothed.push_back(point_bits(nav.smooth));
  }

  RecordedLog log;
  std::vector<std::vector<std::uint64_t>> inputs, forward, smoothed;
};

ForwardPassOptions quiet() {
  ForwardPassOptions options;
  options.tracks = false;
  options.geodetic = false;
  options.warnings = false;
  return options;
}

TEST(ForwardPass, ARecordedLogRunsToTheNumbersOfTheRead) {
  const Config config = driven_config();
  ForwardPass read_pass(config, quiet());
  Recording read;
  const test::ScratchDir scratch;
  read.log.summary = read_pass.run(forward_pass_log(scratch), read);
  ASSERT_GT(read.log.steps.size(), 250u);  // 150 s on the grid of step_s 0.546 s
  ASSERT_GT(read.log.samples.size(), 1000u);
  ASSERT_EQ(read.smoothed.size(), read.log.steps.size());

  ForwardPass recorded_pass(config, quiet());
  Recording again;
  recorded_pass.run(read.log, again);
  // The same operations on the same numbers in the same order: equal bit for bit, which holds
  // only if each sample reaches the navigation filter before the same grid step as on reading.
  EXPECT_EQ(again.log.samples.size(), read.log.samples.size());
  EXPECT_EQ(again.inputs, read.inputs);
  EXPECT_EQ(again.forward, read.forward);
  EXPECT_EQ(again.smoothed, read.smoothed);

  // Without the navigation filter: the increment filters' numbers alone, and no smoothed records.
  ForwardPassOptions increments_only = quiet();
  increments_only.navigation = false;
  ForwardPass increments_pass(config, increments_only);
  Recording increments;
  increments_pass.run(read.log, increments);
  EXPECT_EQ(increments.inputs, read.inputs);
  EXPECT_TRUE(increments.smoothed.empty());
}

/// Hides the fixes of [from_s, to_s) (grid clock) from the navigation filter.
class HideFixes : public Recording {
 public:
  HideFixes(double from_s, double to_s) : from_s_(from_s), to_s_(to_s) {}
  bool on_sample(const LogSample& sample) override {
    Recording::on_sample(sample);
    return !hides(sample);
  }
  bool hides(const LogSample& sample) const {
    const FixSample* fix = std::get_if<FixSample>(&sample);
    return fix != nullptr && fix->t_s >= from_s_ && fix->t_s < to_s_;
  }

 private:
  double from_s_, to_s_;
};

TEST(ForwardPass, AHiddenSampleIsOneTheNavigationFilterNeverHad) {
  const Config config = driven_config();
  ForwardPass pass(config, quiet());
  HideFixes hidden(60.0, 80.0);
  const test::ScratchDir scratch;
  pass.run(forward_pass_log(scratch), hidden);
  ASSERT_EQ(hidden.smoothed.size(), hidden.log.steps.size());

  // The reference: the filters of the same settings, called by hand in replay's order (each
  // sample before the grid step at or after its time; the increment filters' inputs held after
  // the navigation filter's step), the hidden fixes left out.
  const ResolvedSettings settings = resolve_settings(config);
  ReplayPipeline pipeline(settings, false);
  NavigationTrack track(settings, false);
  std::size_t next = 0;
  std::vector<std::vector<std::uint64_t>> forward;
  std::int64_t left_out = 0;
  for (const GridStep& g : hidden.log.steps) {
    for (; next < hidden.log.samples.size() && sample_time(hidden.log.samples[next]) <= g.t_s;
         ++next) {
      const LogSample& sample = hidden.log.samples[next];
      if (hidden.hides(sample)) {
        ++left_out;
        continue;
      }
      track.add_sample(sample);
    }
    const StepEstimates& e = pipeline.step(g);
    forward.push_back(point_bits(track.step(g)));
    track.hold_inputs(track.inputs(e));
  }
  track.smooth();
  std::vector<std::vector<std::uint64_t>> smoothed;
  for (std::int64_t k = 0; k < track.grid_steps(); ++k)
    smoothed.push_back(point_bits(track.next_smoothed().smooth));
  // 20 s of fixes at 5 Hz; the fixes at 60 and 80 s fall either side as the row times round.
  EXPECT_GE(left_out, 99);
  EXPECT_LE(left_out, 101);
  EXPECT_EQ(hidden.forward, forward);
  EXPECT_EQ(hidden.smoothed, smoothed);

  // And the hiding is seen: the forward filter without those fixes differs from one with them.
  ForwardPass full_pass(config, quiet());
  Recording full;
  full_pass.run(hidden.log, full);
  ASSERT_EQ(full.forward.size(), hidden.forward.size());
  EXPECT_NE(full.forward, hidden.forward);
}

/// Drops the fixes of [from_s, to_s) (grid clock) from the read itself.
class HideFixesFromTheGrid : public Recording {
 public:
  HideFixesFromTheGrid(double from_s, double to_s) : from_s_(from_s), to_s_(to_s) {}
  bool hides_fix_from_grid(const FixSample& fix) override {
    const bool hide = fix.t_s >= from_s_ && fix.t_s < to_s_;
    hidden += hide;
    return hide;
  }
  std::int64_t hidden = 0;

 private:
  double from_s_, to_s_;
};

TEST(ForwardPass, AFixHiddenFromTheGridIsOneTheLogNeverHad) {
  // The reference: the same log written without the fixes of that stretch (the same random
  // streams, drawn on every row, so every other cell is the same; no SOG, whose cells the
  // synthetic log writes only beside a fix). The driven surge input is estimated from the
  // fixes' increments, so a fix hidden from the navigation filter alone still reaches it.
  const test::ScratchDir scratch;
  SyntheticLogOptions options;
  options.rows = 1500;
  options.seed = 4;
  options.truth = false;
  options.sog = false;
  const std::string full_log = write_synthetic_log_file(scratch.file("full.csv"), options);
  options.gps_gap_start_s = 60.05;  // between rows: no row time rounds across the edges
  options.gps_gap_length_s = 20.0;
  const std::string gap_log = write_synthetic_log_file(scratch.file("gap.csv"), options);

  const Config config = driven_config();
  ForwardPass hiding_pass(config, quiet());
  HideFixesFromTheGrid hiding(60.05, 80.05);
  hiding_pass.run(full_log, hiding);
  ForwardPass gap_pass(config, quiet());
  Recording gap;
  gap_pass.run(gap_log, gap);

  EXPECT_EQ(hiding.hidden, 100);  // 20 s of fixes at 5 Hz
  ASSERT_EQ(hiding.log.steps.size(), gap.log.steps.size());
  EXPECT_EQ(hiding.log.samples.size(), gap.log.samples.size());
  EXPECT_EQ(hiding.inputs, gap.inputs);
  EXPECT_EQ(hiding.forward, gap.forward);
  EXPECT_EQ(hiding.smoothed, gap.smoothed);

  // Hidden from the navigation filter alone, the fixes still move the input estimates.
  ForwardPass nav_only_pass(config, quiet());
  HideFixes nav_only(60.05, 80.05);
  nav_only_pass.run(full_log, nav_only);
  EXPECT_NE(nav_only.inputs, gap.inputs);
  EXPECT_NE(nav_only.forward, gap.forward);
}

TEST(ForwardPass, ACommandTheSettingsNeedAndTheLogLacksIsRefusedByEveryPass) {
  // With kf.input "command" the known-input KF would run on no command at all: replay, evaluate,
  // evaluate --withhold and tune (their passes read here) refuse the log by its missing column.
  const test::ScratchDir scratch;
  const std::string path = scratch.file("no_commands.csv");
  {
    std::ofstream out(path);
    out << "time_s,lat_deg,lon_deg,heading_deg\n";
    for (int i = 0; i < 50; ++i)
      out << 0.1 * i << ",42.36," << -71.05 + 1e-6 * i << "," << 90 << "\n";
  }
  Config config = default_config();
  config.surge.kf.input = KfInput::kCommand;
  for (const bool navigation : {true, false}) {
    ForwardPassOptions options = quiet();
    options.navigation = navigation;
    ForwardPass pass(config, options);
    Recording observer;
    try {
      pass.run(path, observer);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("has no 'throttle_pct' column"), std::string::npos)
          << error.what();
    }
    EXPECT_TRUE(observer.log.steps.empty());
  }
}

}  // namespace
}  // namespace jaia_aie
