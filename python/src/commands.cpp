// The commands as functions: replay (the estimates.csv columns as arrays, from the one column
// table, and summary.json), evaluate (against the truth or the log's withheld fixes), identify
// step/ramp, simulate and tune. Each releases the GIL while C++ runs; the Python layer
// (jaia_aie/__init__.py) turns the results into pandas and dict objects.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "identify/csv_table.hpp"
#include "identify/experiment.hpp"
#include "identify/report.hpp"
#include "jaia_aie/angles.hpp"
#include "replay/estimate_columns.hpp"
#include "replay/replay.hpp"
#include "replay/results_order.hpp"
#include "replay/withhold.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"
#include "tune/tuner.hpp"

namespace jaia_aie::python {

namespace {

/// The estimates.csv columns filled step by step: reals as float64 (NaN = an empty cell), the
/// step index and the status words as int64 (as a CSV reader types them).
class ColumnArrays {
 public:
  explicit ColumnArrays(std::vector<EstimateColumn> columns) : columns_(std::move(columns)) {
    for (const EstimateColumn& c : columns_) {
      const bool real = c.format == EstimateColumn::Format::kReal;
      slot_.push_back(real ? reals_.size() : integers_.size());
      if (real)
        reals_.emplace_back();
      else
        integers_.emplace_back();
    }
  }
  void add(const EstimateRecord& r) {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      const EstimateColumn& c = columns_[i];
      switch (c.format) {
        case EstimateColumn::Format::kReal:
          reals_[slot_[i]].push_back(c.value(r));
          break;
        case EstimateColumn::Format::kInteger:
          integers_[slot_[i]].push_back(static_cast<std::int64_t>(c.value(r)));
          break;
        case EstimateColumn::Format::kStatus:
          integers_[slot_[i]].push_back(static_cast<std::int64_t>(c.status(r).bits));
          break;
      }
    }
  }
  /// {name: array} in file order (a dict keeps insertion order).
  nb::dict to_dict() {
    nb::dict d;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      const bool real = columns_[i].format == EstimateColumn::Format::kReal;
      d[columns_[i].name.c_str()] =
          real ? to_numpy(std::move(reals_[slot_[i]])) : to_numpy(std::move(integers_[slot_[i]]));
    }
    return d;
  }

 private:
  std::vector<EstimateColumn> columns_;
  std::vector<std::size_t> slot_;
  std::vector<std::vector<double>> reals_;
  std::vector<std::vector<std::int64_t>> integers_;
};

nb::dict replay(const std::string& log_path, nb::handle config_object, bool trace, bool warnings) {
  const Config config = to_config(config_object);
  ColumnArrays arrays(replay_estimate_columns(config, trace));
  ReplayResult result;
  {
    nb::gil_scoped_release release;
    ReplayRecordsOptions options;
    options.log_path = log_path;
    options.trace = trace;
    options.warnings = warnings;
    result =
        run_replay_records(config, options, [&arrays](const EstimateRecord& r) { arrays.add(r); });
  }
  nb::dict d;
  d["columns"] = arrays.to_dict();
  d["summary"] = results_json_text(result.summary);
  return d;
}

nb::dict evaluate(const std::string& log_path, nb::handle config_object, bool compare_measurements,
                  bool warnings) {
  const Config config = to_config(config_object);
  EvaluateResult result;
  {
    nb::gil_scoped_release release;
    EvaluateOptions options;
    options.log_path = log_path;
    options.compare_measurements = compare_measurements;
    options.warnings = warnings;
    result = run_evaluate(config, options);
  }
  nb::dict d;
  d["json"] = results_json_text(result.json);
  d["table"] = result.table;
  return d;
}

/// block_s and period_s: both given, or neither (WithholdOptions' defaults, the CLI's).
nb::dict evaluate_withheld(const std::string& log_path, nb::handle config_object,
                           std::optional<double> block_s, std::optional<double> period_s,
                           bool warnings) {
  const Config config = to_config(config_object);
  WithholdResult result;
  {
    nb::gil_scoped_release release;
    WithholdOptions options;
    options.log_path = log_path;
    if (block_s) options.block_s = *block_s;
    if (period_s) options.period_s = *period_s;
    options.warnings = warnings;
    result = run_withheld_evaluation(config, options);
  }
  nb::dict d;
  d["json"] = result.json.dump();
  d["table"] = result.table;
  return d;
}

/// The flags `identify step|ramp` share, in the units of the CLI (ramp: degrees).
struct FitArguments {
  std::optional<double> input, t0, sigma, loss_scale, nominal_input;
  std::string column, loss = "none";
  bool fit_initial_rate = false, physical = false;
  double initial_rate = 0.0, gain = 1.0;
};

/// `identify step|ramp --json` on a file (text empty) or on CSV text (source names it).
std::string identify(bool step, const std::string& path, const std::string& text,
                     const FitArguments& a) {
  nb::gil_scoped_release release;
  const double unit = step ? 1.0 : kRadiansPerDegree;
  identify::FitOptions options;
  if (a.sigma) options.sigma = *a.sigma * unit;
  options.loss = identify::parse_loss(a.loss);
  if (a.loss_scale) options.loss_scale = *a.loss_scale * unit;
  options.gain = a.gain;
  options.physical = a.physical;
  identify::ExperimentOptions experiment;
  experiment.t0 = a.t0;
  experiment.fit_initial_rate = a.fit_initial_rate;
  experiment.initial_rate = a.initial_rate * unit;
  std::istringstream stream(text);
  const identify::CsvTable table =
      text.empty() ? identify::CsvTable::read(path) : identify::CsvTable::parse(stream, path);
  const identify::ExperimentData data = step ? identify::load_step_data(table, a.input, a.column)
                                             : identify::load_ramp_data(table, a.input, a.column);
  identify::FitReport report = identify::fit_experiment(data, experiment, options);
  if (a.nominal_input) report.nominal_input = *a.nominal_input;
  nlohmann::json out = identify::to_json(report);
  out["model_fragment"] = identify::model_fragment(report);
  return dump_json(out, 2);
}

