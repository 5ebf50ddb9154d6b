// Scaffold: replaced by the evaluate component.
#include "commands.hpp"
#include "common/errors.hpp"

namespace jaia_aie::cli {

Command add_evaluate_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("evaluate", "(under construction)");
  return {app, [] () -> int { throw InputError("'evaluate' is not built yet"); }};
}

}  // namespace jaia_aie::cli
