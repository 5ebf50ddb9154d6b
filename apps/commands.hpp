#pragma once
// Each subcommand of `jaia-aie` lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <functional>

namespace jaia_aie::cli {

/// A registered subcommand: `run` is called when `app` was selected on the command line and
/// returns the process exit status. Errors in the user's input are thrown as InputError.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_replay_command(CLI::App& parent);
Command add_model_command(CLI::App& parent);
Command add_simulate_command(CLI::App& parent);
Command add_evaluate_command(CLI::App& parent);
Command add_identify_command(CLI::App& parent);
Command add_tune_command(CLI::App& parent);
Command add_convert_command(CLI::App& parent);

}  // namespace jaia_aie::cli
