// `jaia-aie identify step|ramp|log`: Ceres system identification of the surge and heading
// models from a step test, a fixed-rudder ramp test or a log with commanded inputs.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "common/number_format.hpp"
#include "config/config.hpp"
#include "identify/experiment.hpp"
#include "identify/log_fit.hpp"
#include "jaia_aie/angles.hpp"

namespace jaia_aie::cli {

namespace {

/// Flags every mode shares.
struct CommonFlags {
  std::optional<double> sigma;
  std::string loss = "none";
  std::optional<double> loss_scale;
  bool json = false;
  std::string output;
  double gain = 1.0;
  std::optional<double> nominal_input;
  bool physical = false;
  std::string validate;
};

/// Flags of the step and ramp modes.
struct ExperimentFlags {
  std::string data;
  std::optional<double> input;
  std::string column;
  std::optional<double> t0;
  bool fit_initial_rate = false;
  double initial_rate = 0.0;
  CommonFlags common;
};

/// Flags of the log mode.
struct LogFlags {
  std::string log;
  std::string channel;  ///< "surge" or "heading" (checked by the parser)
  std::string config;
  bool fit_initial_rate = false;
  bool no_offset = false;
  CommonFlags common;
};

/// Command-line numbers must be finite ("nan" and "inf" parse as doubles); `nonzero` also
/// excludes 0. A violation is a usage error (exit 2).
CLI::Validator finite_number(bool nonzero = false) {
  return CLI::Validator(
      [nonzero](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "";  // the parser reports it
        if (!std::isfinite(value)) return "expected a finite number, got '" + text + "'";
        if (nonzero && value == 0.0) return "expected a non-zero number, got '" + text + "'";
        return "";
      },
      nonzero ? "NONZERO" : "FINITE");
}

void add_common_flags(CLI::App* app, CommonFlags& flags, const std::string& units,
                      bool physical_input) {
  app->add_option("--sigma", flags.sigma,
                  "Standard deviation of one measurement (" + units +
                      "). Default: estimated from the residuals, the covariance scaled by "
                      "SSR/(N-p) and the intervals Student-t")
      ->check(finite_number());
  app->add_option("--loss", flags.loss, "Robust loss: none, huber or cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  app->add_option("--loss-scale", flags.loss_scale,
                  "Robust loss scale (" + units +
                      "). Default: 1.345 sigma (huber) or 2.3849 sigma (cauchy), sigma given or "
                      "1.4826 MAD of a first least-squares fit")
      ->check(finite_number());
  app->add_flag("--json", flags.json, "Print the report as JSON instead of a table");
  app->add_option("-o,--output", flags.output,
                  "Write the model as a config fragment accepted by `replay -c` / `model -c`");
  CLI::Option* gain =
      app->add_option("--gain", flags.gain,
                      "Output gain written with the model; b is written as (fitted gain x b) / "
                      "gain, since the data determine only their product")
          ->capture_default_str()
          ->check(finite_number(true));
  app->add_option("--nominal-input", flags.nominal_input,
                  "The known-input filter's constant input written with the model "
                  "(kf.nominal_input; default: a step's input level, a log's mean surge command "
                  "+ offset, 0 for heading)")
      ->check(finite_number());
  if (physical_input)
    app->add_flag("--physical", flags.physical,
                  "The input is in physical units (N or N m): also report m = 1/b, d = a/b "
                  "(surge) or I = 1/b, c = a/b (heading), and write those to -o (gain 1)")
        ->excludes(gain);
  app->add_option("--validate", flags.validate,
                  "Held-out data of the same kind: report the fit % of the identified a, b");
}

identify::FitOptions fit_options(const CommonFlags& flags, double unit_scale) {
  identify::FitOptions options;
  if (flags.sigma) options.sigma = *flags.sigma * unit_scale;
  options.loss = identify::parse_loss(flags.loss);
  if (flags.loss_scale) options.loss_scale = *flags.loss_scale * unit_scale;
  options.gain = flags.gain;
  options.physical = flags.physical;
  return options;
}

/// Why the report's model must not be written (empty if it may): a rank-deficient fit has
/// parameters the data do not determine, and a model `replay -c` would reject is no model.
std::string model_refusal(const identify::FitReport& report) {
  if (report.rank_deficient) return "the fit is rank deficient: " + report.rank_deficiency_reason;
  try {
    (void)parse_config(identify::model_fragment(report), "the identified model");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

/// Flushes standard output and fails if anything written to it was lost (a full disk, a closed
/// pipe): a report nobody received is not a success.
void require_stdout_written() {
  std::cout.flush();
  if (!std::cout) throw InputError("standard output: write failed");
}

/// Writes the model (-o, with --nominal-input if given) if it is sound, prints the report, and
/// fails after printing if the model was asked for but refused (the report shows why).
void emit(identify::FitReport report, const CommonFlags& flags) {
  if (flags.nominal_input) report.nominal_input = *flags.nominal_input;
  const std::string refusal = flags.output.empty() ? "" : model_refusal(report);
  const bool write_model = !flags.output.empty() && refusal.empty();
  if (write_model) {
    write_file_atomically(flags.output, dump_json(identify::model_fragment(report), 2) + "\n");
  }
  if (flags.json) {
    std::cout << dump_json(identify::to_json(report), 2) << '\n';
  } else {
    identify::print_table(std::cout, report);
    if (write_model) std::cout << "  wrote " << flags.output << "\n";
  }
  require_stdout_written();
  print_warnings(report.warnings);
  if (!refusal.empty()) throw InputError("not writing " + flags.output + ": " + refusal);
}

CLI::App* add_experiment_subcommand(CLI::App* app, ExperimentFlags& flags, bool step) {
  CLI::App* sub = app->add_subcommand(
      step ? "step" : "ramp",
      step ? "Fit v(t) = (b u0/a)(1 - exp(-a (t - t0))) to a step test: columns time_s and "
             "speed_mps (or distance_m: its integral)"
           : "Fit theta(t) = theta0 + (b r0/a)[(t - t0) - (1 - exp(-a (t - t0)))/a] to a "
             "fixed-rudder ramp test: columns time_s and heading_deg (or yaw_rate_dps)");
  sub->add_option("DATA", flags.data, "CSV file with a header row")->required();
  sub->add_option("--input", flags.input,
                  std::string("Input level ") + (step ? "u0" : "r0") +
                      " (default: the constant non-zero 'input' column, else 1)")
      ->check(finite_number(true));
  sub->add_option("--column", flags.column,
                  step ? "Fit speed_mps or distance_m (default: speed_mps if present)"
                       : "Fit heading_deg or yaw_rate_dps (default: heading_deg if present)");
  sub->add_option("--t0", flags.t0, "Fix the input onset time [s] (default: fitted)")
      ->check(finite_number());
  sub->add_flag("--fit-initial-rate", flags.fit_initial_rate,
                step ? "Fit the speed before the onset, v0 (default: fixed at --initial-rate)"
                     : "Fit the yaw rate before the onset, omega0 (default: fixed at "
                       "--initial-rate)");
  sub->add_option("--initial-rate", flags.initial_rate,
                  step ? "The fixed speed before the onset [m/s]"
                       : "The fixed yaw rate before the onset [deg/s]")
      ->capture_default_str()
      ->check(finite_number());
  add_common_flags(sub, flags.common, step ? "m/s, or m for distance_m" : "deg, or deg/s", true);
  return sub;
}

CLI::App* add_log_subcommand(CLI::App* app, LogFlags& flags) {
  CLI::App* sub = app->add_subcommand(
      "log",
      "Output-error fit of the discrete increment model (at config step_s) to a log with "
      "commanded inputs: a, the input scale k (u = k (command + offset), b and gain held at the "
      "configuration's during the fit) and the command offset");
  sub->add_option("LOG", flags.log, kLogHelp)->required();
  sub->add_option("--channel", flags.channel,
                  "surge (throttle_pct, dS) or heading (rudder_pct, dtheta)")
      ->required()
      ->check(CLI::IsMember({"surge", "heading"}));
  sub->add_option("-c,--config", flags.config,
                  "JSON configuration: step_s, columns, the surge measurement, the b and gain "
                  "simulated during the fit (default: built-in)");
  sub->add_flag("--fit-initial-rate", flags.fit_initial_rate,
                "Fit the model velocity at the first grid step (default: 0, at rest)");
  sub->add_flag("--no-offset", flags.no_offset,
                "Hold the command offset at 0 instead of fitting it");
  add_common_flags(sub, flags.common, "m for surge, rad for heading", false);
  return sub;
}

int run_log(const LogFlags& flags) {
  const Config config = flags.config.empty() ? default_config() : load_config(flags.config);
  const identify::FitOptions options = fit_options(flags.common, 1.0);
  identify::LogFitOptions log_options;
  log_options.fit_initial_rate = flags.fit_initial_rate;
  log_options.fit_offset = !flags.no_offset;
  const Channel channel = flags.channel == "surge" ? Channel::kSurge : Channel::kHeading;
  const identify::LogData data = identify::load_log_data(flags.log, config, channel);
  identify::FitReport report = identify::fit_log(data, config, log_options, options);
  if (!flags.common.validate.empty()) {
    const identify::LogData other = identify::load_log_data(flags.common.validate, config, channel);
    report.validation_source = flags.common.validate;
    report.validation_fit_percent =
        identify::validate_log(report, other, config, log_options, options);
  }
  emit(report, flags.common);
  return 0;
}

int run_experiment(const ExperimentFlags& flags, bool step) {
  const double unit = step ? 1.0 : kRadiansPerDegree;
  const identify::FitOptions options = fit_options(flags.common, unit);
  identify::ExperimentOptions experiment;
  experiment.t0 = flags.t0;
  experiment.fit_initial_rate = flags.fit_initial_rate;
  experiment.initial_rate = flags.initial_rate * unit;
  auto load = [&](const std::string& path) {
    const identify::CsvTable table = identify::CsvTable::read(path);
    return step ? identify::load_step_data(table, flags.input, flags.column)
                : identify::load_ramp_data(table, flags.input, flags.column);
  };
  const identify::ExperimentData data = load(flags.data);
  identify::FitReport report = identify::fit_experiment(data, experiment, options);
  if (!flags.common.validate.empty()) {
    const identify::ExperimentData other = load(flags.common.validate);
    if (other.kind != data.kind) {
      throw InputError(flags.common.validate + ": validation data measure '" + other.quantity +
                       "', the fitted data '" + data.quantity + "': use the same kind");
    }
    report.validation_source = flags.common.validate;
    report.validation_fit_percent =
        identify::validate_experiment(report, other, experiment, options);
  }
  emit(report, flags.common);
  return 0;
}

}  // namespace

Command add_identify_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "identify",
      "Identify the surge or heading model (a, b) with Ceres from a step test, a ramp test or "
      "a log with commanded inputs");
  app->require_subcommand(1);
  auto step_flags = std::make_shared<ExperimentFlags>();
  auto ramp_flags = std::make_shared<ExperimentFlags>();
  auto log_flags = std::make_shared<LogFlags>();
  CLI::App* step_app = add_experiment_subcommand(app, *step_flags, true);
  CLI::App* ramp_app = add_experiment_subcommand(app, *ramp_flags, false);
  CLI::App* log_app = add_log_subcommand(app, *log_flags);
  return {app, [=]() -> int {
            if (step_app->parsed()) return run_experiment(*step_flags, true);
            if (ramp_app->parsed()) return run_experiment(*ramp_flags, false);
            if (log_app->parsed()) return run_log(*log_flags);
            throw InputError("identify: choose step, ramp or log");
          }};
}

}  // namespace jaia_aie::cli
