// One objective evaluation of `jaia-aie tune`: a filter pass over one channel of a 1 h log
// (3600 s / 0.546 s = 6593 grid steps) and its log-likelihood, per filter and lead; and one pass
// of the navigation filter over a 1 h track (18000 fixes, SOG and COG, 36000 headings).
#include <benchmark/benchmark.h>

#include "jaia_aie/grid_defaults.hpp"
#include "jaia_aie/presets.hpp"
#include "synthetic_channel.hpp"
#include "synthetic_track.hpp"
#include "tune/nav_objective.hpp"
#include "tune/objective.hpp"

namespace {

using namespace jaia_aie;

constexpr std::int64_t kHourSteps = static_cast<std::int64_t>(3600.0 / kDefaultStepS);  // 6593

tune::ChannelSeries hour_series(const ChannelConfig& channel) {
  const test::SyntheticChannel data = test::synthetic_channel(
      channel.make_model(kDefaultStepS), channel.noise, channel.augkf.q_u, 1.0, kHourSteps, 1);
  tune::ChannelSeries series;
  series.measured = data.y;
  series.measurements = kHourSteps;
  return series;
}

void BM_TuneObjective(benchmark::State& state) {
  const Config config = default_config();
  const ChannelConfig& channel = state.range(0) == 0 ? config.surge : config.heading;
  const tune::ChannelSeries series = hour_series(channel);
  const auto filter = static_cast<Estimator>(kFirstFilter + state.range(1));
  for (auto _ : state) {
    const tune::Score score = tune::score_channel(channel, config.step_s, filter, series);
    benchmark::DoNotOptimize(score.log_likelihood);
  }
  state.SetItemsProcessed(state.iterations() * kHourSteps);
  state.SetLabel(std::string(channel_name(channel.channel)) + " " + estimator_name(filter));
}
// {channel: 0 surge (ne 4, nf 8), 1 heading (ne 3, nf 4)} × {filter: 0 AIE, 1 KF, 2 augmented KF}
BENCHMARK(BM_TuneObjective)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// The AIE scored 1 to L steps ahead (docs/tuning.md, "The AIE's lead"), the heading channel.
void BM_TuneAieLead(benchmark::State& state) {
  const Config config = default_config();
  const tune::ChannelSeries series = hour_series(config.heading);
  const int lead = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const tune::Score score = tune::score_aie_lead(config.heading, config.step_s, series, lead);
    benchmark::DoNotOptimize(score.log_likelihood);
  }
  state.SetItemsProcessed(state.iterations() * kHourSteps);
}
BENCHMARK(BM_TuneAieLead)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_NavigationObjective(benchmark::State& state) {
  const Config config = default_config();
  const tune::TuneLog log = test::synthetic_track(config, test::TrackNoise{}, 3600.0, 1);
  const tune::NavigationSeries series = tune::navigation_series(log, config);
  for (auto _ : state) {
    const tune::NavigationScore score = tune::score_navigation(config, series, tune::FixHoldout{});
    benchmark::DoNotOptimize(score.log_likelihood);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(series.samples.size()));
}
BENCHMARK(BM_NavigationObjective)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
