#include "tune/tuner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "tune/objective.hpp"
#include "tune/parameters.hpp"
#include "tune/search.hpp"

namespace jaia_aie::tune {

namespace {

// A duration for a message, to the millisecond (60 × 0.546 prints 32.76, not 32.760000000000005).
std::string seconds_of_log(std::int64_t steps, double step_s) {
  std::string text;
  append_fixed(text, static_cast<double>(steps) * step_s, 3);
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

/// One channel's search: the series, the scales and the counted objective.
class ChannelSearch {
 public:
  ChannelSearch(const ChannelSeries& series, double step_s, int aie_lead, SearchProgress& progress)
      : series_(series), step_s_(step_s), aie_lead_(aie_lead), progress_(progress) {}

  /// −(mean log-likelihood) of `filter` with `c`; kDivergedCost if it diverges or is rejected.
  double cost(const ChannelConfig& c, Estimator filter) {
    double value = kDivergedCost;
    try {
      const Score s = filter == kAie ? score_aie_lead(c, step_s_, series_, aie_lead_)
                                     : score_channel(c, step_s_, filter, series_);
      if (!s.diverged && s.terms > 0) value = -s.mean();
    } catch (const std::invalid_argument&) {
      // Settings the filter rejects (e.g. a covariance that is not positive definite).
    }
    progress_.count(value);
    return value;
  }

  /// `start` with `space`'s parameters minimising `filter`'s cost from `start`'s values.
  std::pair<ChannelConfig, double> refine(const ChannelConfig& start, const ParameterSpace& space,
                                          Estimator filter, int max_evaluations) {
    const CostFunction f = [&](const std::vector<double>& x) {
      ChannelConfig c = start;
      space.apply(x, c);
      return cost(c, filter);
    };
    const Minimum m = minimize(f, space.coordinates(start), space, max_evaluations);
    ChannelConfig best = start;
    space.apply(m.x, best);
    return {best, m.cost};
  }

 private:
  const ChannelSeries& series_;
  double step_s_;
  int aie_lead_;
  SearchProgress& progress_;
};

/// `c` with orders (ne, nf) and Rθ resized, keeping its scale.
ChannelConfig with_orders(ChannelConfig c, int ne, int nf) {
  const double scale = c.aie.Rtheta(0, 0);
  c.aie.ne = ne;
  c.aie.nf = nf;
  const int n = 2 * ne + 1;
  c.aie.Rtheta = AieSettings<double>::ThetaMatrix::Identity(n, n) * scale;
  return c;
}

struct Candidate {
  ChannelConfig config;
  double cost;
};

/// The AIE stage: a coarse grid over the orders and (Rd, Rθ), then local searches over the
/// noise and the AIE's continuous settings from the best few points (and from the base).
ChannelConfig tune_aie(ChannelSearch& search, const ChannelConfig& start, const ChannelConfig& base,
                       const DataScales& scales, const TuneOptions& options,
                       SearchProgress& progress) {
  const ParameterSpace coarse = make_space({Parameter::kRd, Parameter::kRtheta}, scales);
  const ParameterSpace fine =
      make_space({Parameter::kV1Position, Parameter::kV1Velocity, Parameter::kV2, Parameter::kRd,
                  Parameter::kRtheta, Parameter::kForgetting},
                 scales);
  // Noise regimes to start from: the augmented KF's, one that follows the measurements (large
  // rate noise, small V2) and one that trusts the model (the reverse). The likelihood of a short
  // log can have a local maximum in each.
  const double rate_scale = parameter_scale(Parameter::kV1Velocity, scales);
  const double variance = scales.measurement_variance;
  std::vector<ChannelConfig> regimes = {start, start, start};
  regimes[1].noise.V1(1, 1) = rate_scale;
  regimes[1].noise.V2 = 0.3 * variance;
  regimes[2].noise.V1(1, 1) = 1e-4 * rate_scale;
  regimes[2].noise.V2 = variance;
  std::vector<Candidate> candidates;
  for (int ne : options.ne_grid) {
    for (int nf : options.nf_grid) {
      progress.set_stage(std::string(channel_name(start.channel)) +
                         ": aie grid ne=" + std::to_string(ne) + " nf=" + std::to_string(nf));
      for (const ChannelConfig& noise : regimes) {
        Candidate best{noise, kDivergedCost};
        // Three points per bound box of each: its quarter, middle and three quarters.
        for (double rd : {0.25, 0.5, 0.75}) {
          for (double rt : {0.25, 0.5, 0.75}) {
            ChannelConfig c = with_orders(noise, ne, nf);
            coarse.apply({coarse.lower[0] + rd * (coarse.upper[0] - coarse.lower[0]),
                          coarse.lower[1] + rt * (coarse.upper[1] - coarse.lower[1])},
                         c);
            const double value = search.cost(c, kAie);
            if (value < best.cost) best = {c, value};
          }
        }
        candidates.push_back(best);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  if (static_cast<int>(candidates.size()) > options.local_searches)
    candidates.resize(static_cast<std::size_t>(options.local_searches));
  // The base's own AIE settings with the tuned noise are a start too: the result is never worse
  // than them in the objective.
  ChannelConfig from_base = base;
  from_base.noise = start.noise;
  from_base.V2_given = true;
  candidates.push_back({from_base, search.cost(from_base, kAie)});
  Candidate best{base, search.cost(base, kAie)};
  for (const Candidate& c : candidates) {
    progress.set_stage(std::string(channel_name(start.channel)) + ": aie local ne=" +
                       std::to_string(c.config.aie.ne) + " nf=" + std::to_string(c.config.aie.nf));
    auto [config, cost] = search.refine(c.config, fine, kAie, options.max_evaluations);
    if (cost < best.cost) best = {config, cost};
  }
  return best.config;
}

/// The noise scales follow the increments' spread: increments that hardly vary (a boat that never
/// moves or turns) would scale the noise to nothing (10⁻²⁹⁸), so tune refuses them. The floors are
/// below any sensor's noise per step: 5 mm of path (an RTK fix), 0.01° of heading.
void refuse_without_motion(const std::string& file, Channel channel, const ChannelSeries& series) {
  double sum = 0.0, sum_squares = 0.0;
  std::int64_t n = 0;
  for (double y : series.measured) {
    if (!std::isfinite(y)) continue;
    sum += y;
    sum_squares += y * y;
    ++n;
  }
  const double mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const double sd =
      n > 1 ? std::sqrt(std::max(sum_squares / static_cast<double>(n) - mean * mean, 0.0)) : 0.0;
  const bool surge = channel == Channel::kSurge;
  const double floor = surge ? 0.005 : 0.01 * kRadiansPerDegree;
  if (sd >= floor) return;
  std::string measured;  // a digit or two past the floor's: enough to compare, not 17
  append_fixed(measured, surge ? sd : sd / kRadiansPerDegree, surge ? 4 : 3);
  throw InputError(file + ": the " + channel_name(channel) + " increments hardly vary (sd " +
                   measured + (surge ? " m" : "°") + " per step, below " +
                   (surge ? "0.005 m" : "0.01°") + "): the vehicle " +
                   (surge ? "never moves" : "never turns") +
                   " in this log, and noise cannot be tuned without motion; choose other channels "
                   "with --channels");
}

}  // namespace

void parse_channels(const std::string& list, const std::string& option, TuneOptions& options) {
  if (list.empty()) return;
  options.channels.clear();
  options.navigation = false;
  std::stringstream names(list);
  std::string name;
  while (std::getline(names, name, ',')) {
    if (name == "surge") {
      options.channels.push_back(Channel::kSurge);
    } else if (name == "heading") {
      options.channels.push_back(Channel::kHeading);
    } else if (name == "nav") {
      options.navigation = options.navigation_required = true;
    } else {
      throw InputError(option + ": '" + name + "': expected surge, heading, nav");
    }
  }
  if (options.channels.empty() && !options.navigation)
    throw InputError(option + ": expected one or more of surge, heading, nav");
}

TuneResult tune(const TuneLog& log, const Config& configured, const TuneOptions& options) {
  SearchProgress progress(options.progress);
  // Under "auto", the measurement the log chose as it was read (SurgeMeasurementChoice): the
  // tuned noise is that of one measurement, so the written settings name it.
  const Config base = configured.surge.measurement_from_log
                          ? with_surge_measurement(configured, log.summary.surge_measurement)
                          : configured;
  TuneResult result;
  result.config = base;
  // SOG when the log has it as data: a sog_mps column left empty (a converted log) is none, and
  // so is one that covers fewer steps than the GPS differences do.
  const std::int64_t sog_steps =
      channel_series(log, Channel::kSurge, SurgeMeasurement::kSog).measurements;
  const std::int64_t gps_steps =
      channel_series(log, Channel::kSurge, SurgeMeasurement::kGpsDifference).measurements;
  // Without SOG, the fixes' difference along the heading rather than their distance: the
  // distance is biased upwards by fix noise and signed only once TravelDirection has seen 0.6 m
  // of path, so a slow boat going astern reads ahead (docs/tuning.md, "The surge measurement").
  // Not with a heading off the keel that could not be applied (its cosine would scale the part
  // along it): then the distance, even where "auto" took the part along the heading.
  const bool tunes_surge = std::find(options.channels.begin(), options.channels.end(),
                                     Channel::kSurge) != options.channels.end();
  if (options.prefer_sog && tunes_surge) {
    if (sog_steps >= kMinimumMeasurements && sog_steps >= gps_steps / 2)
      result.config = with_surge_measurement(base, SurgeMeasurement::kSog);
    else if (base.surge.measurement == SurgeMeasurement::kGpsDifference &&
             !options.heading_off_keel)
      result.config = with_surge_measurement(base, SurgeMeasurement::kGpsAlongHeading);
    else if (base.surge.measurement == SurgeMeasurement::kGpsAlongHeading &&
             configured.surge.measurement_from_log && options.heading_off_keel)
      result.config = with_surge_measurement(base, SurgeMeasurement::kGpsDifference);
  }
  for (Channel channel : options.channels) {
    const ChannelSeries series = channel_series(log, channel, result.config.surge.measurement);
    if (series.measurements < kMinimumMeasurements) {
      throw InputError(log.summary.file + ": only " + std::to_string(series.measurements) +
                       " grid steps with a " + channel_name(channel) +
                       " measurement; tune needs at least " + std::to_string(kMinimumMeasurements) +
                       " (" + seconds_of_log(kMinimumMeasurements, base.step_s) +
                       " s of log at step_s " + shortest(base.step_s) + ")");
    }
    refuse_without_motion(log.summary.file, channel, series);
    if (series.measurements < kWellDeterminedMeasurements)
      result.warnings.push_back(
          log.summary.file + ": only " + std::to_string(series.measurements) +
          " grid steps with a " + channel_name(channel) + " measurement (fewer than " +
          std::to_string(kWellDeterminedMeasurements) +
          "): the tuned settings are poorly determined; tune a longer log or several");
    const std::int64_t evaluations_before = progress.evaluations();
    const ChannelConfig start = result.config.channel(channel);
    const DataScales scales = data_scales(start, base.step_s, series.measured);
    ChannelSearch search(series, base.step_s, options.aie_lead, progress);
    ChannelTuning report;
    report.channel = channel;
    report.measurements = series.measurements;
    report.aie_before = -search.cost(start, kAie);
    report.augkf_before = -search.cost(start, kAugkf);

    // 1. The noise and q_u by the augmented KF's likelihood: a proper stochastic model of the
    //    input, so its maximum-likelihood noise is a sound start for the AIE.
    progress.set_stage(std::string(channel_name(channel)) + ": noise (augmented KF)");
    const ParameterSpace noise_space = make_space(
        {Parameter::kV1Position, Parameter::kV1Velocity, Parameter::kV2, Parameter::kQu}, scales);
    ChannelConfig noise = search.refine(start, noise_space, kAugkf, options.max_evaluations).first;
    // 2. The AIE (and the noise it shares with the other filters) by the AIE's likelihood.
    ChannelConfig tuned = tune_aie(search, noise, start, scales, options, progress);
    // 3. q_u again for the final noise.
    progress.set_stage(std::string(channel_name(channel)) + ": q_u (augmented KF)");
    tuned =
        search.refine(tuned, make_space({Parameter::kQu}, scales), kAugkf, options.max_evaluations)
            .first;
    tuned.V2_given = true;
    report.aie_after = -search.cost(tuned, kAie);
    report.augkf_after = -search.cost(tuned, kAugkf);
    report.evaluations = progress.evaluations() - evaluations_before;
    (channel == Channel::kSurge ? result.config.surge : result.config.heading) = tuned;
    result.channels.push_back(report);
  }
  if (options.navigation) {
    const auto fixes =
        std::count_if(log.samples.begin(), log.samples.end(),
                      [](const LogSample& s) { return std::holds_alternative<FixSample>(s); });
    if (fixes < kMinimumFixes && !options.navigation_required)
      result.navigation_skipped = "only " + std::to_string(fixes) + " GPS fixes (at least " +
                                  std::to_string(kMinimumFixes) + " needed)";
    else
      result.navigation =
          tune_navigation(log, result.config, options.holdout, options.max_evaluations, progress);
  }
  progress.finish();
  result.evaluations = progress.evaluations();
  result.wall_time_s = progress.elapsed_s();
  return result;
}

nlohmann::json TuneResult::to_json() const {
  nlohmann::json channels_json = nlohmann::json::object();
  for (const ChannelTuning& t : channels) {
    const ChannelConfig& c = config.channel(t.channel);
    channels_json[channel_name(t.channel)] = {
        {"chosen",
         {{"noise",
           {{"V1", {c.noise.V1(0, 0), c.noise.V1(1, 1), c.noise.V1(2, 2)}}, {"V2", c.noise.V2}}},
          {"aie",
           {{"ne", c.aie.ne},
            {"nf", c.aie.nf},
            {"Rz", c.aie.Rz},
            {"Rd", c.aie.Rd},
            {"Rtheta", c.aie.Rtheta(0, 0)},
            {"lambda", c.aie.lambda}}},
          {"augkf", {{"q_u", c.augkf.q_u}}}}},
        {"objective",
         {{"unit", "mean log-likelihood per scored prediction"},
          {estimator_name(kAie), {{"before", t.aie_before}, {"after", t.aie_after}}},
          {estimator_name(kAugkf), {{"before", t.augkf_before}, {"after", t.augkf_after}}}}},
        {"measurements", t.measurements},
        {"evaluations", t.evaluations},
    };
  }
  nlohmann::json out = {{"channels", channels_json},
                        {"surge_measurement", surge_measurement_name(config.surge.measurement)},
                        {"evaluations", evaluations},
                        {"wall_time_s", wall_time_s}};
  if (heading_offset) {
    out["heading_offset"] = {{"estimate_deg", heading_offset->offset_deg},
                             {"samples", heading_offset->samples},
                             {"source", heading_offset->from_cog ? "cog" : "fixes"},
                             {"spread_deg", heading_offset->spread_deg},
                             {"applied", heading_offset_applied},
                             {"written_deg", config.navigation.heading_offset_deg}};
    if (!heading_offset_note.empty()) out["heading_offset"]["note"] = heading_offset_note;
  } else {
    out["heading_offset"] = {{"note", heading_offset_note}};
  }
  out["warnings"] = warnings;
  if (navigation) out["navigation"] = navigation->to_json(config);
  if (!navigation_skipped.empty()) out["navigation"] = {{"skipped", navigation_skipped}};
  return out;
}

nlohmann::json tuned_document(const TuneResult& result, const Config& base,
                              const std::string& log_path) {
  nlohmann::json tuned_parts = nlohmann::json::array();
  for (const ChannelTuning& t : result.channels) tuned_parts.push_back(channel_name(t.channel));
  if (result.navigation) tuned_parts.push_back("nav");
  nlohmann::json document = config_difference(base, result.config);
  // A key parse_config re-derives from another goes with it even when its value is the base's:
  // noise.V2 follows a switched measurement, aie.Rtheta a changed ne.
  const nlohmann::json complete = to_json(result.config);
  for (const char* channel : {"surge", "heading"}) {
    if (!document.contains(channel)) continue;
    nlohmann::json& c = document[channel];
    if (c.contains("measurement")) c["noise"]["V2"] = complete[channel]["noise"]["V2"];
    if (c.contains("aie") && c["aie"].contains("ne"))
      c["aie"]["Rtheta"] = complete[channel]["aie"]["Rtheta"];
  }
  document[kProvenanceKey] = {{"written_by", "jaia-aie tune"},
                              {"log", log_path},
                              {"config_files", base.files},
                              {"tuned", tuned_parts}};
  // A key whose meaning depends on another (noise.V2 on the measurement, Rtheta's size on
  // aie.ne) must still come out the same: a difference here is a bug, not bad input.
  if (to_json(parse_config(document, "<tuned>", base)) != to_json(result.config))
    throw std::logic_error("tune: the written settings on top of the base differ from the tuned");
  return document;
}

}  // namespace jaia_aie::tune
