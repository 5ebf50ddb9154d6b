// Step and ramp fits: parameter recovery, interval coverage, agreement with an independent
// Gauss–Newton fit, the paper's four-point case, rank deficiency, validation, robust loss and
// heading unwrapping.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <iostream>

#include "experiment_fixtures.hpp"
#include "identify/experiment.hpp"

namespace jaia_aie::identify {
namespace {

using testing::contains;
using testing::fit_speed;
using testing::kHeadingA;
using testing::kHeadingB;
using testing::kSurgeA;
using testing::kSurgeB;
using testing::kSurgeInput;
using testing::parse_text;
using testing::sample;
using testing::surge_speed;
using testing::to_table;

TEST(Response, MatchesTheClosedFormsAndTheirDerivatives) {
  for (double a : {1e-4, 0.05, 0.66, 3.0}) {
    for (double t : {0.3, 1.0, 7.5}) {
      const double t0 = 0.2;
      const double v = first_order_response(ResponseKind::kSpeed, t, 0.5, a, 2.0, t0, 0.0, 0.0);
      EXPECT_NEAR(v, testing::step_speed(t, a, 2.0, 0.5, t0), 1e-12 * (1.0 + std::fabs(v)));
      const double x = first_order_response(ResponseKind::kDistance, t, 0.5, a, 2.0, t0, 0.0, 1.5);
      // The textbook form cancels for small a τ; there, compare with its Taylor series.
      const double tau = t - t0;
      const double reference =
          a * tau < 1e-2
              ? 1.5 + 2.0 * 0.5 * tau * tau / 2.0 * (1.0 - a * tau / 3.0 + a * tau * a * tau / 12.0)
              : testing::step_distance(t, a, 2.0, 0.5, t0, 1.5);
      EXPECT_NEAR(x, reference, 1e-10 * (1.0 + std::fabs(x)));
    }
  }
  // Before the onset: the initial rate, and the offset moving with it.
  EXPECT_DOUBLE_EQ(first_order_response(ResponseKind::kYawRate, 0.0, 1.0, 1.0, 1.0, 1.0, 0.3, 0.0),
                   0.3);
  EXPECT_DOUBLE_EQ(first_order_response(ResponseKind::kHeading, 0.0, 1.0, 1.0, 1.0, 1.0, 0.3, 2.0),
                   2.0 - 0.3);

  // The Jet derivative with respect to a agrees with a central difference.
  using Jet = ceres::Jet<double, 1>;
  const Jet a(0.7, 0);
  const Jet v = first_order_response(ResponseKind::kHeading, 3.0, 1.0, a, Jet(0.5), Jet(0.4),
                                     Jet(0.1), Jet(0.0));
  const double h = 1e-6;
  const auto at = [](double av) {
    return first_order_response(ResponseKind::kHeading, 3.0, 1.0, av, 0.5, 0.4, 0.1, 0.0);
  };
  EXPECT_NEAR(v.v[0], (at(0.7 + h) - at(0.7 - h)) / (2.0 * h), 1e-7);
}

TEST(StepFit, RecoversKnownParameters) {
  const FitReport report = fit_speed(surge_speed(1, 40));
  EXPECT_EQ(report.mode, "step");
  EXPECT_EQ(report.n, 40);
  EXPECT_EQ(report.p, 3);  // a, b, t0
  ASSERT_FALSE(report.rank_deficient);
  EXPECT_NEAR(report.a.value, kSurgeA, 4.0 * *report.a.stddev);
  EXPECT_NEAR(report.b.value, kSurgeB, 4.0 * *report.b.stddev);
  EXPECT_NEAR(report.find("t0")->value, 0.5, 4.0 * *report.find("t0")->stddev);
  EXPECT_GT(report.fit_percent, 90.0);
  EXPECT_EQ(report.interval_method, "student-t");
  EXPECT_NEAR(report.quantile, student_t_quantile(0.95, 37), 1e-12);
  EXPECT_NEAR(report.sigma_hat, 0.02, 0.007);
  // The stated formulas.
  EXPECT_NEAR(report.mse, report.ssr / 40.0, 1e-15);
  EXPECT_NEAR(report.aic, 40.0 * std::log(report.ssr / 40.0) + 2.0 * 3, 1e-9);
  EXPECT_NEAR(report.bic, 40.0 * std::log(report.ssr / 40.0) + 3 * std::log(40.0), 1e-9);
  EXPECT_TRUE(report.whiteness.available);
}

// Over 50 seeded trials the 95 % intervals should hold the truth about 47.5 times. The count
// is Binomial(50, 0.95) if the intervals are calibrated: P(X ≤ 42) = 0.00076, so requiring at
// least 43 (86 %) fails a calibrated method less than once in a thousand runs, while intervals
// that are too narrow by a factor of 2 (coverage ≈ 68 %) would pass with P < 1e-4.
TEST(StepFit, NinetyFivePercentIntervalsCoverTheTruth) {
  int a_covered = 0;
  int b_covered = 0;
  int t0_covered = 0;
  for (unsigned seed = 100; seed < 150; ++seed) {
    const FitReport report = fit_speed(surge_speed(seed));
    ASSERT_FALSE(report.rank_deficient);
    a_covered += contains(report.a, kSurgeA);
    b_covered += contains(report.b, kSurgeB);
    t0_covered += contains(*report.find("t0"), 0.5);
  }
  EXPECT_GE(a_covered, 43);
  EXPECT_GE(b_covered, 43);
  EXPECT_GE(t0_covered, 43);
  std::cout << "step coverage (of 50): a " << a_covered << ", b " << b_covered << ", t0 "
            << t0_covered << "\n";
}

// With σ given the intervals use the normal quantile and the unscaled covariance.
TEST(RampFit, NinetyFivePercentIntervalsCoverTheTruthWithSigmaGiven) {
  const double sigma_rad = 0.5 * kPi<double> / 180.0;
  int a_covered = 0;
  int b_covered = 0;
  for (unsigned seed = 200; seed < 250; ++seed) {
    testing::Samples s = sample(
        [](double t) { return testing::ramp_heading(t, kHeadingA, kHeadingB, 1.0, 1.0, 0.3); }, 0.0,
        0.1, 120, sigma_rad, seed);
    for (double& y : s.y) y *= 180.0 / kPi<double>;
    FitOptions options;
    options.sigma = sigma_rad;
    const FitReport report =
        fit_experiment(load_ramp_data(to_table(s, "heading_deg"), 1.0), {}, options);
    ASSERT_FALSE(report.rank_deficient);
    EXPECT_EQ(report.interval_method, "normal");
    a_covered += contains(report.a, kHeadingA);
    b_covered += contains(report.b, kHeadingB);
  }
  EXPECT_GE(a_covered, 43);
  EXPECT_GE(b_covered, 43);
  std::cout << "ramp coverage (of 50): a " << a_covered << ", b " << b_covered << "\n";
}

// An independent least-squares fit of the closed form v = (b u/a)(1 − e^{−a(t−t0)}):
// Gauss–Newton with finite-difference Jacobians and step halving, no Ceres, no library model.
Eigen::Vector3d gauss_newton(const testing::Samples& s, Eigen::Vector3d theta) {
  auto residuals = [&](const Eigen::Vector3d& p) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(s.t.size()));
    for (std::size_t i = 0; i < s.t.size(); ++i)
      r(static_cast<Eigen::Index>(i)) =
          s.y[i] - testing::step_speed(s.t[i], p(0), p(1), kSurgeInput, p(2));
    return r;
  };
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd r = residuals(theta);
    Eigen::MatrixXd jacobian(r.size(), 3);
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step(j) = 1e-7 * std::max(1.0, std::fabs(theta(j)));
      jacobian.col(j) = (residuals(theta + step) - residuals(theta - step)) / (2.0 * step(j));
    }
    const Eigen::Vector3d delta =
        -(jacobian.transpose() * jacobian).ldlt().solve(jacobian.transpose() * r);
    double scale = 1.0;
    while (scale > 1e-6 && residuals(theta + scale * delta).squaredNorm() > r.squaredNorm())
      scale *= 0.5;
    theta += scale * delta;
    if (delta.norm() * scale < 1e-13) break;
  }
  return theta;
}

