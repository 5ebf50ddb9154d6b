// Scaffold: replaced by the model component.
#include "commands.hpp"
#include "common/errors.hpp"

namespace jaia_aie::cli {

Command add_model_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("model", "(under construction)");
  return {app, [] () -> int { throw InputError("'model' is not built yet"); }};
}

}  // namespace jaia_aie::cli
