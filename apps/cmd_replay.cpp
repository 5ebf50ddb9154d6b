// Scaffold: replaced by the replay component.
#include "commands.hpp"
#include "common/errors.hpp"

namespace jaia_aie::cli {

Command add_replay_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("replay", "(under construction)");
  return {app, [] () -> int { throw InputError("'replay' is not built yet"); }};
}

}  // namespace jaia_aie::cli
