// `jaia-aie replay LOG.csv [-c CONFIG] [-o DIR] [--trace] [--stdout] [--every-sample] [--quiet]
// [--report]`:
// filtered increments, estimated inputs and reconstructed tracks from a log
// (src/replay/replay.hpp).
#include <unistd.h>

#include <iostream>

#include "commands.hpp"
#include "config/config.hpp"
#include "replay/replay.hpp"

namespace jaia_aie::cli {

Command add_replay_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "replay",
      "Replay a GPS/compass log through the AIE, the nominal-input KF and the augmented KF;\n"
      "write estimates.csv, summary.json and track.geojson");
  struct Flags {
    std::string log, output_dir;
    std::vector<std::string> configs;
    bool trace = false, to_stdout = false, quiet = false, every_sample = false, report = false;
  };
  auto flags = std::make_shared<Flags>();
  app->add_option("LOG", flags->log, kLogHelp)->required();
  app->add_option("-c,--config", flags->configs,
                  "JSON configuration (default: built-in); repeat to combine (later files "
                  "override earlier ones key by key)")
      ->allow_extra_args(false);
  app->add_option("-o,--output", flags->output_dir,
                  "Output directory (default: ./jaia-aie-out/<log name without extension>)");
  app->add_flag("--trace", flags->trace,
                "Add the AIE innovations z and coefficients theta to estimates.csv");
  app->add_flag("--stdout", flags->to_stdout,
                "Write estimates.csv to standard output (summary.json and track.geojson still go "
                "to the output directory)");
  app->add_flag("--every-sample", flags->every_sample,
                "Also write navigation_samples.csv: the navigation filter's forward and exact "
                "RTS-smoothed estimates at every sample time (costs a spill of the forward pass)");
  app->add_flag("-q,--quiet", flags->quiet, "No progress, warnings or closing line");
  app->add_flag("--report", flags->report,
                "Also write report.html, the interactive page of `jaia-aie report` (needs Python "
                "with bokeh and pandas, docs/report.md)")
      ->excludes("--stdout");
  return {app, [flags]() {
            const Config config = load_configs(flags->configs);
            ReplayOptions options;
            options.log_path = flags->log;
            options.output_dir = flags->output_dir;
            options.trace = flags->trace;
            options.every_sample = flags->every_sample;
            options.warnings = !flags->quiet;
            options.progress = !flags->quiet && ::isatty(STDERR_FILENO) == 1;
            if (flags->to_stdout) {
              std::ios::sync_with_stdio(false);
              options.estimates_stream = &std::cout;
            }
            const ReplayResult result = run_replay(config, options);
            // One line saying where the outputs went; on stderr when stdout carries the CSV.
            if (!flags->quiet)
              (flags->to_stdout ? std::cerr : std::cout)
                  << "jaia-aie: replay outputs in " << result.output_dir
                  << " (estimates.csv, summary.json, track.geojson"
                  << (flags->every_sample ? ", navigation_samples.csv" : "") << ")\n";
            return flags->report ? run_report({result.output_dir}, "", flags->quiet) : 0;
          }};
}

}  // namespace jaia_aie::cli
