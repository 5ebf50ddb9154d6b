// `jaia-aie model [-c CONFIG]`: the discrete models a configuration produces, without a log.
#include <iostream>

#include "commands.hpp"
#include "common/json_text.hpp"
#include "config/config.hpp"

namespace jaia_aie::cli {

Command add_model_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "model", "Print the discrete surge and heading models (A, B, C) of a configuration");
  auto config_paths = std::make_shared<std::vector<std::string>>();
  auto print_config = std::make_shared<bool>(false);
  app->add_option("-c,--config", *config_paths,
                  "JSON configuration (default: built-in); repeat to combine (later files "
                  "override earlier ones key by key)")
      ->allow_extra_args(false);
  app->add_flag("--effective-config", *print_config,
                "Print the effective configuration instead, every key with defaults filled in "
                "(a file that -c accepts)");
  // Hidden: the docs' table of a section's declared parameters (scripts/config_table.py).
  auto table_section = std::make_shared<std::string>();
  app->add_option("--config-table", *table_section, "docs/configuration.md's table of SECTION")
      ->group("");
  return {app, [config_paths, print_config, table_section]() {
            if (!table_section->empty()) {
              std::cout << config_table(*table_section);
              return 0;
            }
            const Config config = load_configs(*config_paths);
            std::cout << dump_json(*print_config ? to_json(config) : models_json(config), 2)
                      << '\n';
            return 0;
          }};
}

}  // namespace jaia_aie::cli
