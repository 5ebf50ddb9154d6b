#include "identify/report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/json_text.hpp"

namespace jaia_aie::identify {

namespace {

using json = nlohmann::json;

json optional_number(const std::optional<double>& value) {
  return value ? number_or_null(*value) : json(nullptr);
}

json interval(const std::optional<std::pair<double, double>>& ci) {
  return ci ? json::array({ci->first, ci->second}) : json(nullptr);
}

json parameter_json(const ParameterEstimate& p) {
  return {{"value", p.value},
          {"fitted", p.fitted},
          {"unit", p.unit},
          {"meaning", p.meaning},
          {"stddev", optional_number(p.stddev)},
          {"ci95", interval(p.ci95)}};
}

std::string format(double value, int precision = 6) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  std::ostringstream out;
  out << std::setprecision(precision) << value;
  return out.str();
}

std::string squared(const std::string& unit) {
  return unit.find('/') == std::string::npos ? unit + "^2" : "(" + unit + ")^2";
}

}  // namespace

json to_json(const FitReport& r) {
  json out;
  out["mode"] = r.mode;
  out["channel"] = channel_name(r.channel);
  out["data"] = r.source;
  out["quantity"] = r.quantity;
  out["quantity_unit"] = r.quantity_unit;
  if (r.input_level) out["input"] = *r.input_level;
  out["model"] = {{"a", r.a.value},
                  {"b", r.b.value},
                  {"gain", r.gain},
                  {"nominal_input", optional_number(r.nominal_input)}};
  out["units"] = {{"a", r.a.unit}, {"b", r.b.unit}};
  out["stddev"] = {{"a", optional_number(r.a.stddev)}, {"b", optional_number(r.b.stddev)}};
  out["ci95"] = {{"a", interval(r.a.ci95)}, {"b", interval(r.b.ci95)}};
  json parameters = json::object();
  for (const auto& p : r.parameters) parameters[p.name] = parameter_json(p);
  out["parameters"] = parameters;
  if (r.physical) {
    out["physical"] = {{r.physical->inertia_name, parameter_json(r.physical->inertia)},
                       {r.physical->drag_name, parameter_json(r.physical->drag)}};
  }
  out["rank_deficient"] = r.rank_deficient;
  if (r.rank_deficient) out["rank_deficiency_reason"] = r.rank_deficiency_reason;
  out["condition_number"] = number_or_null(r.condition_number);
  if (!r.rank_deficient && r.covariance.size() > 0) {
    json matrix = json::array();
    for (Eigen::Index i = 0; i < r.covariance.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index j = 0; j < r.covariance.cols(); ++j) row.push_back(r.covariance(i, j));
      matrix.push_back(row);
    }
    out["covariance"] = {{"parameters", r.covariance_names}, {"matrix", matrix}};
  } else {
    out["covariance"] = nullptr;
  }
  out["n"] = r.n;
  out["p"] = r.p;
  out["ssr"] = r.ssr;
  out["mse"] = r.mse;
  out["aic"] = number_or_null(r.aic);
  out["bic"] = number_or_null(r.bic);
  out["fit_percent"] = number_or_null(r.fit_percent);
  out["sigma"] = {{"value", r.sigma_given ? json(*r.sigma_given) : number_or_null(r.sigma_hat)},
                  {"estimated", !r.sigma_given.has_value()}};
  out["interval"] = {{"method", r.interval_method},
                     {"quantile", number_or_null(r.quantile)},
                     {"degrees_of_freedom", r.n - r.p}};
  if (r.whiteness.available) {
    out["whiteness"] = {{"test", "ljung-box"},
                        {"lags", r.whiteness.lags},
                        {"q", r.whiteness.q},
                        {"p_value", r.whiteness.p_value},
                        {"fraction_outside_95", r.whiteness.fraction_outside},
                        {"white", r.whiteness.white}};
  } else {
    out["whiteness"] = {{"test", "ljung-box"}, {"lags", 0},
                        {"q", nullptr},        {"p_value", nullptr},
                        {"white", nullptr},    {"note", "fewer than 10 residuals"}};
  }
  out["loss"] = {{"function", r.loss},
                 {"scale", r.loss == "none" ? json(nullptr) : json(r.loss_scale)}};
  out["a_at_bound"] = r.a_at_bound;
  out["solver"] = {
      {"usable", r.solution_usable}, {"termination", r.termination}, {"iterations", r.iterations}};
  if (r.validation_fit_percent) {
    out["validation"] = {{"data", r.validation_source},
                         {"fit_percent", number_or_null(*r.validation_fit_percent)}};
  }
  out["notes"] = r.notes;
  out["warnings"] = r.warnings;
  return out;
}

