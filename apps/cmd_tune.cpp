// `jaia-aie tune LOG.csv [-c BASE.json]... -o TUNED.json [--channels surge,heading,nav] [--json]
// [--quiet]`: every channel's noise, AIE and augmented-KF settings and the navigation filter's
// noise from the log's own measurements (src/tune/tuner.hpp, docs/tuning.md).
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "common/number_format.hpp"
#include "config/config.hpp"
#include "tune/tuner.hpp"

namespace jaia_aie::cli {

namespace {

struct TuneFlags {
  std::string log, output, channels;
  std::vector<std::string> configs;
  bool json = false, quiet = false, keep_measurement = false;
  int lead = tune::TuneOptions{}.aie_lead;
  std::vector<int> holdout = {tune::FixHoldout{}.block, tune::FixHoldout{}.period};
};

std::string one_decimal(double value) {
  std::string out;
  append_fixed(out, value, 1);
  return out;
}

/// The one-line-per-channel summary on stdout (without --json).
void print_tune_summary(const tune::TuneResult& result, const std::string& output) {
  for (const tune::ChannelTuning& t : result.channels) {
    std::cout << channel_name(t.channel);
    // The measurement tune switched to (docs/tuning.md, "The surge measurement").
    if (t.channel == Channel::kSurge)
      std::cout << " (" << surge_measurement_name(result.config.surge.measurement) << ')';
    std::cout << ": AIE log-likelihood per scored prediction " << t.aie_before << " -> "
              << t.aie_after << ", augmented KF " << t.augkf_before << " -> " << t.augkf_after
              << '\n';
  }
  if (!result.navigation_skipped.empty())
    std::cout << "nav: not tuned: " << result.navigation_skipped << '\n';
  if (result.navigation)
    std::cout << "nav: log-likelihood per scored term " << result.navigation->before << " -> "
              << result.navigation->after << " (withheld fixes "
              << result.navigation->withheld_before << " -> " << result.navigation->withheld_after
              << ")\n";

  std::cout << "jaia-aie: tuned settings in " << output << " (" << result.evaluations
            << " evaluations, " << result.wall_time_s << " s)\n";
}

/// The navigation filter's calibration on the withheld fixes, on stderr (also with --json).
void report_coverage(const tune::TuneResult& result, bool quiet) {
  if (!result.navigation || quiet) return;
  std::cerr << "jaia-aie: nav: withheld fixes inside their 95 % regions "
            << one_decimal(100.0 * result.navigation->coverage_before) << " % -> "
            << one_decimal(100.0 * result.navigation->coverage_after) << " % (required "
            << one_decimal(100.0 * tune::kRequiredWithheldCoverage) << " %)"
            << (result.navigation->kept_base    ? "; the base kept: no calibrated choice"
                : result.navigation->backed_off ? "; moved back towards the base to stay calibrated"
                                                : "")
            << '\n';
}

int run_tune(const TuneFlags& flags) {
  const Config base = load_configs(flags.configs);
  tune::TuneOptions options;
  // Default: both channels, and the navigation filter if the log has enough fixes.
  tune::parse_channels(flags.channels, "--channels", options);
  options.progress = !flags.quiet && ::isatty(STDERR_FILENO) == 1;  // no \r lines in a log
  options.aie_lead = flags.lead;
  options.prefer_sog = !flags.keep_measurement;
  if (flags.holdout[0] < 0 || flags.holdout[1] < 1 || flags.holdout[0] >= flags.holdout[1])
    throw InputError("--holdout: expected BLOCK,PERIOD with 0 <= BLOCK < PERIOD");
  options.holdout = {flags.holdout[0], flags.holdout[1]};
  LogReadOptions read_options;
  read_options.warnings = !flags.quiet;
  read_options.progress = !flags.quiet && ::isatty(STDERR_FILENO) == 1;
  check_output_path(flags.output);  // before the minutes of tuning, not after
  const tune::TuneResult result = tune::tune_file(flags.log, base, options, read_options);
  if (!flags.quiet && result.heading_offset)
    std::cerr << "jaia-aie: heading offset (course - heading under way) "
              << one_decimal(result.heading_offset->offset_deg) << " deg from "
              << result.heading_offset->samples << " samples"
              << (result.heading_offset_applied ? ": written as navigation.heading_offset_deg"
                                                : ": not written, ")
              << result.heading_offset_note << '\n';
  // What tune chose and from which inputs, not a complete configuration: `-c BASE -c TUNED`
  // keeps the base files' settings (an identified model).
  const nlohmann::json tuned = tune::tuned_document(result, base, flags.log);
  write_file_atomically(flags.output, dump_json(tuned, 2) + "\n");
  if (!flags.quiet) print_warnings(result.warnings);
  report_coverage(result, flags.quiet);
  if (flags.json) {
    std::cout << dump_json(result.to_json(), 2) << '\n';
  } else {
    print_tune_summary(result, flags.output);
  }
  return 0;
}

}  // namespace

Command add_tune_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "tune",
      "Choose each channel's noise, AIE and augmented-KF settings and the navigation filter's\n"
      "noise from a log's own measurements (maximum predictive likelihood of the innovations and\n"
      "of withheld GPS fixes; no ground truth) and write the settings chosen, to apply after\n"
      "the base: -c BASE.json -c TUNED.json");
  auto flags = std::make_shared<TuneFlags>();
  app->add_option("LOG", flags->log, kLogHelp)->required();
  app->add_option("-c,--config", flags->configs,
                  "Base JSON configuration; repeat to combine (later files override earlier ones "
                  "key by key)")
      ->allow_extra_args(false);
  app->add_option("-o,--output", flags->output,
                  "The settings tune chose and its inputs (JSON; apply after the -c files it was "
                  "tuned with)")
      ->required();
  app->add_option(
      "--channels", flags->channels,
      "What to tune: surge, heading, nav (the navigation filter); default all three, nav only "
      "if the log has 300 fixes or more");
  app->add_flag("--json", flags->json,
                "Print the chosen values, the objective before and after, the evaluations and "
                "the wall time as JSON");
  app->add_flag("--keep-measurement", flags->keep_measurement,
                "Keep the configured surge measurement (default: switch to 'sog' when the log has "
                "sog_mps, else from 'gps_difference' to 'gps_along_heading'; docs/tuning.md)");
  app->add_option("--lead", flags->lead,
                  "The AIE is scored on its predictions 1 to L steps ahead (docs/tuning.md; "
                  "default " +
                      std::to_string(tune::TuneOptions{}.aie_lead) + "; 1: the next step only)")
      ->check(CLI::Range(1, 20));
  app->add_option("--holdout", flags->holdout,
                  "GPS fixes withheld from the navigation filter's fit: BLOCK,PERIOD = blocks of "
                  "BLOCK consecutive fixes in every PERIOD (default 10,60; 0,1 = none)")
      ->delimiter(',')
      ->expected(2);
  app->add_flag("-q,--quiet", flags->quiet, "No progress and no warnings on stderr");
  return {app, [flags]() { return run_tune(*flags); }};
}

}  // namespace jaia_aie::cli