TEST(StepFit, AgreesWithAnIndependentGaussNewtonFit) {
  for (unsigned seed : {3u, 4u, 5u}) {
    const testing::Samples s = surge_speed(seed, 40);
    const FitReport report = fit_speed(s);
    const Eigen::Vector3d independent = gauss_newton(s, Eigen::Vector3d(0.5, 2.0, 0.4));
    // Both minimise the same sum of squares: they agree to the solvers' tolerances.
    EXPECT_NEAR(report.a.value, independent(0), 1e-6 * independent(0));
    EXPECT_NEAR(report.b.value, independent(1), 1e-6 * independent(1));
    EXPECT_NEAR(report.find("t0")->value, independent(2), 1e-6);
  }
}

// The paper's tank test had four points. With t0 known (p = 2, N − p = 2) and with t0 fitted
// (p = 3, N − p = 1) the problem is solvable — the Jacobian has full rank — but poorly
// determined: σ̂ rests on 1 or 2 degrees of freedom, so the Student-t quantile is 4.30 or 12.7
// and the intervals are wide. The report says so with finite, wide intervals rather than
// claiming rank deficiency; the intervals still cover the truth at about the nominal rate.
TEST(StepFit, FourTankPointsGiveFiniteButWideIntervals) {
  auto four_points = [](unsigned seed) {
    return sample(
        [](double t) { return testing::step_speed(t, kSurgeA, kSurgeB, kSurgeInput, 0.0); }, 1.0,
        1.0, 4, 0.03, seed);
  };
  ExperimentOptions known_onset;
  known_onset.t0 = 0.0;
  const FitReport two = fit_speed(four_points(11), known_onset);
  ASSERT_FALSE(two.rank_deficient);
  EXPECT_EQ(two.p, 2);
  EXPECT_NEAR(two.quantile, 4.30265, 1e-5);
  EXPECT_TRUE(contains(two.a, kSurgeA));
  EXPECT_FALSE(two.whiteness.available);  // fewer than 10 residuals

  const FitReport three = fit_speed(four_points(11));
  ASSERT_FALSE(three.rank_deficient);
  EXPECT_EQ(three.p, 3);
  EXPECT_NEAR(three.quantile, 12.7062, 1e-4);
  ASSERT_TRUE(three.a.ci95 && two.a.ci95);
  const double wide = three.a.ci95->second - three.a.ci95->first;
  EXPECT_GT(wide, two.a.ci95->second - two.a.ci95->first);
  EXPECT_GT(wide, 0.2 * kSurgeA) << "four points do not pin a down";

  int covered = 0;
  for (unsigned seed = 300; seed < 350; ++seed)
    covered += contains(fit_speed(four_points(seed), known_onset).a, kSurgeA);
  EXPECT_GE(covered, 43);
  std::cout << "four-point coverage of a (of 50): " << covered << "\n";
}

