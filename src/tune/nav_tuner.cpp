#include "tune/nav_tuner.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "config/config_sections.hpp"
#include "replay/navigation_feed.hpp"

namespace jaia_aie::tune {

namespace {

NavigationSettings<double> settings_of(const Config& c) { return navigation_settings(c); }

/// "navigation.KEY" of a field, its key declared once (config/navigation_parameters.cpp).
template <class T>
std::string key(T NavigationConfig::*member) {
  return "navigation." + config_sections::navigation_key(member);
}
/// "navigation.GROUP.KEY" of a field of a group (navigation.process_noise.speed).
template <class Group, class T>
std::string key(Group NavigationConfig::*group, T Group::*member) {
  return "navigation." + config_sections::navigation_key(group, member);
}

}  // namespace

// The bounds are physical ranges for a small marine vehicle and its sensors, wide around the
// documented defaults (docs/navigation.md): [log10 low, log10 high] of the searched value. q_r's
// upper bound is a decade above its default 0.1 (the default was 0.01 when the bounds were set).
const std::vector<NavigationParameter>& navigation_parameters() {
  static const std::vector<NavigationParameter> parameters = {
      // q_U [m²/s³] from 0.01: a 1σ speed change of 0.5 m/s in 25 s, slower than any small
      // boat's response to its throttle. Below it the likelihood traded the speed's calibration
      // for the current's (0.0003 chosen: truth inside the smoothed speed's 95 % 0.84 -> 0.08).
      {key(&NavigationConfig::process_noise, &ProcessNoiseConfig::speed),
       [](const Config& c) { return settings_of(c).speed.process_noise; },
       [](Config& c, double v) { c.navigation.process_noise.speed = v; }, -2.0, 0.0, false},
      {key(&NavigationConfig::process_noise, &ProcessNoiseConfig::yaw),  // q_r [rad²/s³]
       [](const Config& c) { return settings_of(c).yaw.process_noise; },
       [](Config& c, double v) { c.navigation.process_noise.yaw = v; }, -7.0, 0.0, true},
      {key(&NavigationConfig::process_noise, &ProcessNoiseConfig::heading),  // q_ψ [rad²/s]
       [](const Config& c) { return settings_of(c).heading_noise; },
       [](Config& c, double v) { c.navigation.process_noise.heading = v; }, -10.0, -3.0, false},
      {key(&NavigationConfig::process_noise, &ProcessNoiseConfig::current),  // q_c [m²/s³]
       [](const Config& c) { return settings_of(c).current_noise; },
       [](Config& c, double v) { c.navigation.process_noise.current = v; }, -10.0, -2.0, false},
      {key(&NavigationConfig::gps_sd_m),  // searched as the variance [m²]: 0.1 m … 20 m
       [](const Config& c) { return std::pow(fix_sd_m(c.navigation), 2); },
       [](Config& c, double v) { c.navigation.gps_sd_m = std::sqrt(v); }, -2.0, 2.6, false},
      {key(&NavigationConfig::heading_sd_deg),  // [deg²]: 0.1° … 20°
       [](const Config& c) { return std::pow(compass_sd_deg(c.navigation), 2); },
       [](Config& c, double v) { c.navigation.heading_sd_deg = std::sqrt(v); }, -2.0, 2.6, false},
      {key(&NavigationConfig::sog_sd_mps),  // [(m/s)²]: 0.003 … 1 m/s (also the COG's σ_v)
       [](const Config& c) { return c.navigation.sog_sd_mps * c.navigation.sog_sd_mps; },
       [](Config& c, double v) { c.navigation.sog_sd_mps = std::sqrt(v); }, -5.0, 0.0, false},
  };
  return parameters;
}

double navigation_shortfall(const NavigationScore& score, const NavigationScore& base) {
  double missing = 0.0;
  for (int slot = 0; slot <= NavigationScore::kWithheld; ++slot)
    missing += std::max(
        0.0, std::min(kRequiredWithheldCoverage, base.coverage(slot)) - score.coverage(slot));
  // Gate rejections replay would warn about (too_many_rejections), beyond the base's own share:
  // inside the 90 % coverage a choice could still have 1 in 15 compass readings rejected.
  for (int slot = 0; slot < NavigationScore::kWithheld; ++slot) {
    const auto i = static_cast<std::size_t>(slot);
    if (!too_many_rejections(score.rejected[i], score.terms[i])) continue;
    const auto share = [&](const NavigationScore& s) {
      return s.terms[i] > 0 ? static_cast<double>(s.rejected[i]) / static_cast<double>(s.terms[i])
                            : 0.0;
    };
    missing += std::max(0.0, share(score) - std::max(kRejectedShareHigh, share(base)));
  }
  return missing;
}

ParameterSpace navigation_space(const Config& config) {
  Config derived = config;  // the library's default for the configured input source
  derived.navigation.process_noise.yaw.reset();
  ParameterSpace space;
  for (const NavigationParameter& p : navigation_parameters()) {
    double low = p.low;
    if (p.floored) low = std::max(low, std::log10(p.get(derived)));
    space.lower.push_back(low);
    space.upper.push_back(p.high);
  }
  return space;
}

namespace {

/// −(Σ log-density) per scored term of the base: a fixed divisor, so that a setting cannot gain
/// by making the filter skip measurements (a skipped SOG or COG loses its term).
double cost_of(const NavigationScore& s, double divisor) {
  if (s.diverged || s.total_terms() == 0) return kDivergedCost;
  return -s.total() / divisor;
}

double withheld_mean(const NavigationScore& s) {
  const auto n = s.terms[NavigationScore::kWithheld];
  return n > 0 ? s.log_likelihood[NavigationScore::kWithheld] / static_cast<double>(n) : 0.0;
}

std::vector<double> coordinates(const Config& c, const ParameterSpace& space) {
  std::vector<double> x;
  const auto& parameters = navigation_parameters();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const double v = parameters[i].get(c);
    x.push_back(
        std::clamp(v > 0.0 ? std::log10(v) : space.lower[i], space.lower[i], space.upper[i]));
  }
  return x;
}

void set_coordinates(const std::vector<double>& x, Config& c) {
  const auto& parameters = navigation_parameters();
  for (std::size_t i = 0; i < parameters.size(); ++i) parameters[i].set(c, std::pow(10.0, x[i]));
}

/// The likelihood alone can buy sharpness with overconfidence (a process noise two decades low
/// that leaves withheld fixes outside their 95 % regions). Each point short of the required
/// coverage pays kCoveragePenalty per unit of coverage missing (10 % short: 5 per scored term,
/// more than any gain in log-likelihood the search has found on a log).
constexpr double kCoveragePenalty = 50.0;

bool calibrated(const NavigationScore& tuned, const NavigationScore& base) {
  return !tuned.diverged && navigation_shortfall(tuned, base) == 0.0 &&
         withheld_mean(tuned) >= withheld_mean(base);
}

}  // namespace

