// The objective against an independent computation: the Gaussian log-likelihood of the whole
// measurement vector, log N(y; μ, Σ), with μ and Σ built densely from the state-space model
// (no filter involved). For a linear Gaussian model the Kalman filter's innovations factorise
// exactly that density (the prediction-error decomposition), so the two must agree to round-off.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <vector>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/presets.hpp"
#include "replay/channel_aie.hpp"
#include "synthetic_channel.hpp"
#include "tune/objective.hpp"

namespace jaia_aie::tune {
namespace {

/// log N(y; μ, Σ) of y_k = C x_k + v_k, x_{k+1} = A x_k + B u_k + w_k, x_0 ~ N(x0, P0).
double dense_log_likelihood(const IncrementModel<double>& model, const NoiseSettings<double>& noise,
                            const std::vector<double>& u, const std::vector<double>& y) {
  const auto n = static_cast<Eigen::Index>(y.size());
  std::vector<Eigen::Vector3d> mean(y.size());
  std::vector<Eigen::Matrix3d> P(y.size());
  mean[0] = noise.x0;
  P[0] = noise.P0;
  for (std::size_t k = 1; k < y.size(); ++k) {
    mean[k] = model.A() * mean[k - 1] + model.B() * u[k - 1];
    P[k] = model.A() * P[k - 1] * model.A().transpose() + noise.V1;
  }
  Eigen::MatrixXd sigma(n, n);
  Eigen::VectorXd residual(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    residual(k) = y[ku] - (model.C() * mean[ku])(0, 0);
    // Cov(x_l, x_k) = A^{l-k} P_k for l >= k.
    Eigen::Matrix3d cross = P[ku];
    for (Eigen::Index l = k; l < n; ++l) {
      const double c = (model.C() * cross * model.C().transpose())(0, 0);
      sigma(l, k) = sigma(k, l) = c + (l == k ? noise.V2 : 0.0);
      cross = model.A() * cross;
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const double quadratic = residual.dot(llt.solve(residual));
  return -0.5 * (static_cast<double>(n) * std::log(2.0 * kPi<double>) + log_det + quadratic);
}

/// A channel with a preset's model, noise and filter settings (step 0.546 s in every test).
ChannelConfig preset_channel(const ChannelPreset<double>& preset) {
  ChannelConfig channel;
  channel.model = {preset.a, preset.b, preset.gain, std::nullopt, std::nullopt};
  channel.noise = preset.noise;
  channel.aie = preset.aie;
  channel.augkf = preset.augkf;
  return channel;
}

TEST(Objective, KnownInputKfMatchesTheDenseGaussianLikelihood) {
  ChannelConfig channel = preset_channel(surge_preset<double>());
  channel.noise.V2 = 0.3;
  const IncrementModel<double> model = channel.make_model(0.546);
  const test::SyntheticChannel data =
      test::synthetic_channel(model, channel.noise, 1e-3, 1.0, 300, 7);
  ChannelSeries series;
  series.measured = data.y;
  series.known_input = data.input;
  const Score score = score_channel(channel, 0.546, kKf, series);
  ASSERT_FALSE(score.diverged);
  EXPECT_EQ(score.terms, 300);
  const double reference = dense_log_likelihood(model, channel.noise, data.input, data.y);
  // 300 terms of order 1 each, Cholesky of a 300×300 matrix with condition ~1e4: agreement to
  // 1e-8 relative is far above round-off and far below any modelling difference.
  EXPECT_NEAR(score.log_likelihood, reference, 1e-8 * std::fabs(reference));
}

TEST(Objective, AugmentedKfTermsAreTheGaussianDensityOfItsInnovations) {
  // Independent of LogLikelihood: the density evaluated as exp(...) / sqrt(2πS), then logged.
  ChannelConfig channel = preset_channel(heading_preset<double>());
  channel.channel = Channel::kHeading;
  const IncrementModel<double> model = channel.make_model(0.546);
  const test::SyntheticChannel data =
      test::synthetic_channel(model, channel.noise, channel.augkf.q_u, 0.0, 500, 3);
  ChannelSeries series;
  series.measured = data.y;
  series.measured[10] = std::nan("");  // a step without a measurement contributes nothing
  AugmentedKalmanFilter<double> filter(model, channel.noise, channel.augkf);
  long double reference = 0.0L;
  for (double y : series.measured) {
    filter.step(y);
    if (!std::isfinite(y)) continue;
    const long double z = static_cast<long double>(filter.innovation()),
                      S = static_cast<long double>(filter.innovation_variance());
    reference += std::log(std::exp(-z * z / (2.0L * S)) / std::sqrt(2.0L * kPi<long double> * S));
  }
  const Score score = score_channel(channel, 0.546, kAugkf, series);
  EXPECT_EQ(score.terms, 499);
  EXPECT_NEAR(score.log_likelihood, static_cast<double>(reference),
              1e-10 * std::fabs(static_cast<double>(reference)));
}

/// The lead score from its definition: the AIE run step by step, and every prediction
/// C x_{t|k} (t = k + h, û_k held) and its variance built from powers of A in long double,
/// x_{k+h|k} = A^{h−1} x_{k+1|k} + Σ_{j<h−1} A^j B û_k and
/// P_{k+h|k} = A^{h−1} P_{k+1|k} A^{h−1}ᵀ + Σ_{j<h−1} A^j V1 A^jᵀ, P_{k+1|k} = A P_{k|k} Aᵀ + V1.
long double lead_reference(const ChannelConfig& channel, double step_s,
                           const std::vector<double>& y, int lead) {
  using Matrix = Eigen::Matrix<long double, 3, 3>;
  using Vector = Eigen::Matrix<long double, 3, 1>;
  const IncrementModel<double> model = channel.make_model(step_s);
  const Matrix A = model.A().cast<long double>(), V1 = channel.noise.V1.cast<long double>();
  const Vector B = model.B().cast<long double>();
  const Eigen::Matrix<long double, 1, 3> C = model.C().cast<long double>();
  const auto V2 = static_cast<long double>(channel.noise.V2);
  const auto log_density = [](long double z, long double S) {
    return -0.5L * (std::log(2.0L * kPi<long double> * S) + z * z / S);
  };
  ChannelAie aie(model, channel.noise, channel.aie);
  std::vector<Vector> forecast(y.size());
  std::vector<Matrix> forecast_covariance(y.size());
  std::vector<long double> input(y.size());
  long double sum = 0.0L;
  for (std::size_t k = 0; k < y.size(); ++k) {
    aie.step(y[k]);
    if (std::isfinite(y[k]))
      sum += log_density(static_cast<long double>(aie.innovation()),
                         static_cast<long double>(aie.innovation_variance()));
    forecast[k] = aie.forecast().cast<long double>();
    forecast_covariance[k] = A * aie.covariance().cast<long double>() * A.transpose() + V1;
    input[k] = static_cast<long double>(aie.input());
    for (int h = 2; h <= lead && static_cast<std::size_t>(h) <= k; ++h) {
      const std::size_t made = k - static_cast<std::size_t>(h);
      Matrix power = Matrix::Identity(), noise = Matrix::Zero();
      Vector drive = Vector::Zero();
      for (int j = 0; j < h - 1; ++j) {
        drive += power * B * input[made];
        noise += power * V1 * power.transpose();
        power = A * power;
      }
      const Vector x = power * forecast[made] + drive;
      const long double S = (C * (power * forecast_covariance[made] * power.transpose() + noise) *
                             C.transpose())(0, 0) +
                            V2;
      if (std::isfinite(y[k]))
        sum += log_density(static_cast<long double>(y[k]) - (C * x)(0, 0), S);
    }
  }
  return sum;
}

/// The measurements of 400 steps of `channel`'s own model, input starting at `input0` and
/// walking with q_u = 1e-3 (the leads' tests).
ChannelSeries lead_series(const ChannelConfig& channel, double input0, std::uint64_t seed) {
  ChannelSeries series;
  series.measured =
      test::synthetic_channel(channel.make_model(0.546), channel.noise, 1e-3, input0, 400, seed).y;
  return series;
}

TEST(Objective, LeadOneIsTheInnovationScore) {
  const ChannelConfig channel = preset_channel(surge_preset<double>());
  const ChannelSeries series = lead_series(channel, 1.0, 5);
  const Score one = score_channel(channel, 0.546, kAie, series);
  const Score lead = score_aie_lead(channel, 0.546, series, 1);
  EXPECT_EQ(one.log_likelihood, lead.log_likelihood);
  EXPECT_EQ(lead.terms, 400);
}

TEST(Objective, LeadScoresThePredictionsOneToLeadStepsAhead) {
  const ChannelConfig channel = preset_channel(heading_preset<double>());
  ChannelSeries series = lead_series(channel, 0.5, 7);
  series.measured[50] = std::nan("");  // no measurement: its terms are missing, not zero
  for (int lead : {2, 3, 5}) {
    SCOPED_TRACE(lead);
    const Score score = score_aie_lead(channel, 0.546, series, lead);
    // 399 measurements scored one step ahead, and for each h ≥ 2 those of steps h … 399.
    std::int64_t terms = 399;
    for (int h = 2; h <= lead; ++h) terms += 400 - h - 1;
    EXPECT_EQ(score.terms, terms);
    const long double reference = lead_reference(channel, 0.546, series.measured, lead);
    // Two summations of the same ~10³ terms, each a few units: round-off of ~1e-13 relative.
    EXPECT_NEAR(score.log_likelihood, static_cast<double>(reference),
                1e-10 * std::fabs(static_cast<double>(reference)));
  }
}

}  // namespace
}  // namespace jaia_aie::tune