std::string simulate(nb::handle scenario, std::optional<std::uint64_t> seed,
                     std::optional<std::string> mission, std::optional<double> duration_s,
                     bool time_us) {
  sim::ScenarioOverrides overrides;
  if (seed) {
    overrides.has_seed = true;
    overrides.seed = *seed;
  }
  if (mission) {
    overrides.has_mission = true;
    overrides.mission = sim::parse_mission(*mission, "mission");
  }
  if (duration_s) {
    if (!(*duration_s > 0.0)) throw InputError("duration_s: expected a number of seconds > 0");
    overrides.has_duration = true;
    overrides.duration_s = *duration_s;
  }
  sim::Scenario s;
  if (scenario.is_none()) {
    s = sim::scenario_without_file(overrides);
  } else if (nb::isinstance<nb::dict>(scenario)) {
    const std::string text =
        nb::cast<std::string>(nb::module_::import_("json").attr("dumps")(scenario));
    s = sim::scenario_from_json_text(text, "<scenario>", overrides);
  } else {
    const nb::object path = nb::module_::import_("os").attr("fspath")(scenario);
    s = sim::load_scenario(nb::cast<std::string>(path), overrides);
  }
  nb::gil_scoped_release release;
  std::ostringstream out;
  sim::simulate_to_csv(s, time_us ? sim::TimeColumn::kUnixMicroseconds : sim::TimeColumn::kSeconds,
                       out);
  return out.str();
}

/// `jaia-aie tune --json` on a file: the tuned configuration (TUNED.json's text) and the report.
nb::dict tune(const std::string& log_path, nb::handle config_object, const std::string& channels,
              bool keep_measurement, std::optional<int> lead, bool warnings) {
  const Config base = to_config(config_object);
  tune::TuneOptions options;
  tune::parse_channels(channels, "channels", options);
  if (lead && (*lead < 1 || *lead > 20))
    throw InputError("lead: expected 1 ... 20, got " + std::to_string(*lead));
  if (lead) options.aie_lead = *lead;  // None: the command's default
  options.prefer_sog = !keep_measurement;
  std::string config_text, report_text;
  interruptible([&] {  // Ctrl-C stops it (bindings.hpp)
    LogReadOptions read_options;
    read_options.warnings = warnings;
    const tune::TuneResult result = tune::tune_file(log_path, base, options, read_options);
    const nlohmann::json tuned = to_json(result.config);
    (void)parse_config(tuned, "<tuned>");  // as the command checks before writing its file
    config_text = dump_json(tuned, 2);
    report_text = dump_json(result.to_json(), 2);
  });
  nb::dict d;
  d["config"] = config_text;
  d["report"] = report_text;
  return d;
}

}  // namespace

void bind_commands(nb::module_& m) {
  m.def("replay", &replay, nb::arg("log_path"), nb::arg("config").none(), nb::arg("trace"),
        nb::arg("warnings"));
  m.def("evaluate", &evaluate, nb::arg("log_path"), nb::arg("config").none(),
        nb::arg("compare_measurements"), nb::arg("warnings"));
  m.def("evaluate_withheld", &evaluate_withheld, nb::arg("log_path"), nb::arg("config").none(),
        nb::arg("block_s").none(), nb::arg("period_s").none(), nb::arg("warnings"));
  m.def(
      "estimates_header",
      [](nb::handle config, bool trace) { return estimates_header(to_config(config), trace); },
      nb::arg("config").none(), nb::arg("trace"));
  nb::class_<FitArguments>(m, "FitArguments")
      .def(nb::init<>())
      .def_rw("input", &FitArguments::input, nb::arg().none())
      .def_rw("t0", &FitArguments::t0, nb::arg().none())
      .def_rw("sigma", &FitArguments::sigma, nb::arg().none())
      .def_rw("loss_scale", &FitArguments::loss_scale, nb::arg().none())
      .def_rw("nominal_input", &FitArguments::nominal_input, nb::arg().none())
      .def_rw("column", &FitArguments::column)
      .def_rw("loss", &FitArguments::loss)
      .def_rw("fit_initial_rate", &FitArguments::fit_initial_rate)
      .def_rw("physical", &FitArguments::physical)
      .def_rw("initial_rate", &FitArguments::initial_rate)
      .def_rw("gain", &FitArguments::gain);
  m.def("identify", &identify, nb::arg("step"), nb::arg("path"), nb::arg("text"),
        nb::arg("arguments"));
  m.def("simulate", &simulate, nb::arg("scenario").none(), nb::arg("seed").none(),
        nb::arg("mission").none(), nb::arg("duration_s").none(), nb::arg("time_us"));
  m.def("tune", &tune, nb::arg("log_path"), nb::arg("config").none(), nb::arg("channels"),
        nb::arg("keep_measurement"), nb::arg("lead"), nb::arg("warnings"));
}

}  // namespace jaia_aie::python
