#pragma once
// What an identification run reports: estimates with their uncertainty, goodness of fit and a
// residual whiteness test; printed as a table or JSON, and the model as a config fragment.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "identify/statistics.hpp"

namespace jaia_aie::identify {

struct ParameterEstimate {
  std::string name;
  std::string unit;
  std::string meaning;
  double value = 0.0;
  bool fitted = false;
  std::optional<double> stddev;                   ///< empty if fixed or rank deficient
  std::optional<std::pair<double, double>> ci95;  ///< value ± quantile · stddev
};

/// m, d (surge) or I, c (heading) from a = d/m, b = 1/m when the input is a force or moment.
struct PhysicalEstimate {
  std::string inertia_name;
  std::string drag_name;
  ParameterEstimate inertia;
  ParameterEstimate drag;
};

struct FitReport {
  std::string mode;  ///< "step", "ramp", "log"
  Channel channel = Channel::kSurge;
  std::string source;                 ///< the data file
  std::string quantity;               ///< the fitted measurement, e.g. "speed_mps"
  std::string quantity_unit;          ///< its unit inside the fit (heading: radians)
  std::optional<double> input_level;  ///< step/ramp: u0 or r0

  std::vector<ParameterEstimate> parameters;  ///< every parameter, fitted or fixed
  ParameterEstimate a;                        ///< the model's a [1/s]
  ParameterEstimate b;                        ///< the model's b
  double gain = 1.0;                          ///< output gain γ written to the model
  /// The known-input filter's constant input written with the model (kf.nominal_input), in
  /// the model's input units; empty: not written.
  std::optional<double> nominal_input;
  std::optional<PhysicalEstimate> physical;

  // Covariance of the fitted parameters (order: covariance_names), empty if rank deficient.
  std::vector<std::string> covariance_names;
  Eigen::MatrixXd covariance;
  bool rank_deficient = false;
  std::string rank_deficiency_reason;
  double condition_number = 0.0;  ///< of the column-normalised Jacobian at the solution

  int n = 0;  ///< residuals
  int p = 0;  ///< fitted parameters
  double ssr = 0.0;
  double mse = 0.0;  ///< SSR / N
  double aic = 0.0;  ///< N ln(SSR/N) + 2p
  double bic = 0.0;  ///< N ln(SSR/N) + p ln N
  double fit_percent = 0.0;
  double sigma_hat = 0.0;             ///< sqrt(SSR / (N − p)), NaN if N ≤ p
  std::optional<double> sigma_given;  ///< --sigma
  std::string interval_method;        ///< "student-t" (σ estimated) or "normal" (σ given)
  double quantile = 0.0;              ///< the 97.5 % quantile used for the 95 % intervals
  WhitenessTest whiteness;

  std::string loss = "none";
  double loss_scale = 0.0;  ///< in the measurement's units
  bool a_at_bound = false;

  bool solution_usable = false;
  std::string termination;
  int iterations = 0;

  std::optional<double> validation_fit_percent;
  std::string validation_source;
  std::vector<std::string> notes;
  /// What makes the model doubtful (a gain against the documented sign of the input); printed
  /// on standard error by the command, the model is still written.
  std::vector<std::string> warnings;

  std::vector<double> times;      ///< of the residuals (step/ramp: sample times; log: t_k)
  std::vector<double> measured;   ///< y
  std::vector<double> predicted;  ///< ŷ at the estimate

  const ParameterEstimate* find(const std::string& name) const;
};

nlohmann::json to_json(const FitReport& report);

/// {"surge": {"model": {"a": …, "b": …, "gain": …}, "kf": {"nominal_input": …}}} (or m/d, I/c
/// when physical), accepted by parse_config as is.
nlohmann::json model_fragment(const FitReport& report);

void print_table(std::ostream& out, const FitReport& report);

}  // namespace jaia_aie::identify
