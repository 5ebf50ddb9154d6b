// The objective against an independent computation: the Gaussian log-likelihood of the whole
// measurement vector, log N(y; μ, Σ), with μ and Σ built densely from the state-space model
// (no filter involved). For a linear Gaussian model the Kalman filter's innovations factorise
// exactly that density (the prediction-error decomposition), so the two must agree to round-off.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/presets.hpp"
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

TEST(Objective, KnownInputKfMatchesTheDenseGaussianLikelihood) {
  ChannelConfig channel;
  const ChannelPreset<double> preset = surge_preset<double>();
  channel.model = {preset.a, preset.b, preset.gain, std::nullopt, std::nullopt};
  channel.noise = preset.noise;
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
  const ChannelPreset<double> preset = heading_preset<double>();
  ChannelConfig channel;
  channel.channel = Channel::kHeading;
  channel.model = {preset.a, preset.b, preset.gain, std::nullopt, std::nullopt};
  channel.noise = preset.noise;
  channel.augkf = preset.augkf;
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

TEST(Objective, LeadOneIsTheInnovationScore) {
  const ChannelPreset<double> preset = surge_preset<double>();
  ChannelConfig channel;
  channel.model = {preset.a, preset.b, preset.gain, std::nullopt, std::nullopt};
  channel.noise = preset.noise;
  channel.aie = preset.aie;
  const test::SyntheticChannel data =
      test::synthetic_channel(channel.make_model(0.546), channel.noise, 1e-3, 1.0, 400, 5);
  ChannelSeries series;
  series.measured = data.y;
  const Score one = score_channel(channel, 0.546, kAie, series);
  const Score lead = score_aie_lead(channel, 0.546, series, 1);
  EXPECT_EQ(one.log_likelihood, lead.log_likelihood);
  const Score two = score_aie_lead(channel, 0.546, series, 2);
  EXPECT_EQ(two.terms, 398);
  EXPECT_TRUE(std::isfinite(two.log_likelihood));
}

}  // namespace
}  // namespace jaia_aie::tune
