// `jaia-aie simulate`: a Jaiabot-like vehicle on the surface, its controllers and sensors,
// written as a log with ground truth (see src/sim/).
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::cli {

namespace {

struct SimulateOptions {
  std::string scenario_path;
  std::string seed;
  std::string mission;
  std::string duration;
  std::string output_path;
  bool time_us = false;
};

// Values are taken as text and checked here so that a bad value is an InputError (exit 1)
// with a message that names the option.
std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
    throw InputError("--seed: expected an integer in [0, 2^64), got '" + text + "'");
  }
  return value;
}

double parse_duration(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) ||
      !(value > 0.0)) {
    throw InputError("--duration: expected a number of seconds > 0, got '" + text + "'");
  }
  return value;
}

int run_simulate(const SimulateOptions& options) {
  sim::ScenarioOverrides overrides;
  if (!options.seed.empty()) {
    overrides.has_seed = true;
    overrides.seed = parse_seed(options.seed);
  }
  if (!options.mission.empty()) {
    overrides.has_mission = true;
    overrides.mission = sim::parse_mission(options.mission, "--mission");
  }
  if (!options.duration.empty()) {
    overrides.has_duration = true;
    overrides.duration_s = parse_duration(options.duration);
  }
  if (options.output_path.empty()) throw InputError("-o/--output: an output file is required");

  const sim::Scenario scenario = options.scenario_path.empty()
                                     ? sim::scenario_without_file(overrides)
                                     : sim::load_scenario(options.scenario_path, overrides);
  AtomicOutputFile output(options.output_path);
  sim::simulate_to_csv(
      scenario, options.time_us ? sim::TimeColumn::kUnixMicroseconds : sim::TimeColumn::kSeconds,
      output.stream());
  output.commit();
  return 0;
}

}  // namespace

Command add_simulate_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "simulate",
      "Simulate a Jaiabot-like vehicle (3-DOF dynamics, motor dead band and ramp, heading PID,\n"
      "current and wind, GPS and compass) and write a log with ground truth.");
  auto options = std::make_shared<SimulateOptions>();
  app->add_option("-c,--scenario", options->scenario_path,
                  "Scenario JSON overriding any parameter (keys and defaults: docs/simulator.md)");
  app->add_option("--seed", options->seed,
                  "Random seed (overrides the scenario's 'seed'; default 1)");
  app->add_option(
      "--mission", options->mission,
      "turns | straight | zigzag | survey | tank_step | yaw_ramp | legs (default turns)");
  app->add_option("--duration", options->duration,
                  "Simulated seconds (overrides 'duration_s'; default depends on the mission)");
  app->add_option("-o,--output", options->output_path, "Output CSV")->required();
  app->add_flag(
      "--time-us", options->time_us,
      "Write time_us (µs since the Unix epoch from 'start_unix_time_us') instead of time_s");
  return {app, [options]() -> int { return run_simulate(*options); }};
}

}  // namespace jaia_aie::cli
