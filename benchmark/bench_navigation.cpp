// Per-call cost of the navigation filter's steps (goal: ≤ 400 ns each) and of one RTS step.
// Registered statically; bench_filters.cpp's main() runs them with the others.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/rts_smoother.hpp"

namespace {

using namespace jaia_aie;

/// A filter under way: 60 s of fixes and headings on a gentle turn.
NavigationFilter<double> filter_under_way() {
  NavigationFilter<double> f(default_navigation_settings<double>(InputSource::kAie));
  f.set_inputs(0.7, 0.18);
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k, psi = 0.02 * t;
    f.predict_to(t);
    f.fuse_heading(psi, 3e-4);
    if (k % 10 == 0) f.fuse_gps(75.0 * std::sin(psi), 75.0 - 75.0 * std::cos(psi), 2.25, 2.25);
  }
  return f;
}

/// Every 1024 calls the filter is restored (outside the timing) to the state under way: a
/// prediction-only run of 10⁴+ steps would otherwise let decaying cross-covariances reach
/// subnormal numbers (10× slower arithmetic) and repeated fixes at one time collapse P, neither
/// of which a navigating vehicle sees.
constexpr std::size_t kRestoreEvery = 1024;
void restore(benchmark::State& state, NavigationFilter<double>& f,
             const NavigationFilter<double>& under_way) {
  state.PauseTiming();
  f = under_way;
  state.ResumeTiming();
}

/// Small deterministic perturbations, prepared outside the timed loop.
std::vector<double> wobble(double amplitude) {
  std::vector<double> v(1024);
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = amplitude * std::sin(1.7 * static_cast<double>(k)) * std::cos(0.3 * k);
  return v;
}

/// Predictions over 0.1 s (one sub-step: a 10 Hz compass interval) from `under_way`.
void time_predictions(benchmark::State& state, const NavigationFilter<double>& under_way) {
  NavigationFilter<double> f = under_way;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.predict_to(f.time() + 0.1));
    benchmark::DoNotOptimize(f.state().data());
    if (++k % kRestoreEvery == 0) restore(state, f, under_way);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// One prediction over 0.1 s by the driven filter.
void BM_NavPredict(benchmark::State& state) { time_predictions(state, filter_under_way()); }
BENCHMARK(BM_NavPredict);

// The same prediction by the kinematic filter (replay's default) a second after a throttle step:
// the speed-noise schedule's departure is evaluated at the sub-step (one exp more), the yaw
// rate's noise by the rudder.
void BM_NavPredictScheduled(benchmark::State& state) {
  NavigationFilter<double> under_way(default_navigation_settings<double>(InputSource::kNone));
  under_way.predict_to(0.0);
  under_way.set_speed_command(0.0);
  under_way.set_yaw_command(10.0);
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k, psi = 0.02 * t;
    if (k == 590) under_way.set_speed_command(80.0);
    under_way.predict_to(t);
    under_way.fuse_heading(psi, 3e-4);
    if (k % 10 == 0)
      under_way.fuse_gps(75.0 * std::sin(psi), 75.0 - 75.0 * std::cos(psi), 2.25, 2.25);
  }
  time_predictions(state, under_way);
}
BENCHMARK(BM_NavPredictScheduled);

// One GPS fix (2-D update with gate, Joseph form, symmetry and positive-definiteness checks).
void BM_NavFuseGps(benchmark::State& state) {
  const NavigationFilter<double> under_way = filter_under_way();
  NavigationFilter<double> f = under_way;
  const std::vector<double> noise = wobble(1.5);
  const double north = f.state()(kNavNorth), east = f.state()(kNavEast);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.fuse_gps(north + noise[k], east - noise[k], 2.25, 2.25));
    k = (k + 1) & (noise.size() - 1);
    if (k == 0) restore(state, f, under_way);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NavFuseGps);

// One compass heading (scalar update, wrapped innovation).
void BM_NavFuseHeading(benchmark::State& state) {
  const NavigationFilter<double> under_way = filter_under_way();
  NavigationFilter<double> f = under_way;
  const std::vector<double> noise = wobble(0.0175);
  const double heading = f.state()(kNavHeading);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.fuse_heading(heading + noise[k], 3e-4));
    k = (k + 1) & (noise.size() - 1);
    if (k == 0) restore(state, f, under_way);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NavFuseHeading);

// One ground-velocity vector (SOG and COG together: a 2-D update like the fix's).
void BM_NavFuseVelocity(benchmark::State& state) {
  const NavigationFilter<double> under_way = filter_under_way();
  NavigationFilter<double> f = under_way;
  const std::vector<double> noise = wobble(0.05);
  const Eigen::Vector2d v = f.ground_velocity();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.fuse_ground_velocity(v(0) + noise[k], v(1) - noise[k], 0.0025));
    k = (k + 1) & (noise.size() - 1);
    if (k == 0) restore(state, f, under_way);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NavFuseVelocity);

// One backward RTS step (a 10×10 L D Lᵀ factorisation and solve, the gain products).
void BM_NavRtsStep(benchmark::State& state) {
  NavigationFilter<double> f = filter_under_way();
  const NavigationFilter<double>::Record current = f.record();
  f.predict_to(f.time() + 0.1);
  f.fuse_heading(f.state()(kNavHeading), 3e-4);
  const NavigationFilter<double>::Record next = f.record();
  const SmoothedEstimate<double, kNavMaxStates> next_smoothed = rts_start(next);
  SmoothedEstimate<double, kNavMaxStates> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rts_step(current, next, next_smoothed, out));
    benchmark::DoNotOptimize(out.state.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NavRtsStep);

}  // namespace
