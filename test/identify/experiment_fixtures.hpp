#pragma once
// The surge and heading vehicles of the experiment tests and the fits they share.
#include <cmath>

#include "identify/experiment.hpp"
#include "jaia_aie/angles.hpp"
#include "synthetic.hpp"

namespace jaia_aie::identify::testing {

// The paper's surge model from m = 0.469, d = 0.311 (a = d/m, b = 1/m) at input 0.5.
constexpr double kSurgeA = 0.311 / 0.469;
constexpr double kSurgeB = 1.0 / 0.469;
constexpr double kSurgeInput = 0.5;
constexpr double kHeadingA = 1.82249;
constexpr double kHeadingB = 0.6;

inline bool contains(const ParameterEstimate& p, double truth) {
  return p.ci95 && p.ci95->first <= truth && truth <= p.ci95->second;
}

inline FitReport fit_speed(const Samples& s, const ExperimentOptions& experiment = {},
                           const FitOptions& options = {}, double input = kSurgeInput) {
  return fit_experiment(load_step_data(to_table(s, "speed_mps"), input), experiment, options);
}

inline Samples surge_speed(unsigned seed, int count = 30, double dt = 0.25, double t0 = 0.5,
                           double sigma = 0.02) {
  return sample([=](double t) { return step_speed(t, kSurgeA, kSurgeB, kSurgeInput, t0); }, 0.0, dt,
                count, sigma, seed);
}

}  // namespace jaia_aie::identify::testing
