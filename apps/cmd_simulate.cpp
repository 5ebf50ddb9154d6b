// Scaffold: replaced by the simulate component.
#include "commands.hpp"
#include "common/errors.hpp"

namespace jaia_aie::cli {

Command add_simulate_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("simulate", "(under construction)");
  return {app, [] () -> int { throw InputError("'simulate' is not built yet"); }};
}

}  // namespace jaia_aie::cli
