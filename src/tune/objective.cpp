#include "tune/objective.hpp"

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
  if (lead <= 1)
    return run(aie, series, [](ChannelAie& f, std::size_t, double y) { return f.step(y); });
  using Matrix3 = IncrementModel<double>::Matrix3;
  using Vector3 = IncrementModel<double>::Vector3;
  const Matrix3& A = model.A();
  const Vector3& B = model.B();
  const Matrix3& V1 = channel.noise.V1;
  // Pending predictions, indexed by target step modulo the lead.
  std::vector<double> mean(static_cast<std::size_t>(lead), 0.0);
  std::vector<double> variance(static_cast<std::size_t>(lead), 0.0);
  LogLikelihood likelihood;
  Score score;
  for (std::size_t k = 0; k < series.measured.size(); ++k) {
    const double y = series.measured[k];
    const Status status = aie.step(y);
    if (filter_diverged(status)) {
      score.diverged = true;
      break;
    }
    const std::size_t slot = k % static_cast<std::size_t>(lead);
    if (k >= static_cast<std::size_t>(lead) && std::isfinite(y))
      likelihood.add(y - mean[slot], variance[slot]);
    Vector3 x = aie.forecast();
    Matrix3 P = A * aie.covariance() * A.transpose() + V1;
    for (int j = 1; j < lead; ++j) {
      x = A * x + B * aie.input();
      P = A * P * A.transpose() + V1;
    }
    mean[slot] = model.C() * x;
    variance[slot] = (model.C() * P * model.C().transpose())(0, 0) + channel.noise.V2;
  }
  score.log_likelihood = likelihood.value();
  score.terms = likelihood.count();
  if (!std::isfinite(score.log_likelihood)) score.diverged = true;
  return score;
}

}  // namespace jaia_aie::tune