NavigationTuning tune_navigation(const TuneLog& log, Config& config, const FixHoldout& holdout,
                                 int max_evaluations, SearchProgress& progress) {
  const NavigationSeries series = navigation_series(log, config);
  if (series.fixes < kMinimumFixes)
    throw InputError(log.summary.file + ": only " + std::to_string(series.fixes) +
                     " GPS fixes; tuning the navigation filter needs at least " +
                     std::to_string(kMinimumFixes));
  progress.set_stage("nav: noise (navigation filter)");
  NavigationTuning report;
  report.fixes = series.fixes;
  const std::int64_t evaluations_before = progress.evaluations();
  const NavigationScore base = score_navigation(config, series, holdout);
  report.withheld_fixes = base.terms[NavigationScore::kWithheld];
  report.scored = std::max<std::int64_t>(base.total_terms(), 1);
  const double divisor = static_cast<double>(report.scored);
  report.before = base.diverged ? -kDivergedCost : base.total() / divisor;
  report.withheld_before = withheld_mean(base);
  progress.count(cost_of(base, divisor));

  const ParameterSpace space = navigation_space(config);
  const CostFunction cost = [&](const std::vector<double>& x) {
    Config c = config;
    set_coordinates(x, c);
    double value = kDivergedCost;
    try {
      const NavigationScore score = score_navigation(c, series, holdout);
      value = cost_of(score, divisor);
      if (value < kDivergedCost) value += kCoveragePenalty * navigation_shortfall(score, base);
    } catch (const std::invalid_argument&) {
      // Settings the filter rejects.
    }
    progress.count(value);
    return value;
  };
  Minimum m = minimize(cost, coordinates(config, space), space, max_evaluations);
  // A restart from the first result with a fresh quadratic model: BOBYQA's first model, built
  // from steps of a decade, often stops short in seven dimensions.
  const Minimum again = minimize(cost, m.x, space, max_evaluations);
  if (again.cost < m.cost) m = again;
  Config tuned = config;
  set_coordinates(m.x, tuned);
  NavigationScore after = score_navigation(tuned, series, holdout);
  // The search keeps the best point it saw, the start included, so the result is never worse
  // than the start: the base clamped into the box. A base below the hard-turn floor can score
  // higher than any admissible point; the floor wins then (the JSON's "after" < "before").
  // A choice that is not calibrated (calibrated()) moves back towards the base, in log space,
  // until it is; the base itself when nothing between is.
  const std::vector<double> from = coordinates(config, space);
  for (double share = 0.5; !calibrated(after, base) && share > 0.01; share *= 0.5) {
    std::vector<double> x = from;
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += share * (m.x[i] - from[i]);
    tuned = config;
    set_coordinates(x, tuned);
    after = score_navigation(tuned, series, holdout);
    report.backed_off = true;
  }
  report.coverage_before = base.withheld_coverage();
  const bool accepted = calibrated(after, base);
  if (!accepted) after = base;
  for (int sensor = 0; sensor < kNavigationSensors; ++sensor) {
    report.innovations_before[static_cast<std::size_t>(sensor)] = base.coverage(sensor);
    report.innovations_after[static_cast<std::size_t>(sensor)] = after.coverage(sensor);
  }
  if (accepted) {
    config = tuned;
    report.after = after.total() / divisor;
    report.withheld_after = withheld_mean(after);
    report.coverage_after = after.withheld_coverage();
  } else {
    report.kept_base = true;
    report.after = report.before;
    report.withheld_after = report.withheld_before;
    report.coverage_after = report.coverage_before;
  }
  report.evaluations = progress.evaluations() - evaluations_before;
  return report;
}

