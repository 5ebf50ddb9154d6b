#pragma once
// Tuning the navigation filter (docs/tuning.md, "The navigation filter"): its process noise and
// its sensors' variances, by BOBYQA over log10 of each, maximising the navigation objective
// (tune/nav_objective.hpp: the innovations' log-likelihood plus the withheld fixes').
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "jaia_aie/navigation_sensors.hpp"
#include "tune/nav_objective.hpp"
#include "tune/search.hpp"
#include "tune/tune_log.hpp"

namespace jaia_aie::tune {

/// Fewest GPS fixes the navigation tuning accepts (with the default holdout, 50 withheld).
inline constexpr std::int64_t kMinimumFixes = 300;

/// The share of withheld fixes a choice keeps inside their 95 % regions (docs/tuning.md,
/// "Calibration"); a base below it must not get worse.
inline constexpr double kRequiredWithheldCoverage = 0.9;

/// One tuned setting of the navigation filter: its configuration key, the value the search
/// moves (a variance or a noise intensity: sd² for the sensors' standard deviations), read and
/// written through the configuration, and the log10 bounds of that value. A `floored` setting
/// (the yaw-rate noise q_r, derived from the vehicle's hardest turn: docs/navigation.md,
/// "Defaults") has its lower bound raised to that derived default (docs/tuning.md, "The
/// hard-turn floor").
struct NavigationParameter {
  std::string key;  ///< "navigation.process_noise.speed": the declared key (config_sections)
  double (*get)(const Config&);
  void (*set)(Config&, double);
  double low, high;
  bool floored = false;
};

/// The searched settings, one entry each (docs/tuning.md, "Search space").
const std::vector<NavigationParameter>& navigation_parameters();

/// How far a choice's score falls short of calibration against the base's (0: calibrated; each
/// point short pays in the search, docs/tuning.md "Calibration"): the withheld fixes and each
/// sensor's innovations inside their 95 % regions at kRequiredWithheldCoverage or the base's own
/// share, whichever is lower; and, for each sensor whose gate rejections replay would warn about
/// (too_many_rejections, replay/navigation_feed.hpp), their share beyond the base's or 1 %.
double navigation_shortfall(const NavigationScore& score, const NavigationScore& base);

/// The search box for `config` (log10 of each parameter's value): the table's bounds, with a
/// floored setting's lower bound at the library's default for the configured input source
/// (whatever `navigation.process_noise` says: the floor is the vehicle's, not the base's).
/// Within a log's steady stretches the likelihood prefers a yaw model too stiff for its turns.
ParameterSpace navigation_space(const Config& config);

struct NavigationTuning {
  std::int64_t fixes = 0, withheld_fixes = 0, scored = 0;
  /// Σ log-density per scored term (innovations and withheld fixes), base and tuned; and the
  /// withheld fixes' own mean.
  double before = 0.0, after = 0.0, withheld_before = 0.0, withheld_after = 0.0;
  /// The withheld fixes' share inside their predicted 95 % regions, base and chosen; whether the
  /// search's optimum was moved back towards the base to stay calibrated, or the base kept.
  double coverage_before = 1.0, coverage_after = 1.0;
  /// Each sensor's innovations inside their 95 % intervals (gps, heading, sog, cog), the same.
  std::array<double, kNavigationSensors> innovations_before{}, innovations_after{};
  bool backed_off = false, kept_base = false;
  std::int64_t evaluations = 0;
  nlohmann::json to_json(const Config& tuned) const;
};

/// Tunes `config.navigation` on `log` (the channels' settings as they are in `config`); throws
/// InputError when the log has fewer than kMinimumFixes fixes.
NavigationTuning tune_navigation(const TuneLog& log, Config& config, const FixHoldout& holdout,
                                 int max_evaluations, SearchProgress& progress);

}  // namespace jaia_aie::tune
