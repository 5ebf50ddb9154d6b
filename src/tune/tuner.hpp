#pragma once
// `jaia-aie tune`: per channel, the noise (V1 diagonal, V2), the adaptive input estimator's
// settings (Rd with Rz = 1, the Rθ scale, λ, and the orders ne, nf from a small grid) and the
// augmented KF's q_u that maximise the predictive log-likelihood of the log's own measurements
// (tune/objective.hpp, docs/tuning.md). No ground truth is used.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/heading_offset.hpp"
#include "tune/nav_tuner.hpp"
#include "tune/tune_log.hpp"

namespace jaia_aie::tune {

/// Fewest measurements of a channel the tuner accepts: below this the AIE's start-up transient
/// (nf steps of zero Markov parameters, the RLS converging from θ = 0) dominates the objective.
/// 60 steps are 33 s at the default T: the BlueBoat's shortest published runs (45 s) tune.
inline constexpr std::int64_t kMinimumMeasurements = 60;
/// Below this tune warns that six continuous settings are poorly determined (109 s at T).
inline constexpr std::int64_t kWellDeterminedMeasurements = 200;

struct TuneOptions {
  std::vector<Channel> channels = {Channel::kSurge, Channel::kHeading};
  /// Also the navigation filter's process and sensor noise (after the channels, with their
  /// tuned settings; tune/nav_tuner.hpp).
  bool navigation = true;
  /// false: a log with fewer than kMinimumFixes fixes skips the navigation filter (and says so)
  /// instead of being an error (the CLI's default set; `--channels ...,nav` requires it).
  bool navigation_required = false;
  FixHoldout holdout;     ///< the fixes withheld from the navigation filter's fit
  bool progress = false;  ///< a progress line on stderr once the run takes more than a second
  /// The grid of orders searched (every pair ne × nf).
  std::vector<int> ne_grid = {1, 2, 3, 4};
  std::vector<int> nf_grid = {1, 2, 4, 8};
  int local_searches = 4;     ///< orders refined by a local search after the coarse grid
  int max_evaluations = 400;  ///< per local search
  /// Tune the surge channel on the speed over ground (surge.measurement = "sog") when the log
  /// has it, else on the fixes' difference along the heading ("gps_along_heading") instead of
  /// their distance: the distance between noisy fixes is biased (docs/tuning.md), and no
  /// objective without truth can remove a bias the model does not know.
  bool prefer_sog = true;
  /// The heading is known to be off the keel by an offset that could not be applied (a log from
  /// standard input, tune_file): its difference along the heading would be scaled by the
  /// offset's cosine, so the surge channel keeps "gps_difference".
  bool heading_off_keel = false;
  /// false: only the noise and q_u, by the augmented KF's likelihood (no AIE search).
  bool tune_aie = true;
  /// The AIE is scored on its predictions 1 to `aie_lead` steps ahead (tune/objective.hpp:
  /// score_aie_lead; docs/tuning.md, "The AIE's lead").
  int aie_lead = 2;
};

struct ChannelTuning {
  Channel channel = Channel::kSurge;
  std::int64_t measurements = 0;
  /// Mean log-likelihood per scored prediction (the AIE: each measurement predicted 1 to
  /// `aie_lead` steps ahead; the augmented KF: one step) of the AIE and of the augmented KF,
  /// with the base configuration and with the tuned one.
  double aie_before = 0.0, aie_after = 0.0, augkf_before = 0.0, augkf_after = 0.0;
  std::int64_t evaluations = 0;
};

struct TuneResult {
  Config config;  ///< the base configuration with the tuned channels' settings replaced
  std::vector<ChannelTuning> channels;
  std::optional<NavigationTuning> navigation;
  std::string navigation_skipped;  ///< why the navigation filter was not tuned, if it was not
  /// The heading offset found in the log (heading_offset.hpp), and whether `config` has it.
  std::optional<HeadingOffsetEstimate> heading_offset;
  bool heading_offset_applied = false;
  std::vector<std::string> warnings;  ///< e.g. a channel with few measurements
  std::string heading_offset_note;    ///< why it was not applied, if it was not
  std::int64_t evaluations = 0;
  double wall_time_s = 0.0;

  /// {"channels": {"surge": {"chosen": {...}, "objective": {...}, "evaluations"}, ...},
  ///  "navigation": {...} (when tuned), "evaluations", "wall_time_s"}
  nlohmann::json to_json() const;
};

/// What `jaia-aie tune -o` writes: the settings the tuning changed from `base`
/// (config_difference: never the model, the layout or anything it did not choose) and, under
/// kProvenanceKey, the log and `base.files` it came from. A fragment, not a complete
/// configuration, so that `-c BASE... -c TUNED` keeps what the base files set (an identified
/// model). Checked before it is returned: on top of `base` it gives `result.config` again.
nlohmann::json tuned_document(const TuneResult& result, const Config& base,
                              const std::string& log_path);

/// What `jaia-aie tune` and Python's `tune` do with a log file: read it, estimate the heading
/// offset (heading_offset.hpp) and, when it is at least kMinimumAppliedOffsetDeg and the log can
/// be read again (not "-"), read it again with the offset added to the base's; then tune().
TuneResult tune_file(const std::string& path, const Config& base, const TuneOptions& options,
                     LogReadOptions read_options);

/// Sets the channels and the navigation flag of `options` from a comma-separated list of
/// "surge", "heading" and "nav" (naming "nav" makes it required: too few fixes is then an
/// error). An empty list keeps the defaults: both channels, and the navigation filter when the
/// log has enough fixes. `option` names the list in errors (the command's "--channels",
/// Python's "channels").
void parse_channels(const std::string& list, const std::string& option, TuneOptions& options);

/// Tunes the channels of `options` on `log` (read with `base`); throws InputError when a channel
/// has fewer than kMinimumMeasurements measurements (or, with `navigation`, the log fewer than
/// kMinimumFixes fixes).
TuneResult tune(const TuneLog& log, const Config& base, const TuneOptions& options);

}  // namespace jaia_aie::tune
