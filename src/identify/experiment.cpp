#include "identify/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"

namespace jaia_aie::identify {

namespace {

// The experiment fits' parameters, in the order of FitDefinition::parameters.
enum ExperimentParameter : std::size_t {
  kA = 0,
  kB = 1,
  kT0 = 2,
  kRate0 = 3,
  kOffset = 4,
  kCount = 5
};

struct ResponseResidual {
  ResponseKind kind;
  double t;
  double y;
  double input;
  double inverse_sigma;

  template <typename T>
  bool operator()(const T* a, const T* b, const T* t0, const T* rate0, const T* offset,
                  T* residual) const {
    residual[0] = (T(y) - first_order_response(kind, t, input, *a, *b, *t0, *rate0, *offset)) *
                  T(inverse_sigma);
    return true;
  }

  static ceres::CostFunction* Create(ResponseKind kind, double t, double y, double input,
                                     double inverse_sigma) {
    return new ceres::AutoDiffCostFunction<ResponseResidual, 1, 1, 1, 1, 1, 1>(
        new ResponseResidual{kind, t, y, input, inverse_sigma});
  }
};

double resolve_input(const CsvTable& table, std::optional<double> input, std::string& origin) {
  if (input) {
    if (!(std::isfinite(*input) && *input != 0.0))
      throw InputError("--input: expected a finite non-zero number");
    origin = "--input";
    return *input;
  }
  if (!table.has("input")) {
    origin = "default";
    return 1.0;
  }
  const std::vector<double>& column = table.column("input");
  std::optional<double> level;
  for (std::size_t row = 0; row < column.size(); ++row) {
    const double value = column[row];
    if (std::isnan(value) || value == 0.0) continue;
    if (!level) {
      level = value;
    } else if (std::fabs(value - *level) > 1e-9 * std::fabs(*level)) {
      table.fail_at(row, "input",
                    "a step or ramp test has one input level (0 before the onset allowed): "
                    "found " +
                        std::to_string(*level) + " and " + std::to_string(value) +
                        "; use --input to override or `identify log` for varying inputs");
    }
  }
  if (!level) throw_input_error(table.source(), 1, 0, "column 'input' is zero or empty everywhere");
  origin = "input column";
  return *level;
}

/// Rows with both time and value, checked: strictly increasing time, some variation.
ExperimentData collect(const CsvTable& table, const std::string& value_column, ResponseKind kind,
                       double scale, std::optional<double> input) {
  ExperimentData data;
  data.source = table.source();
  data.kind = kind;
  data.quantity = value_column;
  const std::vector<double>& time = table.column("time_s");
  const std::vector<double>& value = table.column(value_column);
  std::size_t previous_row = 0;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    if (std::isnan(time[row]) || std::isnan(value[row])) continue;
    if (!data.t.empty() && !(time[row] > data.t.back())) {
      table.fail_at(row, "time_s",
                    "time must increase strictly: " + std::to_string(time[row]) + " s follows " +
                        std::to_string(data.t.back()) + " s (line " +
                        std::to_string(table.line(previous_row)) + ")");
    }
    data.t.push_back(time[row]);
    data.y.push_back(value[row]);
    data.lines.push_back(table.line(row));
    previous_row = row;
  }
  if (data.t.empty())
    throw_input_error(table.source(), 1, 0, "no row has both 'time_s' and '" + value_column + "'");
  if (kind == ResponseKind::kHeading) {
    // Unwrap in degrees: a jump of more than 180° between samples is a wrap through north.
    for (std::size_t i = 1; i < data.y.size(); ++i) {
      data.y[i] = data.y[i - 1] + angle_difference_deg(data.y[i], data.y[i - 1]);
    }
  }
  for (double& y : data.y) y *= scale;
  const auto [low, high] = std::minmax_element(data.y.begin(), data.y.end());
  if (!(*high - *low > 1e-12 * std::max(1.0, std::fabs(*high)))) {
    throw_input_error(table.source(), data.lines.back(), table.character(0, value_column),
                      "flat response: '" + value_column +
                          "' does not change (no motion), so there is nothing to fit");
  }
  data.input = resolve_input(table, input, data.input_origin);
  return data;
}

/// The analytic response to the experiment's input: one residual block per sample. Owns a copy
/// of the data.
class ExperimentModel final : public FitModel {
 public:
  explicit ExperimentModel(ExperimentData data) : data_(std::move(data)) {}

  void add_residuals(ceres::Problem& problem, const std::vector<double*>& blocks,
                     double inverse_sigma, ceres::LossFunction* loss,
                     const RobustLoss&) const override {
    for (std::size_t i = 0; i < data_.t.size(); ++i) {
      problem.AddResidualBlock(
          ResponseResidual::Create(data_.kind, data_.t[i], data_.y[i], data_.input, inverse_sigma),
          loss, blocks[kA], blocks[kB], blocks[kT0], blocks[kRate0], blocks[kOffset]);
    }
  }

