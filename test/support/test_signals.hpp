#pragma once
// Deterministic random numbers and synthetic data for the tests: std::mt19937_64 (whose output
// sequence the standard fixes) with our own uniform and Box–Muller normal transforms, so the
// data are bit-identical across standard libraries (std::normal_distribution is not).
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/settings.hpp"

namespace jaia_aie::testing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in (0, 1): 53 random bits, never exactly 0.
  double uniform() {
    const std::uint64_t bits = engine_() >> 11;
    return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Standard normal by Box–Muller (both values of each pair are used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * kPi<double> * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Measurements simulated from the discrete augmented model x_{k+1} = A x_k + B u_k + w_k,
/// y_k = C x_k + v_k (w ~ N(0, process_sigma² I on p, v), v ~ N(0, noise_sigma²)).
struct SyntheticRun {
  std::vector<double> input;         ///< true u_k
  std::vector<double> clean_output;  ///< C x_k without measurement noise
  std::vector<double> measurement;   ///< y_k, NaN where a gap was inserted
};

/// `input(k)` gives u_k. Every `gap_period` steps (0: never) a gap of `gap_length` NaNs starts.
template <class InputFn>
SyntheticRun simulate(const IncrementModel<double>& model, long steps, InputFn input,
                      double noise_sigma, double process_sigma, std::uint64_t seed,
                      long gap_period = 0, long gap_length = 0, long first_gap = 100) {
  Random random(seed);
  SyntheticRun run;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (long k = 0; k < steps; ++k) {
    const double u = input(k);
    const double clean = model.C() * x;
    double y = clean + noise_sigma * random.normal();
    if (gap_period > 0 && k >= first_gap && (k - first_gap) % gap_period < gap_length)
      y = std::numeric_limits<double>::quiet_NaN();
    run.input.push_back(u);
    run.clean_output.push_back(clean);
    run.measurement.push_back(y);
    Eigen::Vector3d w(process_sigma * random.normal(), process_sigma * random.normal(), 0.0);
    x = model.A() * x + model.B() * u + w;
  }
  return run;
}

/// A random symmetric positive definite n×n matrix with eigenvalues in [lo, hi].
inline Eigen::MatrixXd random_spd(Random& random, int n, double lo, double hi) {
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) M(i, j) = random.normal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = random.uniform(lo, hi);
  Eigen::MatrixXd S = Q * d.asDiagonal() * Q.transpose();
  return 0.5 * (S + S.transpose());
}

/// Noise settings with full (non-diagonal) V1 and P0, so that the tests exercise every entry
/// of the coordinate transforms an implementation may use.
inline NoiseSettings<double> random_noise(Random& random, double v1_scale = 1e-3,
                                          double v2 = 4e-4) {
  NoiseSettings<double> noise;
  noise.V1 = random_spd(random, 3, 0.1 * v1_scale, v1_scale);
  noise.V2 = v2;
  noise.P0 = random_spd(random, 3, 0.1, 1.0);
  noise.x0 = Eigen::Vector3d(random.normal(), random.normal(), random.normal());
  return noise;
}

/// The paper's slowly varying test input for surge: 0.5 + 0.3 sin(2π k / 400).
inline double slow_surge_input(long k) {
  return 0.5 + 0.3 * std::sin(2.0 * kPi<double> * static_cast<double>(k) / 400.0);
}

}  // namespace jaia_aie::testing