// Only the steady state observed: v = b u / a fixes the ratio, not a and b. Rank deficient.
TEST(StepFit, SteadyStateOnlyDataAreRankDeficient) {
  const testing::Samples s = surge_speed(21, 20, 1.0, -60.0, 0.01);
  ExperimentOptions known_onset;
  known_onset.t0 = -60.0;
  const FitReport report = fit_speed(s, known_onset);
  EXPECT_TRUE(report.rank_deficient) << "condition number " << report.condition_number;
  EXPECT_FALSE(report.a.stddev);
  const nlohmann::json json = to_json(report);
  EXPECT_TRUE(json["rank_deficient"].get<bool>());
  EXPECT_TRUE(json["stddev"]["a"].is_null());
  EXPECT_TRUE(json["ci95"]["b"].is_null());
}

TEST(StepFit, DistanceDataFitTheIntegral) {
  const testing::Samples s = sample(
      [](double t) { return testing::step_distance(t, kSurgeA, kSurgeB, kSurgeInput, 0.5, 2.0); },
      0.0, 0.2, 50, 0.01, 31);
  const FitReport report =
      fit_experiment(load_step_data(to_table(s, "distance_m"), kSurgeInput), {}, {});
  ASSERT_FALSE(report.rank_deficient);
  EXPECT_EQ(report.quantity, "distance_m");
  EXPECT_NE(report.find("x0"), nullptr);
  EXPECT_NEAR(report.a.value, kSurgeA, 4.0 * *report.a.stddev);
  EXPECT_NEAR(report.find("x0")->value, 2.0, 4.0 * *report.find("x0")->stddev);
}