  std::vector<double> predict(const std::vector<double>& values) const override {
    std::vector<double> predicted;
    for (double t : data_.t) predicted.push_back(response(t, values));
    return predicted;
  }

  double response(double t, const std::vector<double>& values) const {
    return first_order_response(data_.kind, t, data_.input, values[kA], values[kB], values[kT0],
                                values[kRate0], values[kOffset]);
  }

 private:
  ExperimentData data_;
};

/// A starting point: on a grid of a and t0, b and the other linear parameters by linear least
/// squares (the response is linear in b, the initial rate and the offset).
std::vector<double> initial_guess(const ExperimentData& data, const std::vector<char>& fixed,
                                  const std::vector<double>& start) {
  const double span = data.t.back() - data.t.front();
  const std::size_t n = data.t.size();
  std::vector<double> t0_candidates{start[kT0]};
  if (!fixed[kT0]) {
    // From before the first sample (a run that starts mid-response) to late in the file.
    t0_candidates.clear();
    for (int i = 0; i <= 24; ++i)
      t0_candidates.push_back(data.t.front() + span * (-0.3 + 0.05 * i));
  }
  std::vector<double> a_candidates{start[kA]};
  if (!fixed[kA]) {
    a_candidates.clear();
    for (int i = 0; i <= 24; ++i)
      a_candidates.push_back(std::pow(10.0, -2.0 + 4.7 * i / 24.0) / span);
  }
  const bool fit_b = !fixed[kB];
  const bool fit_rate = !fixed[kRate0];
  const bool fit_offset = !fixed[kOffset];
  StartSearch search(start);
  Eigen::MatrixXd design(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd target(static_cast<Eigen::Index>(n));
  for (double t0 : t0_candidates) {
    for (double a : a_candidates) {
      std::vector<double> trial = start;
      trial[kA] = a;
      trial[kT0] = t0;
      int columns = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto row = static_cast<Eigen::Index>(i);
        const double t = data.t[i];
        const double known =
            first_order_response(data.kind, t, data.input, a, fit_b ? 0.0 : trial[kB], t0,
                                 fit_rate ? 0.0 : trial[kRate0], fit_offset ? 0.0 : trial[kOffset]);
        target(row) = data.y[i] - known;
        int column = 0;
        if (fit_b)
          design(row, column++) =
              first_order_response(data.kind, t, data.input, a, 1.0, t0, 0.0, 0.0);
        if (fit_rate)
          design(row, column++) =
              first_order_response(data.kind, t, data.input, a, 0.0, t0, 1.0, 0.0);
        if (fit_offset) design(row, column++) = 1.0;
        columns = column;
      }
      const Eigen::VectorXd solution = linear_least_squares(design, target, columns);
      int column = 0;
      if (fit_b) trial[kB] = solution(column++);
      if (fit_rate) trial[kRate0] = solution(column++);
      if (fit_offset) trial[kOffset] = solution(column++);
      double cost = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double r =
            data.y[i] - first_order_response(data.kind, data.t[i], data.input, trial[kA], trial[kB],
                                             trial[kT0], trial[kRate0], trial[kOffset]);
        cost += r * r;
      }
      search.offer(trial, cost);
    }
  }
  return search.best();
}

std::vector<ParameterSpec> experiment_parameters(const ExperimentData& data,
                                                 const ExperimentOptions& options) {
  const bool surge = channel_of(data.kind) == Channel::kSurge;
  std::vector<ParameterSpec> parameters(kCount);
  parameters[kA] = {"a", "1/s", "decay rate (drag over inertia)", 1.0, false, kMinimumA};
  parameters[kB] = {"b",          surge ? "m/s^2 per input unit" : "rad/s^2 per input unit",
                    "input gain", 1.0,
                    false,        std::nullopt};
  parameters[kT0] = {
      "t0",        "s", "input onset", options.t0.value_or(data.t.front()), options.t0.has_value(),
      std::nullopt};
  parameters[kRate0] = {surge ? "v0" : "omega0",
                        surge ? "m/s" : "rad/s",
                        surge ? "speed before the onset" : "yaw rate before the onset",
                        options.initial_rate,
                        !options.fit_initial_rate,
                        std::nullopt};
  parameters[kOffset] = {surge ? "x0" : "theta0",
                         surge ? "m" : "rad",
                         surge ? "distance at the onset" : "heading at the onset",
                         0.0,
                         is_rate(data.kind),
                         std::nullopt};
  return parameters;
}