nlohmann::json NavigationTuning::to_json(const Config& tuned) const {
  // The noise the filter runs with, the configuration's nulls resolved.
  const nlohmann::json chosen = navigation_noise_json(tuned.navigation, navigation_settings(tuned));
  nlohmann::json innovations = nlohmann::json::object();
  for (int sensor = 0; sensor < kNavigationSensors; ++sensor) {
    const auto i = static_cast<std::size_t>(sensor);
    innovations[kNavigationSensorNames[i]] = {{"before", innovations_before[i]},
                                              {"after", innovations_after[i]}};
  }
  return {{"chosen", chosen},
          {"objective",
           {{"unit", "log-likelihood per scored innovation or withheld fix"},
            {"navigation", {{"before", before}, {"after", after}}},
            {"withheld_fixes", {{"before", withheld_before}, {"after", withheld_after}}}}},
          {"withheld_coverage_95",
           {{"before", coverage_before},
            {"after", coverage_after},
            {"required", kRequiredWithheldCoverage},
            {"backed_off", backed_off},
            {"kept_base", kept_base},
            {"innovations", innovations}}},
          {"fixes", fixes},
          {"withheld_fixes", withheld_fixes},
          {"scored", scored},
          {"evaluations", evaluations}};
}

}  // namespace jaia_aie::tune
