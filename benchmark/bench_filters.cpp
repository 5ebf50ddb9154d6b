// One filter step per iteration, on a fixed noisy measurement sequence (paper configurations).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dense_reference.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/presets.hpp"

namespace {

using namespace jaia_aie;

/// Increments of a vehicle whose input varies slowly, plus white noise; 1 in 50 missing.
std::vector<double> measurements(double mean_increment, double noise_std) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, noise_std);
  std::vector<double> y(4096);
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = mean_increment * (1.0 + 0.3 * std::sin(0.01 * static_cast<double>(k))) + noise(rng);
    if (k % 50 == 49) y[k] = std::nan("");
  }
  return y;
}

const std::vector<double>& surge_measurements() {
  static const std::vector<double> y = measurements(1.0, 0.5);
  return y;
}
const std::vector<double>& heading_measurements() {
  static const std::vector<double> y = measurements(0.02, 0.02);
  return y;
}

template <class Filter, class StepFunction>
void run_steps(benchmark::State& state, Filter& filter, const std::vector<double>& y,
               StepFunction step) {
  std::size_t k = 0;
  for (auto _ : state) {
    const Status status = step(filter, y[k]);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(filter.output());
    k = (k + 1) & (y.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class Estimator>
void BM_AieStep(benchmark::State& state, ChannelPreset<double> (*preset)(),
                const std::vector<double>& (*data)()) {
  const ChannelPreset<double> c = preset();
  Estimator aie(c.model(), c.noise, c.aie);
  run_steps(state, aie, data(), [](Estimator& f, double y) { return f.step(y); });
}

void BM_KfStep(benchmark::State& state, ChannelPreset<double> (*preset)(),
               const std::vector<double>& (*data)()) {
  const ChannelPreset<double> c = preset();
  KalmanFilter<double> kf(c.model(), c.noise);
  const double u = c.nominal_input;
  run_steps(state, kf, data(), [u](KalmanFilter<double>& f, double y) { return f.step(y, u); });
}

void BM_AugKfStep(benchmark::State& state, ChannelPreset<double> (*preset)(),
                  const std::vector<double>& (*data)()) {
  const ChannelPreset<double> c = preset();
  AugmentedKalmanFilter<double> akf(c.model(), c.noise, c.augkf);
  run_steps(state, akf, data(),
            [](AugmentedKalmanFilter<double>& f, double y) { return f.step(y); });
}

/// The dense MatrixXd transcription of §4 used as the tests' reference.
void BM_AieStepDense(benchmark::State& state, ChannelPreset<double> (*preset)(),
                     const std::vector<double>& (*data)()) {
  const ChannelPreset<double> c = preset();
  reference::DenseAie<double> dense(c.model(), c.noise, c.aie);
  std::size_t k = 0;
  const std::vector<double>& y = data();
  for (auto _ : state) {
    dense.step(y[k]);
    benchmark::DoNotOptimize(dense.output());
    k = (k + 1) & (y.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

int main(int argc, char** argv) {
  // Registered by hand: the fixed-size estimators are different types behind one name.
  benchmark::RegisterBenchmark("BM_AieStep/surge_paper", BM_AieStep<SurgePaperAie>,
                               surge_preset<double>, surge_measurements);
  benchmark::RegisterBenchmark("BM_AieStep/heading_paper", BM_AieStep<HeadingPaperAie>,
                               heading_preset<double>, heading_measurements);
  benchmark::RegisterBenchmark("BM_AieStepRuntime/surge_paper", BM_AieStep<RuntimeAie>,
                               surge_preset<double>, surge_measurements);
  benchmark::RegisterBenchmark("BM_AieStepRuntime/heading_paper", BM_AieStep<RuntimeAie>,
                               heading_preset<double>, heading_measurements);
  benchmark::RegisterBenchmark("BM_AieStepDense/surge_paper", BM_AieStepDense, surge_preset<double>,
                               surge_measurements);
  benchmark::RegisterBenchmark("BM_AieStepDense/heading_paper", BM_AieStepDense,
                               heading_preset<double>, heading_measurements);
  benchmark::RegisterBenchmark("BM_KfStep/surge_paper", BM_KfStep, surge_preset<double>,
                               surge_measurements);
  benchmark::RegisterBenchmark("BM_AugKfStep/surge_paper", BM_AugKfStep, surge_preset<double>,
                               surge_measurements);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