FitDefinition make_definition(const ExperimentData& data, const ExperimentOptions& options,
                              std::optional<std::pair<double, double>> fixed_ab) {
  FitDefinition definition;
  definition.source = data.source;
  definition.parameters = experiment_parameters(data, options);
  if (fixed_ab) {
    definition.parameters[kA].initial = fixed_ab->first;
    definition.parameters[kA].fixed = true;
    definition.parameters[kB].initial = fixed_ab->second;
    definition.parameters[kB].fixed = true;
  }
  definition.measured = data.y;
  definition.times = data.t;
  const std::string shortage =
      too_few_points(data.t.size(), "samples of '" + data.quantity + "'", definition.parameters);
  if (!shortage.empty()) throw_input_error(data.source, data.lines.back(), 0, shortage);

  set_initial_guess(definition,
                    initial_guess(data, fixed_flags(definition.parameters),
                                  initial_values(definition.parameters)),
                    kA);
  definition.model = std::make_shared<ExperimentModel>(data);
  return definition;
}

}  // namespace

ExperimentData load_step_data(const CsvTable& table, std::optional<double> input,
                              const std::string& column) {
  if (!column.empty() && column != "speed_mps" && column != "distance_m")
    throw InputError("--column: a step test fits 'speed_mps' or 'distance_m', not '" + column +
                     "'");
  if (column == "distance_m" ||
      (column.empty() && !table.has("speed_mps") && table.has("distance_m")))
    return collect(table, "distance_m", ResponseKind::kDistance, 1.0, input);
  if (column == "speed_mps" || table.has("speed_mps"))
    return collect(table, "speed_mps", ResponseKind::kSpeed, 1.0, input);
  (void)table.column("time_s");
  throw_input_error(table.source(), 1, 0,
                    "a step test needs a column 'speed_mps' or 'distance_m' next to 'time_s'");
}

ExperimentData load_ramp_data(const CsvTable& table, std::optional<double> input,
                              const std::string& column) {
  if (!column.empty() && column != "heading_deg" && column != "yaw_rate_dps")
    throw InputError("--column: a ramp test fits 'heading_deg' or 'yaw_rate_dps', not '" + column +
                     "'");
  if (column == "yaw_rate_dps" ||
      (column.empty() && !table.has("heading_deg") && table.has("yaw_rate_dps")))
    return collect(table, "yaw_rate_dps", ResponseKind::kYawRate, kRadiansPerDegree, input);
  if (column == "heading_deg" || table.has("heading_deg"))
    return collect(table, "heading_deg", ResponseKind::kHeading, kRadiansPerDegree, input);
  (void)table.column("time_s");
  throw_input_error(table.source(), 1, 0,
                    "a ramp test needs a column 'heading_deg' or 'yaw_rate_dps' next to 'time_s'");
}

FitReport fit_experiment(const ExperimentData& data, const ExperimentOptions& experiment,
                         const FitOptions& options) {
  const FitDefinition definition = make_definition(data, experiment, std::nullopt);
  FitReport report = solve_fit(definition, options);
  report.channel = channel_of(data.kind);
  const bool surge = report.channel == Channel::kSurge;
  report.mode = surge ? "step" : "ramp";
  report.source = data.source;
  report.quantity = data.quantity;
  switch (data.kind) {
    case ResponseKind::kSpeed:
      report.quantity_unit = "m/s";
      break;
    case ResponseKind::kDistance:
      report.quantity_unit = "m";
      break;
    case ResponseKind::kHeading:
      report.quantity_unit = "rad";
      break;
    case ResponseKind::kYawRate:
      report.quantity_unit = "rad/s";
      break;
  }
  report.input_level = data.input;
  if (is_rate(data.kind)) {
    // The value at t0 does not enter a rate response.
    const std::string unused = surge ? "x0" : "theta0";
    report.parameters.erase(
        std::remove_if(report.parameters.begin(), report.parameters.end(),
                       [&](const ParameterEstimate& e) { return e.name == unused; }),
        report.parameters.end());
  }
  // b's unit holds for γ = 1 (the model's position in metres or radians).
  const std::string b_unit = options.physical      ? (surge ? "1/kg" : "1/(kg m^2)")
                             : options.gain == 1.0 ? definition.parameters[kB].unit
                                                   : "model units/s^2 per input unit";
  // The response was fitted in the measured units (γ = 1): b = b_fitted / γ.
  set_model_estimates(report, "b", 1.0 / options.gain, options, b_unit);
  warn_if_gain_negative(report);
  // A step test runs at the cruise input the known-input filter should assume; a ramp's rudder
  // is a manoeuvre, and holding a course needs none.
  report.nominal_input = surge ? data.input : 0.0;
  return report;
}

double validate_experiment(const FitReport& report, const ExperimentData& other,
                           const ExperimentOptions& experiment, const FitOptions& options) {
  return validation_fit_percent(
      // The fitted b (γ = 1), not the model's b, which is divided by the written gain.
      make_definition(other, experiment, std::make_pair(report.a.value, report.find("b")->value)),
      options);
}

}  // namespace jaia_aie::identify
