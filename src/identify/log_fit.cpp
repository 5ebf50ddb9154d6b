#include "identify/log_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "identify/csv_table.hpp"
#include "log/log_reader.hpp"

namespace jaia_aie::identify {

namespace {

// The log fit's parameters, in the order of FitDefinition::parameters.
enum LogParameter : std::size_t {
  kLogA = 0,
  kLogScale = 1,
  kLogOffset = 2,
  kLogVelocity0 = 3,
  kLogParameterCount = 4
};

/// The simulated increments ŷ_k = C x_k, x_{k+1} = A x_k + B k (command_k + offset),
/// x_0 = [0, v0, 0], for every grid step (the model the filters run, discretised by the same
/// template).
template <class T>
std::vector<T> simulate(const LogData& data, double b, double gain, const T& a, const T& scale,
                        const T& offset, const T& velocity0) {
  const auto model = IncrementModel<T>::discretise(a, T(b), T(gain), T(data.step_s));
  using Vector3 = typename IncrementModel<T>::Vector3;
  Vector3 x(T(0.0), velocity0, T(0.0));
  std::vector<T> outputs;
  outputs.reserve(data.t.size());
  for (std::size_t k = 0; k < data.t.size(); ++k) {
    if (k > 0) {
      const Vector3 next = model.A() * x + model.B() * (scale * (T(data.commands[k - 1]) + offset));
      x = next;
    }
    outputs.push_back((model.C() * x).value());
  }
  return outputs;
}

/// All residuals in one block: the simulation is sequential. Shares the data with its model.
struct LogResidual {
  std::shared_ptr<const LogData> data;
  double b;
  double gain;
  double inverse_sigma;
  RobustLoss robust;

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const std::vector<T> predicted =
        simulate(*data, b, gain, parameters[kLogA][0], parameters[kLogScale][0],
                 parameters[kLogOffset][0], parameters[kLogVelocity0][0]);
    int r = 0;
    for (std::size_t k = 0; k < predicted.size(); ++k) {
      if (std::isnan(data->measured[k])) continue;
      residuals[r++] = robust.apply((T(data->measured[k]) - predicted[k]) * T(inverse_sigma));
    }
    return true;
  }

  static ceres::CostFunction* Create(std::shared_ptr<const LogData> data, double b, double gain,
                                     double inverse_sigma, const RobustLoss& robust,
                                     int residual_count) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<LogResidual, 4>(
        new LogResidual{std::move(data), b, gain, inverse_sigma, robust});
    for (std::size_t i = 0; i < kLogParameterCount; ++i) cost->AddParameterBlock(1);
    cost->SetNumResiduals(residual_count);
    return cost;
  }
};

