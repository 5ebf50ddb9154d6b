// The model's a, b and gain (and m, d or I, c) from a solved fit, with their uncertainty.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/number_format.hpp"
#include "identify/fit_engine.hpp"

namespace jaia_aie::identify {

void warn_if_gain_negative(FitReport& report) {
  if (!(report.b.value < 0.0)) return;
  const bool surge = report.channel == Channel::kSurge;
  std::string message = "b = " + three_digits(report.b.value) + " < 0";
  if (report.b.ci95) {
    message +=
        " (95 % interval [" + three_digits(report.b.ci95->first) + ", " +
        three_digits(report.b.ci95->second) + "]" +
        (report.b.ci95->second >= 0.0 ? ", which contains 0: the sign is hardly determined" : "") +
        ")";
  }
  if (report.mode == "log") {
    message += surge ? ": in this log more throttle_pct goes with less surge. A forward command "
                       "must be positive (docs/formats.md); if it is, the throttle does not "
                       "drive the surge here (a spin on two thrusters, whose mean command is "
                       "not the thrust, say)"
                     : ": in this log a positive rudder_pct turns the heading down. A positive "
                       "rudder must turn clockwise, the heading rising (docs/formats.md; "
                       "commands.skid_steer.rudder_reversed flips a thruster pair's)";
    message += ". With this model the input estimates take the command's opposite sign";
  } else {
    message += ": the response runs against the input level " +
               three_digits(report.input_level.value_or(1.0)) +
               ". Give the input's sign with --input" +
               (surge ? " (astern is a negative throttle)"
                      : " (a turn to port, the heading falling, is a negative rudder)");
  }
  report.warnings.push_back(message);
}

void set_model_estimates(FitReport& report, const std::string& b_name, double b_factor,
                         const FitOptions& options, const std::string& b_unit) {
  const ParameterEstimate* a = report.find("a");
  const ParameterEstimate* beta = report.find(b_name);
  report.a = *a;
  report.b = *beta;
  report.b.name = "b";
  report.b.unit = b_unit;
  report.b.value = b_factor * beta->value;
  if (beta->stddev) report.b.stddev = std::fabs(b_factor) * *beta->stddev;
  if (beta->ci95) {
    const double low = b_factor * beta->ci95->first;
    const double high = b_factor * beta->ci95->second;
    report.b.ci95 = std::make_pair(std::min(low, high), std::max(low, high));
  }
  report.gain = options.gain;
  if (!options.physical) return;

  // a = d/m, b = 1/m  ⇒  m = 1/b, d = a/b; standard deviations by the delta method.
  const bool surge = report.channel == Channel::kSurge;
  PhysicalEstimate physical;
  physical.inertia_name = surge ? "m" : "I";
  physical.drag_name = surge ? "d" : "c";
  const double av = report.a.value;
  const double bv = report.b.value;
  physical.inertia = {physical.inertia_name,
                      surge ? "kg" : "kg m^2",
                      surge ? "mass" : "moment of inertia",
                      1.0 / bv,
                      true,
                      std::nullopt,
                      std::nullopt};
  physical.drag = {physical.drag_name,
                   surge ? "kg/s" : "kg m^2/s",
                   surge ? "linear drag" : "yaw damping",
                   av / bv,
                   true,
                   std::nullopt,
                   std::nullopt};
  if (!report.rank_deficient && report.covariance.size() > 0) {
    auto index_of = [&](const std::string& name) -> Eigen::Index {
      const auto it =
          std::find(report.covariance_names.begin(), report.covariance_names.end(), name);
      return it == report.covariance_names.end()
                 ? -1
                 : static_cast<Eigen::Index>(it - report.covariance_names.begin());
    };
    const Eigen::Index ia = index_of("a");
    const Eigen::Index ib = index_of(b_name);
    const double var_a = ia >= 0 ? report.covariance(ia, ia) : 0.0;
    const double var_b = ib >= 0 ? b_factor * b_factor * report.covariance(ib, ib) : 0.0;
    const double cov_ab = ia >= 0 && ib >= 0 ? b_factor * report.covariance(ia, ib) : 0.0;
    const double var_m = var_b / std::pow(bv, 4);
    const double var_d =
        var_a / (bv * bv) + av * av * var_b / std::pow(bv, 4) - 2.0 * av * cov_ab / std::pow(bv, 3);
    for (auto [estimate, variance] :
         {std::pair{&physical.inertia, var_m}, std::pair{&physical.drag, var_d}}) {
      const double stddev = std::sqrt(std::max(0.0, variance));
      estimate->stddev = stddev;
      estimate->ci95 = std::make_pair(estimate->value - report.quantile * stddev,
                                      estimate->value + report.quantile * stddev);
    }
  }
  report.physical = physical;
}

}  // namespace jaia_aie::identify
