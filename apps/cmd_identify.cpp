// Scaffold: replaced by the identify component.
#include "commands.hpp"
#include "common/errors.hpp"

namespace jaia_aie::cli {

Command add_identify_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("identify", "(under construction)");
  return {app, [] () -> int { throw InputError("'identify' is not built yet"); }};
}

}  // namespace jaia_aie::cli