std::vector<double> initial_guess(const LogData& data, double b, double gain,
                                  const std::vector<char>& fixed,
                                  const std::vector<double>& start) {
  std::vector<double> a_candidates{start[kLogA]};
  if (!fixed[kLogA]) {
    a_candidates.clear();
    for (int i = 0; i <= 30; ++i) a_candidates.push_back(std::pow(10.0, -1.5 + 3.0 * i / 30.0));
  }
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < data.t.size(); ++k)
    if (!std::isnan(data.measured[k])) rows.push_back(k);
  const auto n = static_cast<Eigen::Index>(rows.size());
  StartSearch search(start);
  LogData unit_input = data;  // the response to a constant unit command: the offset's column
  std::fill(unit_input.commands.begin(), unit_input.commands.end(), 1.0);
  for (double a : a_candidates) {
    // ŷ = k s_cmd + (k c) s_one + v0 s_v0 (+ fixed parts): linear in k, k c and v0.
    const std::vector<double> s_cmd = simulate(data, b, gain, a, 1.0, 0.0, 0.0);
    const std::vector<double> s_unit = simulate(unit_input, b, gain, a, 1.0, 0.0, 0.0);
    const std::vector<double> s_v0 = simulate(data, b, gain, a, 0.0, 0.0, 1.0);
    Eigen::MatrixXd design(n, 3);
    Eigen::VectorXd target(n);
    int columns = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::size_t k = rows[static_cast<std::size_t>(i)];
      int column = 0;
      double known = 0.0;
      if (!fixed[kLogScale]) {
        design(i, column++) = s_cmd[k];
        if (!fixed[kLogOffset])
          design(i, column++) = s_unit[k];
        else
          known += start[kLogScale] * start[kLogOffset] * s_unit[k];
      } else {
        known += start[kLogScale] * (s_cmd[k] + start[kLogOffset] * s_unit[k]);
      }
      if (!fixed[kLogVelocity0])
        design(i, column++) = s_v0[k];
      else
        known += start[kLogVelocity0] * s_v0[k];
      target(i) = data.measured[k] - known;
      columns = column;
    }
    std::vector<double> trial = start;
    trial[kLogA] = a;
    if (columns > 0) {
      const Eigen::VectorXd solution = linear_least_squares(design, target, columns);
      int column = 0;
      if (!fixed[kLogScale]) {
        trial[kLogScale] = solution(column++);
        if (!fixed[kLogOffset]) {
          const double product = solution(column++);
          trial[kLogOffset] = trial[kLogScale] != 0.0 ? product / trial[kLogScale] : 0.0;
        }
      }
      if (!fixed[kLogVelocity0]) trial[kLogVelocity0] = solution(column++);
    }
    const std::vector<double> predicted = simulate(data, b, gain, trial[kLogA], trial[kLogScale],
                                                   trial[kLogOffset], trial[kLogVelocity0]);
    double cost = 0.0;
    for (std::size_t k : rows) cost += std::pow(data.measured[k] - predicted[k], 2);
    if (trial[kLogScale] != 0.0) search.offer(trial, cost);
  }
  return search.best();
}

/// The simulated increments of the log's commands. Shares the data with its residual block.
class LogModel final : public FitModel {
 public:
  LogModel(std::shared_ptr<const LogData> data, double b, double gain)
      : data_(std::move(data)), b_(b), gain_(gain) {}

  void add_residuals(ceres::Problem& problem, const std::vector<double*>& blocks,
                     double inverse_sigma, ceres::LossFunction*,
                     const RobustLoss& robust) const override {
    int residual_count = 0;
    for (double y : data_->measured) residual_count += std::isnan(y) ? 0 : 1;
    problem.AddResidualBlock(
        LogResidual::Create(data_, b_, gain_, inverse_sigma, robust, residual_count), nullptr,
        std::vector<double*>(blocks.begin(), blocks.end()));
  }

  std::vector<double> predict(const std::vector<double>& values) const override {
    const std::vector<double> all = simulate(*data_, b_, gain_, values[kLogA], values[kLogScale],
                                             values[kLogOffset], values[kLogVelocity0]);
    std::vector<double> predicted;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (!std::isnan(data_->measured[k])) predicted.push_back(all[k]);
    return predicted;
  }

 private:
  std::shared_ptr<const LogData> data_;
  double b_;
  double gain_;
};

std::vector<ParameterSpec> log_parameters(const LogData& data, const ModelConfig& model,
                                          const LogFitOptions& log_options) {
  const bool surge = data.channel == Channel::kSurge;
  std::vector<ParameterSpec> parameters(kLogParameterCount);
  parameters[kLogA] = {"a", "1/s", "decay rate (drag over inertia)", model.a, false, kMinimumA};
  parameters[kLogScale] = {"k",
                           "model input per % of command",
                           "input scale: u = k (command + offset)",
                           1.0,
                           false,
                           std::nullopt};
  parameters[kLogOffset] = {"offset",    "%", "command offset", 0.0, !log_options.fit_offset,
                            std::nullopt};
  parameters[kLogVelocity0] = {surge ? "v0" : "omega0",       surge ? "model units/s" : "rad/s",
                               "model velocity at t_0",       0.0,
                               !log_options.fit_initial_rate, std::nullopt};
  return parameters;
}

