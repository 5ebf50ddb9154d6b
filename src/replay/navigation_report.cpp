// NavigationTrack's reports: summary.json's navigation section, the warnings for stderr and the
// truth's error table (navigation_track.cpp runs the filter).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/json_text.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/nan.hpp"
#include "replay/navigation_track.hpp"

namespace jaia_aie {

namespace {

using grid::kNaN;

/// A consistent filter's NIS has mean = its degrees of freedom. Innovations of real logs are
/// correlated (the fixes' error over τ = 120 s, a compass's drift), so a log holds far fewer
/// independent values than samples: the bounds are the 0.1 % and 99.9 % quantiles of
/// χ²(10)/10, the mean of 10 independent values per degree of freedom. summary.json carries
/// them for the report.
constexpr double kMeanNisLow = 0.148, kMeanNisHigh = 2.96;
constexpr int kSensorDegreesOfFreedom[kNavigationSensors] = {2, 1, 1, 1, 2};

double fraction_inside(std::int64_t inside, std::int64_t checked) {
  return checked == 0 ? kNaN : static_cast<double>(inside) / static_cast<double>(checked);
}

/// summary.json's navigation.heading_offset: course minus heading under way (null: too few
/// comparisons); `written` whether tune would write it (log/heading_offset.hpp).
nlohmann::json heading_offset_json(const std::optional<HeadingOffsetEstimate>& offset) {
  if (!offset) return nullptr;
  return {{"course_minus_heading_deg", offset->offset_deg},
          {"comparisons", offset->samples},
          {"spread_deg", offset->spread_deg},
          {"from", offset->from_cog ? "cog" : "fixes"},
          {"written_by_tune", writable_heading_offset(*offset)}};
}

}  // namespace

nlohmann::json NavigationTrack::summary_json() const {
  nlohmann::json sensors = nlohmann::json::object();
  for (int i = 0; i < kNavigationSensors; ++i) {
    const auto sensor = static_cast<NavigationSensor>(i);
    const NavigationSensorCounts& counts = filter_.counts(sensor);
    const SensorStatistics& statistics = statistics_[static_cast<std::size_t>(i)];
    sensors[kNavigationSensorNames[i]] = {
        {"fused", counts.fused},
        {"rejected", counts.rejected},
        {"reset", counts.resets},
        {"skipped", counts.skipped},
        {"innovation_rms", number_or_null(statistics.innovation.rms())},
        {"mean_nis",  // of the updates the gate accepted (docs/navigation.md)
         statistics.nis_count == 0
             ? nlohmann::json(nullptr)
             : nlohmann::json(statistics.nis_sum / static_cast<double>(statistics.nis_count))},
        {"nis_updates", statistics.nis_count},
        {"log_likelihood", statistics.log_likelihood},
        {"log_likelihood_terms", statistics.log_likelihood_terms},
        {"degrees_of_freedom", kSensorDegreesOfFreedom[i]},
        {"gate", detail::navigation_gate(filter_.settings(), sensor).threshold}};
    if (sensor == kSensorVelocity)
      sensors[kNavigationSensorNames[i]]["heading_frame"] = {
          {"innovation_rms_along", number_or_null(statistics.along.rms())},
          {"innovation_rms_across", number_or_null(statistics.across.rms())},
          {"predicted_sd_along", number_or_null(statistics.predicted_along.rms())},
          {"predicted_sd_across", number_or_null(statistics.predicted_across.rms())}};
  }
  double log_likelihood = 0.0;
  std::int64_t terms = 0;
  for (const SensorStatistics& s : statistics_) {
    log_likelihood += s.log_likelihood;
    terms += s.log_likelihood_terms;
  }
  nlohmann::json smoother = nlohmann::json::object();
  for (const auto& [bit, name] : kStatusBitNames)
    if (smoother_.status().has(bit)) smoother[name] = true;
  return {{"input_source",
           {{"surge", input_source_name(config_.input_source.surge)},
            {"heading", input_source_name(config_.input_source.heading)}}},
          {"noise", navigation_noise_json(config_, filter_.settings())},
          {"yaw_commands", yaw_commands_},
          {"speed_commands", speed_commands_},
          {"sensors", sensors},
          {"mean_nis_bounds_per_dof", {kMeanNisLow, kMeanNisHigh}},  // warned about outside
          {"log_likelihood", {{"total", log_likelihood}, {"terms", terms}}},
          {"innovation_units",
           {{"gps", "m (per axis)"},
            {"heading", "deg"},
            {"sog", "m/s"},
            {"cog", "deg"},
            {"velocity", "m/s (per axis)"}}},
          {"divergence",
           {{"count", filter_.divergences()},
            {"times_s", divergence_times_},
            {"max_yaw_rate_deg_s", filter_.settings().max_yaw_rate * kDegreesPerRadian}}},
          {"forward_records", smoother_.records()},
          {"smoother_status", smoother},
          {"heading_offset", heading_offset_json(heading_offset_.estimate())}};
}

std::vector<std::string> NavigationTrack::warnings(bool surge_along_heading) const {
  std::vector<std::string> out;
  char line[256];
  // Which way the velocity vector is off, in the filter's heading frame: innovations across the
  // heading far above their σ are motion across the keel the model does not carry (a hull
  // rolling or drifting beam-on, docs/navigation.md, "The antenna's roll").
  const auto velocity_frame = [this]() {
    const SensorStatistics& s = statistics_[kSensorVelocity];
    char text[160];
    std::snprintf(text, sizeof text,
                  "; along the heading %.2g m/s RMS (%.2g predicted), across it %.2g (%.2g "
                  "predicted)",
                  s.along.rms(), s.predicted_along.rms(), s.across.rms(), s.predicted_across.rms());
    return std::string(text);
  };
  if (filter_.divergences() > 0) {
    std::snprintf(line, sizeof line,
                  "navigation filter diverged %lld times (yaw rate beyond %.0f deg/s; first at "
                  "t = %.1f s): heading and yaw rate re-initialised, the heading from the compass",
                  filter_.divergences(), filter_.settings().max_yaw_rate * kDegreesPerRadian,
                  divergence_times_.empty() ? kNaN : divergence_times_.front());
    out.emplace_back(line);
  }
  for (int i = 0; i < kNavigationSensors; ++i) {
    const NavigationSensorCounts& counts = filter_.counts(static_cast<NavigationSensor>(i));
    const long long tested = counts.fused + counts.rejected;
    if (too_many_rejections(counts.rejected, tested)) {
      std::snprintf(line, sizeof line,
                    "navigation %s: %lld of %lld updates rejected by the gate (%.1f %%, over "
                    "%.0f %%): the filter's model or noise does not fit this log",
                    kNavigationSensorNames[i], counts.rejected, tested,
                    100.0 * static_cast<double>(counts.rejected) / static_cast<double>(tested),
                    100.0 * kRejectedShareHigh);
      out.emplace_back(std::string(line) + (i == kSensorVelocity ? velocity_frame() : ""));
    }
    const SensorStatistics& s = statistics_[static_cast<std::size_t>(i)];
    if (s.nis_count == 0) continue;
    const double mean = s.nis_sum / static_cast<double>(s.nis_count) / kSensorDegreesOfFreedom[i];
    if (mean >= kMeanNisLow && mean <= kMeanNisHigh) continue;
    std::snprintf(line, sizeof line,
                  "navigation %s: mean NIS per degree of freedom %.3g (of the accepted updates), "
                  "outside [%.3g, %.3g]: its noise (or the model) does not fit this log",
                  kNavigationSensorNames[i], mean, kMeanNisLow, kMeanNisHigh);
    out.emplace_back(std::string(line) + (i == kSensorVelocity ? velocity_frame() : ""));
  }
  // A constant offset of the course from the heading under way, as tune would write it: a
  // compass or antenna baseline off the keel, which the crab's few degrees do not cover.
  if (const std::optional<HeadingOffsetEstimate> offset = heading_offset_.estimate();
      offset && writable_heading_offset(*offset)) {
    std::snprintf(line, sizeof line,
                  "heading: under way the course over ground is %.1f deg from the heading (median "
                  "of %lld comparisons, spread %.1f deg): a compass or antenna baseline off the "
                  "keel? Add %.1f to navigation.heading_offset_deg (jaia-aie tune estimates and "
                  "writes it)",
                  offset->offset_deg, static_cast<long long>(offset->samples), offset->spread_deg,
                  offset->offset_deg);
    out.emplace_back(line);
    if (surge_along_heading) {  // the increments read the motion along the keel times cos β
      std::snprintf(line, sizeof line,
                    "; until then the surge increments, the fixes' difference along this heading, "
                    "carry cos(%.1f deg) = %.2f of the motion along the keel",
                    offset->offset_deg, std::cos(offset->offset_deg * kRadiansPerDegree));
      out.back() += line;
    }
  }
  return out;
}

namespace {

struct NavMetric {
  const char* key;
  RmsAccumulator NavigationEvaluation::Errors::*member;
};
const NavMetric kNavMetrics[] = {{"dS_m", &NavigationEvaluation::Errors::dS_m},
                                 {"dtheta_rad", &NavigationEvaluation::Errors::dtheta_rad},
                                 {"heading_deg", &NavigationEvaluation::Errors::heading_deg},
                                 {"position_m", &NavigationEvaluation::Errors::position_m},
                                 {"speed_mps", &NavigationEvaluation::Errors::speed_mps}};

}  // namespace

void NavigationEvaluation::add_to(nlohmann::json& truth) const {
  for (const NavMetric& metric : kNavMetrics) {
    for (const auto& [name, errors] : {std::pair<const char*, const Errors*>{"nav", &nav},
                                       std::pair<const char*, const Errors*>{"smooth", &smooth}}) {
      const RmsAccumulator& a = errors->*metric.member;
      truth["rmse"][metric.key][name] = number_or_null(a.rms());
      truth["used"][metric.key][name] = a.count();
      truth["skipped"][metric.key][name] = a.skipped();
    }
  }
  nlohmann::json consistency = nlohmann::json::object();
  for (const auto& [name, e] : {std::pair<const char*, const Errors*>{"nav", &nav},
                                std::pair<const char*, const Errors*>{"smooth", &smooth}}) {
    consistency[name] = {{"position_inside_95_ellipse",
                          number_or_null(fraction_inside(e->inside_position, e->position_checked))},
                         {"heading_inside_95_interval",
                          number_or_null(fraction_inside(e->inside_heading, e->heading_checked))},
                         {"speed_inside_95_interval",
                          number_or_null(fraction_inside(e->inside_speed, e->speed_checked))}};
  }
  truth["consistency"] = consistency;
}

std::string NavigationEvaluation::table() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s%12s%12s   %s\n", "navigation RMS", "nav", "smooth",
                "(truth inside the 95 % region: nav, smooth)");
  out += line;
  const char* labels[] = {"dS [m]", "dtheta [rad]", "heading [deg]", "position [m]", "speed [m/s]"};
  int i = 0;
  for (const NavMetric& metric : kNavMetrics) {
    std::snprintf(line, sizeof line, "%-16s%12.6g%12.6g", labels[i++], (nav.*metric.member).rms(),
                  (smooth.*metric.member).rms());
    out += line;
    if (metric.member == &Errors::position_m)
      std::snprintf(line, sizeof line, "   %.3f, %.3f",
                    fraction_inside(nav.inside_position, nav.position_checked),
                    fraction_inside(smooth.inside_position, smooth.position_checked));
    else if (metric.member == &Errors::heading_deg)
      std::snprintf(line, sizeof line, "   %.3f, %.3f",
                    fraction_inside(nav.inside_heading, nav.heading_checked),
                    fraction_inside(smooth.inside_heading, smooth.heading_checked));
    else if (metric.member == &Errors::speed_mps)
      std::snprintf(line, sizeof line, "   %.3f, %.3f",
                    fraction_inside(nav.inside_speed, nav.speed_checked),
                    fraction_inside(smooth.inside_speed, smooth.speed_checked));
    else
      line[0] = '\0';
    out += line;
    out += "\n";
  }
  return out;
}

}  // namespace jaia_aie
