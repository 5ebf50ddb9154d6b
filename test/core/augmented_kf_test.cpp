// AugmentedKalmanFilter against the dense textbook filter of the augmented system in original
// coordinates, x_a = [p, v, p_prev, u]:
//     A_a = [[A, B], [0, 1]],  C_a = [C, 0],  V1_a = diag(V1, q_u),
//     P0_a = diag(P0, input_variance0),  x0_a = [x0; input0],
// and the tracking of a known constant / slow input on synthetic data.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "dense_reference.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "matrix_testing.hpp"
#include "test_signals.hpp"

namespace {

using jaia_aie::AugmentedKalmanFilter;
using jaia_aie::AugmentedKfSettings;
using jaia_aie::IncrementModel;
using jaia_aie::NoiseSettings;
using jaia_aie::reference::DenseKalmanFilter;
using jaia_aie::testing::RunErrorTracker;

DenseKalmanFilter<double> dense_augmented(const IncrementModel<double>& model,
                                          const NoiseSettings<double>& noise,
                                          const AugmentedKfSettings<double>& aug) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A.topLeftCorner(3, 3) = model.A();
  A.topRightCorner(3, 1) = model.B();
  A(3, 3) = 1.0;
  Eigen::RowVectorXd C = Eigen::RowVectorXd::Zero(4);
  C.head(3) = model.C();
  Eigen::MatrixXd V1 = Eigen::MatrixXd::Zero(4, 4);
  V1.topLeftCorner(3, 3) = noise.V1;
  V1(3, 3) = aug.q_u;
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(4, 4);
  P0.topLeftCorner(3, 3) = noise.P0;
  P0(3, 3) = aug.input_variance0;
  Eigen::VectorXd x0(4);
  x0 << noise.x0, aug.input0;
  return DenseKalmanFilter<double>(A, Eigen::VectorXd::Zero(4), C, V1, noise.V2, P0, x0);
}

// 3000 steps with gaps; tolerance 1e-9 relative to each quantity's largest magnitude over the
// run, as for the known-input filter (kalman_filter_test.cpp).
void compare_with_dense(const char* name, const IncrementModel<double>& model,
                        const AugmentedKfSettings<double>& aug, std::uint64_t seed) {
  SCOPED_TRACE(name);
  jaia_aie::testing::Random random(seed);
  const NoiseSettings<double> noise = jaia_aie::testing::random_noise(random);
  const long steps = 3000;
  const auto run = jaia_aie::testing::simulate(model, steps, jaia_aie::testing::slow_surge_input,
                                               0.02, 0.005, seed + 1, 173, 6);
  AugmentedKalmanFilter<double> kf(model, noise, aug);
  DenseKalmanFilter<double> dense = dense_augmented(model, noise, aug);
  RunErrorTracker output("output"), input("input"), state("state"), innovation("innovation"),
      innovation_variance("innovation_variance"), input_variance("input_variance");
  for (long k = 0; k < steps; ++k) {
    const double y = run.measurement[static_cast<std::size_t>(k)];
    const jaia_aie::Status status = kf.step(y);
    dense.step(y, 0.0);
    ASSERT_TRUE(status.ok()) << "step " << k << " status " << status.bits;
    ASSERT_EQ(status.has(jaia_aie::kNoMeasurement), !std::isfinite(y));
    output.update(kf.output(), dense.output(), k);
    input.update(kf.input(), dense.state()(3), k);
    state.update(kf.state(), dense.state().head(3), k);
    innovation.update(kf.innovation(), dense.innovation(), k);
    innovation_variance.update(kf.innovation_variance(), dense.innovation_variance(), k);
    input_variance.update(kf.input_variance(), dense.covariance()(3, 3), k);
  }
  for (const RunErrorTracker* t :
       {&output, &input, &state, &innovation, &innovation_variance, &input_variance}) {
    EXPECT_TRUE(t->check(1e-9));
    std::cout << "[ measured ] " << name << " " << t->name() << ": " << t->relative_error()
              << " (tolerance 1e-9)\n";
  }
}

TEST(AugmentedKfVsDense, SurgePaper) {
  AugmentedKfSettings<double> aug;
  aug.q_u = 1e-3;
  aug.input_variance0 = 0.5;
  aug.input0 = 0.2;
  compare_with_dense("surge", IncrementModel<double>::surge_paper(), aug, 71);
}

TEST(AugmentedKfVsDense, HeadingPaperZeroInputNoise) {
  AugmentedKfSettings<double> aug;
  aug.q_u = 0.0;  // allowed: a constant unknown input
  compare_with_dense("heading_q0", IncrementModel<double>::heading_paper(), aug, 72);
}

// Tracking: the surge model with a constant input 0.7 (then a slow sine), σ = 0.02 noise,
// V1 = 1e-6 diag(1, 1, 0), V2 = σ². For a constant input the random-walk variance q_u = 1e-6
// makes the estimate converge like a slow average: after 1000 steps it must be within 0.02
// (3 % of 0.7) of the truth, RMS over steps 1000–3000. For the slow sine (amplitude 0.3,
// period 400 steps) a faster walk q_u = 1e-4 is needed; bound: correlation > 0.95 and RMS
// error < 0.06 (a fifth of the amplitude; the estimate lags by a few steps).
TEST(AugmentedKfTracking, ConstantAndSlowInput) {
  const auto model = IncrementModel<double>::surge_paper();
  NoiseSettings<double> noise;
  noise.V1 = Eigen::Vector3d(1e-6, 1e-6, 0.0).asDiagonal();
  noise.V2 = 4e-4;
  struct Case {
    const char* name;
    double q_u;
    double (*input)(long);
    double rms_bound;
    double correlation_bound;
  };
  const Case cases[] = {
      {"constant", 1e-6, [](long) { return 0.7; }, 0.02, -2.0},
      {"slow_sine", 1e-4, jaia_aie::testing::slow_surge_input, 0.06, 0.95},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    AugmentedKfSettings<double> aug;
    aug.q_u = c.q_u;
    AugmentedKalmanFilter<double> kf(model, noise, aug);
    const long steps = 3000, warm_up = 1000;
    const auto run = jaia_aie::testing::simulate(model, steps, c.input, 0.02, 0.0, 73, 400, 5);
    double se = 0, st = 0, sh = 0, stt = 0, shh = 0, sth = 0;
    long n = 0;
    for (long k = 0; k < steps; ++k) {
      ASSERT_TRUE(kf.step(run.measurement[static_cast<std::size_t>(k)]).ok());
      if (k < warm_up) continue;
      const double t = run.input[static_cast<std::size_t>(k)], h = kf.input();
      se += (t - h) * (t - h);
      st += t;
      sh += h;
      stt += t * t;
      shh += h * h;
      sth += t * h;
      ++n;
    }
    const double dn = static_cast<double>(n);
    const double rms = std::sqrt(se / dn);
    const double vt = stt / dn - (st / dn) * (st / dn), vh = shh / dn - (sh / dn) * (sh / dn);
    const double correlation =
        vt > 0 ? (sth / dn - (st / dn) * (sh / dn)) / std::sqrt(vt * vh) : 1.0;
    std::cout << "[ measured ] " << c.name << ": input RMS error " << rms << " (< " << c.rms_bound
              << "), correlation " << correlation << "\n";
    EXPECT_LT(rms, c.rms_bound);
    if (c.correlation_bound > -1.0) {
      EXPECT_GT(correlation, c.correlation_bound);
    }
  }
}

}  // namespace