FitDefinition make_definition(const LogData& data, const Config& config,
                              const LogFitOptions& log_options,
                              const std::optional<std::vector<double>>& fixed_values) {
  const ModelConfig& model = config.channel(data.channel).model;
  FitDefinition definition;
  definition.source = data.source;
  definition.parameters = log_parameters(data, model, log_options);
  if (fixed_values) {
    for (std::size_t i : {kLogA, kLogScale, kLogOffset}) {
      definition.parameters[i].initial = (*fixed_values)[i];
      definition.parameters[i].fixed = true;
    }
  }
  for (std::size_t k = 0; k < data.t.size(); ++k) {
    if (std::isnan(data.measured[k])) continue;
    definition.measured.push_back(data.measured[k]);
    definition.times.push_back(data.t[k]);
  }
  const std::string shortage =
      too_few_points(definition.measured.size(),
                     "grid steps with a " + data.quantity + " measurement", definition.parameters);
  if (!shortage.empty()) throw InputError(data.source + ": " + shortage);

  set_initial_guess(definition,
                    initial_guess(data, model.b, model.gain, fixed_flags(definition.parameters),
                                  initial_values(definition.parameters)),
                    kLogA);
  definition.model =
      std::make_shared<LogModel>(std::make_shared<const LogData>(data), model.b, model.gain);
  return definition;
}

/// Throttle and rudder commands are percentages of full travel.
constexpr double kCommandLimitPct = 100.0;

/// Rejects a command outside −100..100 %. The grid carries no line numbers, so the file is read
/// again to name the first such cell as FILE:LINE:COL (stdin cannot be re-read: then the grid
/// time is named instead).
void check_command_range(const std::string& path, const LogSummary& summary, const LogData& data) {
  const auto out_of_range = std::find_if(data.commands.begin(), data.commands.end(),
                                         [](double c) { return std::fabs(c) > kCommandLimitPct; });
  if (out_of_range == data.commands.end()) return;
  const std::string expected = " is outside the plausible range -100..100 % of a command";
  const std::string& column = summary.columns_used.at(data.command);
  if (path != "-") {
    std::optional<CsvTable> table;
    try {
      table = CsvTable::read(path);
    } catch (const InputError&) {
      // The grid reader accepted the file; fall through to the grid time.
    }
    if (table && table->has(column)) {
      const std::vector<double>& values = table->column(column);
      for (std::size_t row = 0; row < values.size(); ++row) {
        if (!(std::fabs(values[row]) > kCommandLimitPct)) continue;
        throw_input_error(summary.file, table->line(row), table->character(row, column),
                          "column '" + column + "': " + shortest(values[row]) + expected);
      }
    }
  }
  const auto k = static_cast<std::size_t>(out_of_range - data.commands.begin());
  throw InputError(summary.file + ": column '" + column + "': " + shortest(*out_of_range) +
                   expected + " (in force at grid time " + shortest(data.t[k]) + " s)");
}

/// The mean command over the grid steps (0 before the first command sample).
double mean_command(const LogData& data) {
  double sum = 0.0;
  for (double command : data.commands) sum += command;
  return data.commands.empty() ? 0.0 : sum / static_cast<double>(data.commands.size());
}

}  // namespace