json model_fragment(const FitReport& r) {
  json model;
  if (r.physical) {
    model[r.physical->inertia_name] = r.physical->inertia.value;
    model[r.physical->drag_name] = r.physical->drag.value;
  } else {
    model["a"] = r.a.value;
    model["b"] = r.b.value;
  }
  model["gain"] = r.gain;
  json channel = {{"model", model}};
  if (r.nominal_input) channel["kf"] = {{"nominal_input", *r.nominal_input}};
  // A log fit's input is (command + offset): what kf.input = "command" needs.
  const ParameterEstimate* offset = r.mode == "log" ? r.find("offset") : nullptr;
  if (offset) channel["kf"]["command_offset"] = offset->value;
  return {{channel_name(r.channel), channel}};
}

void print_table(std::ostream& out, const FitReport& r) {
  out << "identify " << r.mode << ": " << channel_name(r.channel) << " model from " << r.source
      << " (" << r.quantity << ", " << r.n << " samples";
  if (r.input_level) out << ", input " << format(*r.input_level);
  out << ")\n\n";
  const bool show_intervals = !r.rank_deficient;
  auto row = [&](const ParameterEstimate& p) {
    out << "  " << std::left << std::setw(8) << p.name << std::right << std::setw(14)
        << format(p.value);
    if (!p.fitted) {
      out << std::setw(14) << "(fixed)" << std::setw(30) << "";
    } else if (show_intervals && p.stddev && p.ci95) {
      out << std::setw(14) << format(*p.stddev, 3) << "   [" << std::setw(12)
          << format(p.ci95->first) << ", " << std::setw(12) << format(p.ci95->second) << "]";
    } else {
      out << std::setw(14) << "n/a" << std::setw(30) << "n/a";
    }
    out << "  " << p.unit << "\n";
  };
  out << "  " << std::left << std::setw(8) << "param" << std::right << std::setw(14) << "estimate"
      << std::setw(14) << "stddev"
      << "   95 % interval\n";
  for (const auto& p : r.parameters) row(p);
  if (r.b.value != (r.find("b") ? r.find("b")->value : r.b.value)) row(r.b);
  if (r.physical) {
    out << "  physical (a = " << r.physical->drag_name << "/" << r.physical->inertia_name
        << ", b = 1/" << r.physical->inertia_name << "):\n";
    row(r.physical->inertia);
    row(r.physical->drag);
  }
  out << "\n";
  if (r.rank_deficient) {
    out << "  RANK DEFICIENT: " << r.rank_deficiency_reason
        << "\n  (no standard deviations or intervals reported)\n";
  } else {
    out << "  intervals: " << (r.interval_method == "normal" ? "normal" : "Student-t")
        << " quantile " << format(r.quantile, 5) << " (N - p = " << r.n - r.p << "), "
        << (r.sigma_given
                ? "sigma given = " + format(*r.sigma_given)
                : "covariance scaled by the residual variance, sigma_hat = " + format(r.sigma_hat))
        << "\n";
  }
  out << "  condition number (column-normalised Jacobian): " << format(r.condition_number, 4)
      << "\n";
  out << "  fit " << format(r.fit_percent, 5) << " %   MSE " << format(r.mse) << " "
      << squared(r.quantity_unit) << "   AIC " << format(r.aic, 6) << "   BIC " << format(r.bic, 6)
      << "   (N = " << r.n << ", p = " << r.p << ")\n";
  if (r.whiteness.available) {
    out << "  residual whiteness (Ljung-Box, " << r.whiteness.lags
        << " lags): Q = " << format(r.whiteness.q, 5) << ", p = " << format(r.whiteness.p_value, 3)
        << ", " << format(100.0 * r.whiteness.fraction_outside, 3)
        << " % of autocorrelations outside "
        << "+-1.96/sqrt(N): " << (r.whiteness.white ? "white" : "NOT white (model misfit?)")
        << "\n";
  } else {
    out << "  residual whiteness: not tested (fewer than 10 residuals)\n";
  }
  if (r.loss != "none")
    out << "  robust loss: " << r.loss << ", scale " << format(r.loss_scale) << "\n";
  if (r.validation_fit_percent) {
    out << "  validation on " << r.validation_source << ": fit "
        << format(*r.validation_fit_percent, 5) << " %\n";
  }
  for (const auto& note : r.notes) out << "  note: " << note << "\n";
  out << "  model: a = " << format(r.a.value, 8) << " " << r.a.unit
      << ", b = " << format(r.b.value, 8) << " " << r.b.unit << ", gain = " << format(r.gain, 8);
  if (r.nominal_input) out << ", nominal input = " << format(*r.nominal_input, 8);
  out << "\n";
}

}  // namespace jaia_aie::identify
