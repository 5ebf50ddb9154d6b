// jaia-aie: filtered increments, estimated inputs and tracks from small-vehicle logs.
// Exit status (docs/cli.md): 0 success, 1 bad input or environment (a file that cannot be read
// or written, standard output included; memory exhausted), 2 usage, 3 an internal error (a bug).
#include <cstdio>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/errors.hpp"

namespace {

/// Output that never arrived is a failure (e.g. `> /dev/full`, a closed pipe): checked here,
/// once, after the command wrote everything, so that no command can forget it.
void flush_standard_output() {
  std::cout.flush();
  const bool ok = static_cast<bool>(std::cout) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (!ok) throw jaia_aie::InputError("standard output: write failed (disk full or closed pipe?)");
}

/// Parses the command line and runs the chosen command; `running` names it for the
/// out-of-memory message (std::bad_alloc is left to main, wherever it is thrown). A copy, since
/// the App dies with this frame; a subcommand's name fits the string's inline buffer.
int run_command_line(int argc, char** argv, std::string& running) {
  CLI::App app{
      "jaia-aie: adaptive input estimation for small marine vehicles.\n"
      "Filters GPS/compass logs with a Kalman filter fed by retrospective-cost adaptive input\n"
      "estimation, identifies surge and heading models, and simulates logs with ground truth.",
      "jaia-aie"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "jaia-aie " JAIA_AIE_VERSION);

  std::vector<jaia_aie::cli::Command> commands = {
      jaia_aie::cli::add_replay_command(app),   jaia_aie::cli::add_model_command(app),
      jaia_aie::cli::add_simulate_command(app), jaia_aie::cli::add_evaluate_command(app),
      jaia_aie::cli::add_identify_command(app), jaia_aie::cli::add_tune_command(app),
      jaia_aie::cli::add_report_command(app),   jaia_aie::cli::add_info_command(app),
      jaia_aie::cli::add_convert_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;  // usage errors: 2, like most Unix tools
  }

  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) {
        running = command.app->get_name();
        const int status = command.run();
        flush_standard_output();
        return status;
      }
    }
  } catch (const jaia_aie::InputError& error) {
    std::cerr << "jaia-aie: error: " << error.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    std::cerr << "jaia-aie: internal error: " << error.what() << '\n';
    return 3;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string running = "jaia-aie";
  try {
    return run_command_line(argc, argv, running);
  } catch (const std::bad_alloc&) {
    // The environment, not a bug: memory is bounded by the input's size (docs/cli.md), and this
    // input needs more than the process may have. Printed without allocating.
    std::cerr << "jaia-aie: error: out of memory while running '" << running
              << "' (the input needs more memory than this process may use: free memory, "
                 "ulimit -v)\n";
    return 1;
  }
}
