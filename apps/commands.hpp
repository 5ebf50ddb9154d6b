#pragma once
// Each subcommand of `jaia-aie` lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace jaia_aie::cli {

/// The help of the LOG argument, the same for every subcommand that reads a log: the formats of
/// docs/formats.md, recognised by content.
inline constexpr const char* kLogHelp =
    "Log: CSV (native, Jaia Data Vision export or mapped columns), goby HDF5, NMEA 0183, PX4 ULog "
    "or ArduPilot DataFlash, told by its content (docs/formats.md); '-' = stdin (not HDF5)";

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
Command add_report_command(CLI::App& parent);

/// Writes report.html into each directory (and, with several or a `fleet` path, the fleet page)
/// by running the Python package jaia_aie_report (apps/cmd_report.cpp); its exit status.
int run_report(const std::vector<std::string>& directories, const std::string& fleet, bool quiet);
Command add_info_command(CLI::App& parent);
Command add_convert_command(CLI::App& parent);

}  // namespace jaia_aie::cli