LogData load_log_data(const std::string& path, const Config& config, Channel channel) {
  LogData data;
  data.channel = channel;
  data.step_s = config.step_s;
  const bool surge = channel == Channel::kSurge;
  data.quantity = surge ? "dS_meas_m" : "dtheta_meas_rad";
  data.command = surge ? "throttle_pct" : "rudder_pct";
  double held = std::numeric_limits<double>::quiet_NaN();
  LogReadOptions read_options;
  read_options.warnings = false;
  const LogSummary summary = read_log_grid(
      path, config,
      [&](const GridStep& step) {
        const double command = surge ? step.throttle_pct : step.rudder_pct;
        if (std::isfinite(command)) held = command;
        if (std::isnan(held)) ++data.commands_missing;
        data.t.push_back(step.t_s);
        data.measured.push_back(surge ? step.dS_meas_m : step.dtheta_meas_rad);
        data.commands.push_back(std::isnan(held) ? 0.0 : held);
      },
      read_options);
  data.source = summary.file;
  if (summary.columns_used.count(data.command) == 0) {
    throw_input_error(summary.file, 1, 0,
                      "missing column '" + data.command +
                          "': `identify log` needs the commanded input of the " +
                          channel_name(channel) + " channel");
  }
  check_command_range(path, summary, data);
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  int measurements = 0;
  for (double y : data.measured) {
    if (std::isnan(y)) continue;
    ++measurements;
    low = std::min(low, y);
    high = std::max(high, y);
  }
  if (measurements == 0)
    throw_input_error(summary.file, 1, 0, "no grid step has a " + data.quantity + " measurement");
  if (!(high - low > 1e-12 * std::max(1.0, std::fabs(high)))) {
    throw_input_error(summary.file, 1, 0,
                      "flat response: every " + data.quantity +
                          " measurement is the same (no motion), so there is nothing to fit");
  }
  return data;
}

FitReport fit_log(const LogData& data, const Config& config, const LogFitOptions& log_options,
                  const FitOptions& options) {
  const FitDefinition definition = make_definition(data, config, log_options, std::nullopt);
  FitReport report = solve_fit(definition, options);
  report.mode = "log";
  report.channel = data.channel;
  report.source = data.source;
  report.quantity = data.quantity;
  report.quantity_unit = data.channel == Channel::kSurge ? "m" : "rad";
  const ModelConfig& model = config.channel(data.channel).model;
  // The data determine γ b k (γ and b held at the configuration's during the fit); the model
  // takes the command in % plus the offset as its input and is written with γ = options.gain.
  set_model_estimates(report, "k", model.gain * model.b / options.gain, options,
                      options.gain != 1.0               ? "model units/s^2 per % of command"
                      : data.channel == Channel::kSurge ? "m/s^2 per % of command"
                                                        : "rad/s^2 per % of command");
  warn_if_gain_negative(report);
  report.nominal_input =
      data.channel == Channel::kSurge ? mean_command(data) + report.find("offset")->value : 0.0;
  const auto [lowest, highest] = std::minmax_element(data.commands.begin(), data.commands.end());
  if (log_options.fit_offset && *lowest == *highest) {
    report.notes.push_back("the command is constant (" + shortest(*lowest) +
                           " %): only k (command + offset) is identifiable, not k and the offset "
                           "separately; use --no-offset");
  }
  if (report.whiteness.available && !report.whiteness.white) {
    report.notes.push_back(
        "increments of independently noisy fixes or headings are MA(1) (lag-1 autocorrelation "
        "-0.5 for pure measurement noise), so the whiteness test rejects even the true model; "
        "the intervals are then optimistic");
  }
  if (data.commands_missing > 0) {
    report.notes.push_back(std::to_string(data.commands_missing) + " grid steps before the first " +
                           data.command + " sample were simulated with a zero command");
  }
  report.notes.push_back("gamma b k = " + shortest(options.gain * report.b.value) +
                         " is what the data determine (fitted with the configuration's gamma = " +
                         shortest(model.gain) + " and b = " + shortest(model.b) + ")");
  return report;
}

double validate_log(const FitReport& report, const LogData& other, const Config& config,
                    const LogFitOptions& log_options, const FitOptions& options) {
  std::vector<double> values(kLogParameterCount, 0.0);
  values[kLogA] = report.find("a")->value;
  values[kLogScale] = report.find("k")->value;
  values[kLogOffset] = report.find("offset")->value;
  return validation_fit_percent(make_definition(other, config, log_options, values), options);
}

}  // namespace jaia_aie::identify
