// The AIE's divergence monitor and variable-rate forgetting (algorithm.md §4, "Divergence
// monitor" and "Variable-rate forgetting"): the issue's diverging surge configuration survives,
// healthy configurations are never reset, each criterion fires on its own, and both options
// agree with the dense reference's literal transcription.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "dense_reference.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/presets.hpp"
#include "matrix_testing.hpp"
#include "test_signals.hpp"

namespace {

using jaia_aie::AieForgetting;
using jaia_aie::AieSettings;
using jaia_aie::IncrementModel;
using jaia_aie::NoiseSettings;
using jaia_aie::RuntimeAie;
using jaia_aie::Status;
using jaia_aie::testing::SyntheticRun;

AieSettings<double> settings(int ne, int nf, double Rd, double rtheta, double lambda = 1.0) {
  AieSettings<double> s;
  s.ne = ne;
  s.nf = nf;
  s.Rz = 1.0;
  s.Rd = Rd;
  s.Rtheta = AieSettings<double>::ThetaMatrix::Identity(2 * ne + 1, 2 * ne + 1) * rtheta;
  s.lambda = lambda;
  return s;
}

/// The diverging configuration: surge channel, ne = nf = 2, Rd = Rθ = 1e-3.
AieSettings<double> diverging() { return settings(2, 2, 1e-3, 1e-3); }

/// The surge channel on the paper's model, measured with the preset's own noise level
/// (σ² = V2 = 4.46 m², two GPS fixes differenced) and the slow input 0.5 + 0.3 sin (peak 0.8).
SyntheticRun surge_run(long steps, std::uint64_t seed) {
  return jaia_aie::testing::simulate(
      IncrementModel<double>::surge_paper(), steps, jaia_aie::testing::slow_surge_input,
      std::sqrt(jaia_aie::surge_preset<double>().noise.V2), 0.0, seed, 500, 5);
}

struct RunSummary {
  double max_abs_input = 0.0;  // +inf once û is not finite
  double output_rms = 0.0;     // ΔŜ against the noise-free increment
  long runaway_steps = 0, resets = 0;
};

RunSummary run(const AieSettings<double>& s, const SyntheticRun& data) {
  const auto preset = jaia_aie::surge_preset<double>();
  RuntimeAie aie(IncrementModel<double>::surge_paper(), preset.noise, s);
  RunSummary r;
  double sum = 0.0;
  for (std::size_t k = 0; k < data.measurement.size(); ++k) {
    const Status status = aie.step(data.measurement[k]);
    r.runaway_steps += status.has(jaia_aie::kInputRunaway);
    r.resets += status.has(jaia_aie::kInputReset);
    const double u = std::isfinite(aie.input()) ? std::fabs(aie.input()) : HUGE_VAL;
    r.max_abs_input = std::max(r.max_abs_input, u);
    const double e = aie.output() - data.clean_output[k];
    sum += e * e;
  }
  r.output_rms = std::sqrt(sum / static_cast<double>(data.measurement.size()));
  return r;
}

double peak(const std::vector<double>& v) {
  double p = 0.0;
  for (double x : v) p = std::max(p, std::fabs(x));
  return p;
}

// Without the monitor û runs away: on seed 7 it reaches ≈ 9400 (the bound 1e4 is not crossed, so
// input_runaway stays silent), more than 10⁴ × the true peak.
TEST(AieHealth, DivergingConfigurationRunsAwayWithoutMonitor) {
  const SyntheticRun data = surge_run(20000, 7);
  AieSettings<double> s = diverging();
  s.health.enabled = false;
  const RunSummary r = run(s, data);
  std::cout << "[ measured ] without monitor: max |u_hat| = " << r.max_abs_input
            << ", input_runaway on " << r.runaway_steps << " steps\n";
  EXPECT_GT(r.max_abs_input, 1e3 * peak(data.input));
  EXPECT_EQ(r.resets, 0);
}

// With the monitor and the default bound of the surge preset and configuration (the input that
// would hold 10 m/s on the paper's model: 4.69, 5.9× the true peak; presets.hpp), |û| stays
// below 10× the true peak and the ΔS error within 1.5× the stable paper configuration's (the
// monitor resets every few steps: the configuration diverges again from every restart).
class DivergingWithMonitor : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(DivergingWithMonitor, SurvivesWithinTheQualityBar) {
  const SyntheticRun data = surge_run(20000, GetParam());
  AieSettings<double> s = diverging();
  s.max_abs_input = jaia_aie::surge_preset<double>().aie.max_abs_input;
  ASSERT_NEAR(s.max_abs_input, 0.66397 * 10.0 / 1.4162, 1e-12);
  const RunSummary r = run(s, data);
  const RunSummary paper = run(jaia_aie::surge_preset<double>().aie, data);
  std::cout << "[ measured ] seed " << GetParam() << ": max |u_hat| = " << r.max_abs_input
            << ", resets " << r.resets << ", dS rms " << r.output_rms << " vs paper "
            << paper.output_rms << " (ratio " << r.output_rms / paper.output_rms << ")\n";
  EXPECT_LT(r.max_abs_input, 10.0 * peak(data.input));
  EXPECT_LE(r.output_rms, 1.5 * paper.output_rms);
  EXPECT_GT(r.resets, 0);
  EXPECT_EQ(paper.resets, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, DivergingWithMonitor, ::testing::Values(7, 1, 2));

// With AieSettings's own bound (1e4, for settings built by hand without a model) only the NIS
// window catches the runaway: the run stays finite.
TEST(AieHealth, DivergingConfigurationStaysFiniteWithDefaultBound) {
  const SyntheticRun data = surge_run(20000, 7);
  const RunSummary r = run(diverging(), data);
  std::cout << "[ measured ] default max_abs_input: max |u_hat| = " << r.max_abs_input
            << ", resets " << r.resets << ", dS rms " << r.output_rms << "\n";
  EXPECT_LE(r.max_abs_input, diverging().max_abs_input);
  EXPECT_TRUE(std::isfinite(r.output_rms));
  EXPECT_GT(r.resets, 0);
}

// 10⁵ steps of the stable configurations with the default monitor: never a reset. The paper's
// surge channel on its own noise level, the estimation-quality configuration (Rd = 0.01,
// σ = 0.02) and the paper's heading channel.
TEST(AieHealth, StableConfigurationsAreNeverReset) {
  const long steps = 100000;
  EXPECT_EQ(run(jaia_aie::surge_preset<double>().aie, surge_run(steps, 31)).resets, 0);

  const auto model = IncrementModel<double>::surge_paper();
  const auto quiet = jaia_aie::testing::simulate(model, steps, jaia_aie::testing::slow_surge_input,
                                                 0.02, 0.0, 32, 500, 5);
  NoiseSettings<double> noise;
  noise.V1 = Eigen::Vector3d(1e-4, 1e-4, 0.0).asDiagonal();
  noise.V2 = 4e-4;
  jaia_aie::SurgePaperAie quality(model, noise, settings(4, 8, 0.01, 1.0));
  const auto heading = jaia_aie::heading_preset<double>();
  const auto turns = jaia_aie::testing::simulate(
      heading.model(), steps, [](long k) { return 0.3 * std::sin(0.02 * static_cast<double>(k)); },
      std::sqrt(heading.noise.V2), 0.0, 33, 500, 5);
  jaia_aie::HeadingPaperAie heading_aie(heading.model(), heading.noise, heading.aie);
  long resets = 0;
  for (long k = 0; k < steps; ++k) {
    resets +=
        quality.step(quiet.measurement[static_cast<std::size_t>(k)]).has(jaia_aie::kInputReset);
    resets +=
        heading_aie.step(turns.measurement[static_cast<std::size_t>(k)]).has(jaia_aie::kInputReset);
  }
  EXPECT_EQ(resets, 0);
}

/// A quiet run (σ = 0.02) on which each criterion is made to fire alone.
struct QuietCase {
  IncrementModel<double> model = IncrementModel<double>::surge_paper();
  NoiseSettings<double> noise;
  SyntheticRun data;
  QuietCase() {
    noise.V1 = Eigen::Vector3d(1e-4, 1e-4, 0.0).asDiagonal();
    noise.V2 = 4e-4;
    data = jaia_aie::testing::simulate(model, 3000, jaia_aie::testing::slow_surge_input, 0.02, 0.0,
                                       41, 211, 7);
  }
};

// NIS: an outlier of 1000 m at step 2050 (max_abs_input out of reach, λ = 1 so P^θ cannot grow).
// The reset step reports θ = 0, P^θ = P^θ_0 and û = 0 exactly.
TEST(AieHealth, NisCriterionResetsToInitialCoefficients) {
  QuietCase c;
  AieSettings<double> s = settings(4, 8, 0.01, 1.0);
  s.max_abs_input = 1e300;
  RuntimeAie aie(c.model, c.noise, s);
  const RuntimeAie fresh(c.model, c.noise, s);
  for (long k = 0; k <= 2050; ++k) {  // 2050 is not in a gap (gaps: k ≡ 100..106 mod 211)
    const double y = c.data.measurement[static_cast<std::size_t>(k)] + (k == 2050 ? 1000.0 : 0.0);
    const Status status = aie.step(y);
    ASSERT_EQ(status.has(jaia_aie::kInputReset), k == 2050) << "step " << k;
  }
  EXPECT_TRUE(aie.coefficients().isZero(0.0));
  EXPECT_TRUE(aie.coefficient_covariance() == fresh.coefficient_covariance());
  EXPECT_EQ(aie.input(), 0.0);
}

// |û|: max_abs_input = 0.3 below the true input (0.2–0.8): every step above it resets, the
// reported |û| never exceeds it; without the monitor only input_runaway is raised.
TEST(AieHealth, InputBoundCriterion) {
  QuietCase c;
  AieSettings<double> s = settings(4, 8, 0.01, 1.0);
  s.max_abs_input = 0.3;
  AieSettings<double> off = s;
  off.health.enabled = false;
  RuntimeAie aie(c.model, c.noise, s), unmonitored(c.model, c.noise, off);
  long resets = 0, runaways = 0;
  for (double y : c.data.measurement) {
    const Status status = aie.step(y);
    EXPECT_EQ(status.has(jaia_aie::kInputReset), status.has(jaia_aie::kInputRunaway));
    EXPECT_LE(std::fabs(aie.input()), s.max_abs_input);
    resets += status.has(jaia_aie::kInputReset);
    const Status plain = unmonitored.step(y);
    EXPECT_FALSE(plain.has(jaia_aie::kInputReset));
    runaways += plain.has(jaia_aie::kInputRunaway);
  }
  EXPECT_GT(resets, 0);
  EXPECT_GT(runaways, 0);
}

// tr P^θ: with λ = 0.98 and Rθ = I the unexcited directions of P^θ grow as 0.98^-k (without the
// monitor tr P^θ reaches 715 × tr P^θ_0 here, first above 100× at step 269); the monitor keeps
// tr P^θ ≤ covariance_growth × tr P^θ_0 after every step.
TEST(AieHealth, CovarianceGrowthCriterion) {
  QuietCase c;
  const AieSettings<double> s = settings(3, 4, 0.1, 1.0, 0.98);
  RuntimeAie aie(c.model, c.noise, s);
  const double bound = s.health.covariance_growth * aie.coefficient_covariance().trace();
  long resets = 0;
  for (double y : c.data.measurement) {
    resets += aie.step(y).has(jaia_aie::kInputReset);
    EXPECT_LE(aie.coefficient_covariance().trace(), bound);
  }
  EXPECT_GT(resets, 0);
}

// Both options against the dense reference's literal transcription (tolerance as aie_test:
// 1e-9 relative to each quantity's scale over the run), with resets at the same steps.
void compare_with_dense(const AieSettings<double>& s, const std::vector<double>& y,
                        long expected_resets_at_least) {
  QuietCase c;
  RuntimeAie aie(c.model, c.noise, s);
  jaia_aie::reference::DenseAie<double> dense(c.model, c.noise, s);
  jaia_aie::testing::RunErrorTracker output("output"), input("input"), coefficients("coefficients"),
      covariance("coefficient_covariance"), lambda("lambda");
  long resets = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const Status status = aie.step(y[k]);
    dense.step(y[k]);
    ASSERT_EQ(status.has(jaia_aie::kInputReset), dense.was_reset()) << "step " << k;
    resets += dense.was_reset();
    const long step = static_cast<long>(k);
    output.update(aie.output(), dense.output(), step);
    input.update(aie.input(), dense.input(), step);
    coefficients.update(aie.coefficients(), dense.coefficients(), step);
    covariance.update(aie.coefficient_covariance(), dense.coefficient_covariance(), step);
    lambda.update(aie.forgetting_factor(), dense.forgetting_factor(), step);
  }
  for (const auto* t : {&output, &input, &coefficients, &covariance, &lambda})
    EXPECT_TRUE(t->check(1e-9));
  EXPECT_GE(resets, expected_resets_at_least);
}

TEST(AieHealth, MonitorAgreesWithDenseReference) {
  QuietCase c;
  std::vector<double> y = c.data.measurement;
  for (long k : {700, 1500, 2600}) y[static_cast<std::size_t>(k)] += 1000.0;  // NIS resets
  compare_with_dense(settings(4, 8, 0.01, 1.0), y, 3);
  compare_with_dense(settings(3, 4, 0.1, 1.0, 0.98), c.data.measurement, 1);  // tr P^θ resets
}

TEST(AieHealth, VariableForgettingAgreesWithDenseReference) {
  QuietCase c;
  std::vector<double> y = c.data.measurement;
  for (std::size_t k = 1500; k < y.size(); ++k) y[k] += 0.3;  // innovations grow at k = 1500
  AieSettings<double> s = settings(4, 8, 0.01, 1.0);
  s.forgetting = AieForgetting::kVariable;
  s.variable_forgetting.eta = 0.1;
  s.health.enabled = false;
  compare_with_dense(s, y, 0);
}

// η = 0 (and any step with g ≤ 0) forgets at the constant rate with the same operations.
TEST(AieHealth, VariableForgettingWithZeroRateIsConstantForgetting) {
  QuietCase c;
  AieSettings<double> constant = settings(3, 4, 0.1, 1e-2, 0.995);
  AieSettings<double> variable = constant;
  variable.forgetting = AieForgetting::kVariable;
  variable.variable_forgetting.eta = 0.0;
  RuntimeAie a(c.model, c.noise, constant), b(c.model, c.noise, variable);
  for (double y : c.data.measurement) {
    ASSERT_EQ(a.step(y).bits, b.step(y).bits);
    ASSERT_EQ(a.output(), b.output());
    ASSERT_TRUE(a.coefficient_covariance() == b.coefficient_covariance());
  }
}

// Every new setting is checked, with a text naming it; the defaults are valid.
TEST(AieHealth, SettingsValidation) {
  const auto model = IncrementModel<double>::surge_paper();
  const NoiseSettings<double> noise;
  const auto refused = [&](void (*edit)(AieSettings<double>&), const char* text) {
    AieSettings<double> s;
    edit(s);
    const jaia_aie::Validation v = RuntimeAie::validate(model, noise, s);
    EXPECT_FALSE(v.ok()) << text;
    if (!v.ok()) {
      EXPECT_NE(std::string(v.error).find(text), std::string::npos) << v.error;
    }
  };
  EXPECT_TRUE(RuntimeAie::validate(model, noise, AieSettings<double>()).ok());
  refused([](AieSettings<double>& s) { s.health.window = 0; }, "'health.window'");
  refused([](AieSettings<double>& s) { s.health.window = 65; }, "'health.window'");
  refused([](AieSettings<double>& s) { s.health.nis_threshold = 0.0; }, "'health.nis_threshold'");
  refused([](AieSettings<double>& s) { s.health.nis_threshold = HUGE_VAL; },
          "'health.nis_threshold'");
  refused([](AieSettings<double>& s) { s.health.covariance_growth = 1.0; },
          "'health.covariance_growth'");
  refused([](AieSettings<double>& s) { s.variable_forgetting.eta = -1.0; },
          "'variable_forgetting.eta'");
  refused([](AieSettings<double>& s) { s.variable_forgetting.short_window = 50; },
          "'variable_forgetting' windows");
  refused([](AieSettings<double>& s) { s.variable_forgetting.long_window = 65; },
          "'variable_forgetting' windows");
  refused([](AieSettings<double>& s) { s.variable_forgetting.min_lambda = 0.0; },
          "'variable_forgetting.min_lambda'");
  refused([](AieSettings<double>& s) { s.forgetting = static_cast<AieForgetting>(7); },
          "'forgetting'");
}

}  // namespace
