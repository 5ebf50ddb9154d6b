#include "tune/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/filter_names.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/status.hpp"
#include "replay/channel_aie.hpp"

namespace jaia_aie::tune {

namespace {

/// Faults after which a filter's predictions mean nothing: the pass is scored −∞.
bool filter_diverged(const Status& status) {
  return status.has(kNonFiniteState) || status.has(kCovarianceNotPositiveDefinite) ||
         status.has(kNonFiniteCoefficients) || status.has(kInputRunaway) ||
         status.has(kNonFiniteInput);
}

template <class StepFunction, class FilterType>
Score run(FilterType& filter, const ChannelSeries& series, StepFunction&& step) {
  LogLikelihood likelihood;
  Score score;
  for (std::size_t k = 0; k < series.measured.size(); ++k) {
    const double y = series.measured[k];
    const Status status = step(filter, k, y);
    if (filter_diverged(status)) {
      score.diverged = true;
      break;
    }
    if (std::isfinite(y)) likelihood.add(filter.innovation(), filter.innovation_variance());
  }
  score.log_likelihood = likelihood.value();
  score.terms = likelihood.count();
  if (!std::isfinite(score.log_likelihood)) score.diverged = true;
  return score;
}

}  // namespace

void LogLikelihood::add(double innovation, double variance) {
  sum_ += -0.5 * (std::log(2.0 * kPi<double> * variance) + innovation * innovation / variance);
  ++count_;
}

Score score_channel(const ChannelConfig& channel, double step_s, Estimator filter,
                    const ChannelSeries& series) {
  const IncrementModel<double> model = channel.make_model(step_s);
  switch (filter) {
    case kAie: {
      ChannelAie aie(model, channel.noise, channel.aie);
      return run(aie, series, [](ChannelAie& f, std::size_t, double y) { return f.step(y); });
    }
    case kKf: {
      KalmanFilter<double> kf(model, channel.noise);
      const double nominal = channel.kf.nominal_input;
      return run(kf, series, [&series, nominal](KalmanFilter<double>& f, std::size_t k, double y) {
        return f.step(y, series.known_input.empty() ? nominal : series.known_input[k]);
      });
    }
    case kAugkf: {
      AugmentedKalmanFilter<double> augkf(model, channel.noise, channel.augkf);
      return run(augkf, series,
                 [](AugmentedKalmanFilter<double>& f, std::size_t, double y) { return f.step(y); });
    }
    case kMeasured:
    case kEstimatorCount:
      break;
  }
  throw std::invalid_argument("score_channel: expected a filter (aie, kf or augkf)");
}

Score score_aie_lead(const ChannelConfig& channel, double step_s, const ChannelSeries& series,
                     int lead) {
  const IncrementModel<double> model = channel.make_model(step_s);
  ChannelAie aie(model, channel.noise, channel.aie);
  const auto step = [](ChannelAie& f, std::size_t, double y) { return f.step(y); };
  if (lead <= 1) return run(aie, series, step);
  using Matrix3 = IncrementModel<double>::Matrix3;
  using RowVector3 = IncrementModel<double>::RowVector3;
  const Matrix3& A = model.A();
  const Matrix3& V1 = channel.noise.V1;
  const auto leads = static_cast<std::size_t>(lead);
  // With û_k held, the prediction of lead h from x_{k+1|k} and P_{k+1|k} is
  //   C x_{k+h|k} = C A^{h−1} x_{k+1|k} + Σ_{j<h−1} C A^j B û_k,
  //   C P_{k+h|k} Cᵀ + V2 = C A^{h−1} P_{k+1|k} (C A^{h−1})ᵀ + Σ_{j<h−1} C A^j V1 (C A^j)ᵀ + V2:
  // per lead, a row and two numbers that do not change from step to step.
  std::vector<RowVector3> row(leads + 1);
  std::vector<double> drive(leads + 1, 0.0), noise(leads + 1, 0.0);
  RowVector3 c = model.C();
  double d = 0.0, q = channel.noise.V2;
  for (std::size_t h = 2; h <= leads; ++h) {
    d += c * model.B();
    q += c * V1 * c.transpose();
    c = c * A;
    row[h] = c;
    drive[h] = d;
    noise[h] = q;
  }
  // Pending predictions of step t made h = 2 … lead steps before it, at (h − 2)·lead + t % lead:
  // a slot is read at step t before the prediction made at t is written over it.
  std::vector<double> mean((leads - 1) * leads, 0.0);
  std::vector<double> variance((leads - 1) * leads, 0.0);
  LogLikelihood likelihood;
  Score score;
  for (std::size_t k = 0; k < series.measured.size(); ++k) {
    const double y = series.measured[k];
    const Status status = step(aie, k, y);
    if (filter_diverged(status)) {
      score.diverged = true;
      break;
    }
    if (std::isfinite(y)) {
      likelihood.add(aie.innovation(), aie.innovation_variance());  // h = 1, as run() scores it
      for (std::size_t h = 2; h <= std::min(leads, k); ++h) {
        const std::size_t slot = (h - 2) * leads + k % leads;
        likelihood.add(y - mean[slot], variance[slot]);
      }
    }
    const auto x = aie.forecast();
    const Matrix3 P = A * aie.covariance() * A.transpose() + V1;
    const double u = aie.input();
    for (std::size_t h = 2; h <= leads; ++h) {
      const std::size_t slot = (h - 2) * leads + (k + h) % leads;
      mean[slot] = row[h] * x + drive[h] * u;
      variance[slot] = row[h] * P * row[h].transpose() + noise[h];
    }
  }
  score.log_likelihood = likelihood.value();
  score.terms = likelihood.count();
  if (!std::isfinite(score.log_likelihood)) score.diverged = true;
  return score;
}

}  // namespace jaia_aie::tune
