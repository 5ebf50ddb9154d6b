// `jaia-aie evaluate LOG [-c CONFIG] [--json] [--compare-measurements]`: RMS errors of the
// measurements and of every estimator against a simulated log's ground truth; with `--withhold`
// against the log's own hidden fixes (replay/withhold.hpp).
#include <unistd.h>

#include <iostream>

#include "commands.hpp"
#include "common/json_text.hpp"
#include "config/config.hpp"
#include "replay/replay.hpp"
#include "replay/results_order.hpp"
#include "replay/withhold.hpp"

namespace jaia_aie::cli {

Command add_evaluate_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "evaluate",
      "Replay a log with ground-truth columns in memory and print RMS errors of the\n"
      "measurements, AIE, nominal-input KF and augmented KF against the truth");
  struct Flags {
    std::string log;
    std::vector<std::string> configs;
    bool json = false, compare = false, quiet = false;
    bool withhold = false;
    std::vector<double> blocks;
  };
  auto flags = std::make_shared<Flags>();
  app->add_option("LOG", flags->log,
                  std::string(kLogHelp) +
                      ". Scored against its true_* columns, or with --withhold against its own "
                      "hidden fixes")
      ->required();
  app->add_option("-c,--config", flags->configs,
                  "JSON configuration (default: built-in); repeat to combine (later files "
                  "override earlier ones key by key)")
      ->allow_extra_args(false);
  app->add_flag("--json", flags->json, "Print JSON instead of a table");
  app->add_flag("--compare-measurements", flags->compare,
                "Evaluate both surge measurements (gps_difference and sog) in one pass");
  app->add_flag("--withhold", flags->withhold,
                "Evaluate without truth: hide GPS fixes in blocks and score the forward filter, "
                "the smoother and the straight-line interpolation against them; also each "
                "sensor's mean NIS and each input estimate's correlation with its command");
  app->add_option("--withhold-blocks", flags->blocks,
                  "With --withhold: BLOCK_S,PERIOD_S = hide BLOCK_S seconds of fixes in every "
                  "PERIOD_S (default 10,60)")
      ->delimiter(',')
      ->expected(2);
  app->add_flag("-q,--quiet", flags->quiet, "No progress and no warnings on stderr");
  return {app, [flags]() {
            const Config config = load_configs(flags->configs);
            if (flags->withhold) {
              if (flags->compare)
                throw InputError(
                    "--compare-measurements: not with --withhold, which scores the "
                    "configuration's surge measurement alone");
              WithholdOptions withhold;
              withhold.log_path = flags->log;
              if (flags->blocks.size() == 2) {
                withhold.block_s = flags->blocks[0];
                withhold.period_s = flags->blocks[1];
              }
              withhold.warnings = !flags->quiet;
              withhold.progress = !flags->quiet && ::isatty(STDERR_FILENO) == 1;
              const WithholdResult result = run_withheld_evaluation(config, withhold);
              std::cout << (flags->json ? result.json.dump(2) + "\n" : result.table);
              return 0;
            }
            if (!flags->blocks.empty()) throw InputError("--withhold-blocks: needs --withhold");
            EvaluateOptions options;
            options.log_path = flags->log;
            options.compare_measurements = flags->compare;
            options.warnings = !flags->quiet;
            options.progress = !flags->quiet && ::isatty(STDERR_FILENO) == 1;
            const EvaluateResult result = run_evaluate(config, options);
            if (flags->json)
              std::cout << results_json_text(result.json) << '\n';
            else
              std::cout << result.table;
            return 0;
          }};
}

}  // namespace jaia_aie::cli