TEST(RampFit, UnwrapsHeadingThroughNorth) {
  auto headings = [](double theta0_deg) {
    testing::Samples s = sample(
        [](double t) { return testing::ramp_heading(t, kHeadingA, kHeadingB, 1.0, 1.0, 0.0); }, 0.0,
        0.1, 150, 0.004, 41);
    for (double& y : s.y) y = std::fmod(y * 180.0 / kPi<double> + theta0_deg + 720.0, 360.0);
    return s;
  };
  const FitReport wrapped =
      fit_experiment(load_ramp_data(to_table(headings(300.0), "heading_deg"), 1.0), {}, {});
  const FitReport plain =
      fit_experiment(load_ramp_data(to_table(headings(10.0), "heading_deg"), 1.0), {}, {});
  // 150 samples turning ~90°/s·... cross north in the first; the fits agree.
  EXPECT_NEAR(wrapped.a.value, plain.a.value, 1e-6);
  EXPECT_NEAR(wrapped.b.value, plain.b.value, 1e-6);
  EXPECT_NEAR(wrapped.a.value, kHeadingA, 4.0 * *wrapped.a.stddev);
  EXPECT_EQ(wrapped.quantity_unit, "rad");
}

TEST(RampFit, YawRateData) {
  testing::Samples s = sample(
      [](double t) {
        return testing::step_speed(t, kHeadingA, kHeadingB, 1.0, 1.0) * 180.0 / kPi<double>;
      },
      0.0, 0.1, 100, 0.5, 51);
  const FitReport report = fit_experiment(load_ramp_data(to_table(s, "yaw_rate_dps"), 1.0), {}, {});
  EXPECT_EQ(report.quantity, "yaw_rate_dps");
  EXPECT_EQ(report.find("theta0"), nullptr);
  EXPECT_NEAR(report.a.value, kHeadingA, 4.0 * *report.a.stddev);
  EXPECT_NEAR(report.b.value, kHeadingB, 4.0 * *report.b.stddev);
}

TEST(StepFit, FittedInitialSpeed) {
  const testing::Samples s = sample(
      [](double t) {
        const double v_inf = kSurgeB * kSurgeInput / kSurgeA;
        return t < 1.0 ? 0.4 : v_inf + (0.4 - v_inf) * std::exp(-kSurgeA * (t - 1.0));
      },
      0.0, 0.2, 50, 0.01, 61);
  ExperimentOptions experiment;
  experiment.fit_initial_rate = true;
  const FitReport report = fit_speed(s, experiment);
  EXPECT_EQ(report.p, 4);
  EXPECT_NEAR(report.find("v0")->value, 0.4, 4.0 * *report.find("v0")->stddev);
  EXPECT_NEAR(report.a.value, kSurgeA, 4.0 * *report.a.stddev);
}

TEST(StepFit, HuberLossResistsOutliers) {
  testing::Samples s = surge_speed(71, 40);
  for (std::size_t i : {10u, 20u, 30u}) s.y[i] += 0.6;
  const FitReport plain = fit_speed(s);
  FitOptions robust;
  robust.loss = LossKind::kHuber;
  const FitReport huber = fit_speed(s, {}, robust);
  EXPECT_EQ(huber.loss, "huber");
  EXPECT_GT(huber.loss_scale, 0.0);
  EXPECT_LT(std::fabs(huber.a.value - kSurgeA), std::fabs(plain.a.value - kSurgeA));
  EXPECT_NEAR(huber.a.value, kSurgeA, 0.05 * kSurgeA);
  FitOptions cauchy;
  cauchy.loss = LossKind::kCauchy;
  EXPECT_NEAR(fit_speed(s, {}, cauchy).a.value, kSurgeA, 0.05 * kSurgeA);
}

TEST(StepFit, ValidationOnHeldOutData) {
  const FitReport report = fit_speed(surge_speed(81, 40));
  // Another run: different noise and onset (t0 is re-fitted, a and b are held).
  const testing::Samples other = surge_speed(82, 40, 0.25, 1.3);
  const double fit =
      validate_experiment(report, load_step_data(to_table(other, "speed_mps"), 0.5), {}, {});
  EXPECT_GT(fit, 90.0);
  EXPECT_NEAR(fit, report.fit_percent, 5.0);
  // A wrong model validates badly.
  FitReport wrong = report;
  wrong.a.value *= 3.0;
  EXPECT_LT(validate_experiment(wrong, load_step_data(to_table(other, "speed_mps"), 0.5), {}, {}),
            fit - 20.0);
}

}  // namespace
}  // namespace jaia_aie::identify
