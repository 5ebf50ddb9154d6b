#include "replay/evaluation.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <utility>

#include "common/json_text.hpp"
#include "jaia_aie/nan.hpp"

namespace jaia_aie {

namespace {

using grid::kNaN;

/// The error metrics: JSON key, table label, accumulators (one list for both outputs).
struct Metric {
  const char* key;
  const char* label;
  std::array<RmsAccumulator, kEstimatorCount> TruthEvaluation::*member;
};
const Metric kMetrics[] = {{"dS_m", "dS [m]", &TruthEvaluation::dS_m},
                           {"dtheta_rad", "dtheta [rad]", &TruthEvaluation::dtheta_rad},
                           {"heading_deg", "heading [deg]", &TruthEvaluation::heading_deg},
                           {"position_m", "position [m]", &TruthEvaluation::position_m}};

}  // namespace

double RmsAccumulator::rms() const {
  return count_ == 0 ? kNaN : std::sqrt(sum_squares_ / static_cast<double>(count_));
}

void CorrelationAccumulator::add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    ++skipped_;
    return;
  }
  ++count_;
  const double n = static_cast<double>(count_);
  const double dx = x - mean_x_;
  mean_x_ += dx / n;
  const double dy = y - mean_y_;
  mean_y_ += dy / n;
  m2_x_ += dx * (x - mean_x_);
  m2_y_ += dy * (y - mean_y_);
  co_moment_ += dx * (y - mean_y_);
}

double CorrelationAccumulator::pearson() const {
  if (count_ < 2 || !(m2_x_ > 0.0) || !(m2_y_ > 0.0)) return kNaN;
  return co_moment_ / std::sqrt(m2_x_ * m2_y_);
}

void CommandCorrelation::add(double estimate, double command) {
  if (!std::isfinite(estimate) || !std::isfinite(command)) {
    previous_estimate_ = previous_command_ = kNaN;  // the lags pair adjacent steps only
    return;
  }
  pairs_.add(estimate, command);
  if (std::isfinite(previous_estimate_)) {
    estimate_lag_.add(estimate, previous_estimate_);
    command_lag_.add(command, previous_command_);
  }
  previous_estimate_ = estimate;
  previous_command_ = command;
}

double CommandCorrelation::lower_quantile() const {
  const double product = estimate_lag1() * command_lag1();
  if (!std::isfinite(product)) return kNaN;
  const double effective =
      static_cast<double>(count()) * std::min(1.0, (1.0 - product) / (1.0 + product));
  constexpr double kNormal999 = 3.090;  // the standard normal's 99.9 % quantile
  return effective > 4.0 ? -std::tanh(kNormal999 / std::sqrt(effective - 3.0)) : kNaN;
}

nlohmann::json TruthEvaluation::to_json() const {
  using nlohmann::json;
  json rmse, used, skipped;
  for (const Metric& metric : kMetrics) {
    const char* name = metric.key;
    const auto* accumulators = &(this->*metric.member);
    json r = json::object(), u = json::object(), s = json::object();
    for (int e = 0; e < kEstimatorCount; ++e) {
      r[estimator_name(e)] = number_or_null((*accumulators)[e].rms());
      u[estimator_name(e)] = (*accumulators)[e].count();
      s[estimator_name(e)] = (*accumulators)[e].skipped();
    }
    rmse[name] = r;
    used[name] = u;
    skipped[name] = s;
  }
  const char* const aie = estimator_name(kAie);
  const char* const augkf = estimator_name(kAugkf);
  json correlation = {{"surge",
                       {{aie, number_or_null(surge_aie.pearson())},
                        {augkf, number_or_null(surge_augkf.pearson())}}},
                      {"heading",
                       {{aie, number_or_null(heading_aie.pearson())},
                        {augkf, number_or_null(heading_augkf.pearson())}}}};
  json correlation_used = {
      {"surge", {{aie, surge_aie.count()}, {augkf, surge_augkf.count()}}},
      {"heading", {{aie, heading_aie.count()}, {augkf, heading_augkf.count()}}}};
  return {{"rmse", rmse},
          {"input_correlation", correlation},
          {"steps", steps},
          {"surge_measurement", surge_measurement_name(surge_measurement)},
          {"used", used},
          {"skipped", skipped},
          {"input_correlation_used", correlation_used}};
}

std::string TruthEvaluation::table() const {
  std::string out;
  char line[256];
  auto cell = [](double v) {
    char buffer[32];
    if (std::isfinite(v))
      std::snprintf(buffer, sizeof buffer, "%12.6g", v);
    else
      std::snprintf(buffer, sizeof buffer, "%12s", "-");
    return std::string(buffer);
  };
  std::snprintf(
      line, sizeof line,
      "increment filters (the paper's reconstruction); surge measurement: %s, %lld grid steps\n",
      surge_measurement_name(surge_measurement), static_cast<long long>(steps));
  out += line;
  std::snprintf(line, sizeof line, "%-16s%12s%12s%12s%12s   %s\n", "RMS error", "meas", "aie", "kf",
                "augkf", "steps used/skipped (meas, aie)");
  out += line;
  for (const Metric& metric : kMetrics) {
    const char* name = metric.label;
    const auto* a = &(this->*metric.member);
    out += std::string(name) + std::string(16 - std::string(name).size(), ' ');
    for (int e = 0; e < kEstimatorCount; ++e) out += cell((*a)[e].rms());
    std::snprintf(line, sizeof line, "   %lld/%lld, %lld/%lld\n",
                  static_cast<long long>((*a)[kMeasured].count()),
                  static_cast<long long>((*a)[kMeasured].skipped()),
                  static_cast<long long>((*a)[kAie].count()),
                  static_cast<long long>((*a)[kAie].skipped()));
    out += line;
  }
  std::snprintf(line, sizeof line, "%-28s%12s%12s\n", "input correlation (Pearson)", "aie",
                "augkf");
  out += line;
  out += "surge vs thrust             " + cell(surge_aie.pearson()) + cell(surge_augkf.pearson()) +
         "\n";
  out += "heading vs yaw torque       " + cell(heading_aie.pearson()) +
         cell(heading_augkf.pearson()) + "\n";
  return out;
}

}  // namespace jaia_aie
