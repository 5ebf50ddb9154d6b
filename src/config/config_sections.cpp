#include "config/config_sections.hpp"

#include "common/errors.hpp"
#include "log/schema.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
namespace rule = number_rule;

namespace {
bool boolean(const JsonValue& v) {
  if (!v.json().is_boolean()) v.fail_expected("true or false");
  return v.json().get<bool>();
}
}  // namespace

// The divergence monitor and the variable-rate forgetting (algorithm.md §4); the filter's
// validate() checks the cross-key rules (short_window < long_window) with its own text.
void parse_aie_health(const JsonObject& h, AieHealthSettings<double>& health) {
  h.allow_only({"enabled", "window", "nis_threshold", "covariance_growth"});
  if (h.has("enabled")) health.enabled = boolean(h.member("enabled"));
  health.window = h.integer("window", health.window, 1, kMaxInnovationWindow);
  health.nis_threshold = h.number("nis_threshold", health.nis_threshold, rule::positive());
  health.covariance_growth = h.number("covariance_growth", health.covariance_growth,
                                      rule::range(1.0, 1e300).described(" (above 1)"));
}

void parse_variable_forgetting(const JsonObject& f, VariableForgettingSettings<double>& vf) {
  f.allow_only({"eta", "short_window", "long_window", "min_lambda"});
  vf.eta = f.number("eta", vf.eta, rule::non_negative());
  vf.short_window = f.integer("short_window", vf.short_window, 1, kMaxInnovationWindow - 1);
  vf.long_window = f.integer("long_window", vf.long_window, 2, kMaxInnovationWindow);
  vf.min_lambda = f.number("min_lambda", vf.min_lambda, rule::unit_interval_open_closed());
  if (!(vf.short_window < vf.long_window))
    f.fail("short_window", "expected fewer steps than long_window");
}

AieForgetting parse_forgetting(const JsonValue& value) {
  const json& v = value.json();
  if (v == "constant") return AieForgetting::kConstant;
  if (v == "variable") return AieForgetting::kVariable;
  value.fail_expected("\"constant\" or \"variable\"");
}

// ---- The navigation filter's block ("navigation": {"input_source": {...}, ...}) ----

InputSource parse_input_source(const JsonValue& value) {
  const json& v = value.json();
  for (const InputSource source :
       {InputSource::kAie, InputSource::kAugkf, InputSource::kNominal, InputSource::kNone})
    if (v == input_source_name(source)) return source;
  value.fail_expected("\"aie\", \"augkf\", \"nominal\" or \"none\"");
}

namespace {

// A number, or null for "the library's default".
JsonBinder bind_optional_number(std::optional<double>& target, NumberRule rule) {
  return [&target, rule](const JsonValue& v) {
    if (v.json().is_null())
      target.reset();
    else
      target = v.number(rule);
  };
}

json optional_json(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

}  // namespace

void parse_navigation(const JsonObject& node, NavigationConfig& n) {
  node.bind({
      {"input_source",
       bind_object({
           {"surge", [&n](const JsonValue& v) { n.surge_source = parse_input_source(v); }},
           {"heading", [&n](const JsonValue& v) { n.heading_source = parse_input_source(v); }},
       })},
      {"gps_sd_m", bind_optional_number(n.gps_sd_m, rule::positive())},
      {"heading_sd_deg", bind_optional_number(n.heading_sd_deg, rule::positive())},
      {"sog_sd_mps", bind_number(n.sog_sd_mps, rule::positive())},
      {"process_noise",
       bind_object({
           {"speed", bind_optional_number(n.speed_noise, rule::non_negative())},
           {"yaw", bind_optional_number(n.yaw_noise, rule::non_negative())},
           {"heading", bind_optional_number(n.heading_noise, rule::non_negative())},
           {"current", bind_optional_number(n.current_noise, rule::non_negative())},
       })},
      {"gps_bias",
       bind_object({
           {"enabled", [&n](const JsonValue& v) { n.gps_bias = boolean(v); }},
           {"sd_m", bind_number(n.gps_bias_sd_m, rule::positive())},
           {"time_constant_s", bind_number(n.gps_bias_time_constant_s, rule::positive())},
       })},
      {"compass_bias", [&n](const JsonValue& v) { n.compass_bias = boolean(v); }},
      {"compass_bias_sd_deg", bind_number(n.compass_bias_sd_deg, rule::positive())},
      {"velocity_vector", [&n](const JsonValue& v) { n.velocity_vector = boolean(v); }},
      {"yaw_noise_schedule",
       bind_object({
           {"enabled",
            [&n](const JsonValue& v) {
              if (v.json().is_null()) {
                n.yaw_schedule.reset();
                return;
              }
              if (!v.json().is_boolean()) v.fail_expected("true, false or null");
              n.yaw_schedule = v.json().get<bool>();
            }},
           {"quiet_noise", bind_optional_number(n.yaw_quiet_noise, rule::non_negative())},
           {"full_noise", bind_optional_number(n.yaw_full_noise, rule::non_negative())},
           {"full_command_pct", bind_optional_number(n.yaw_full_command_pct, rule::positive())},
       })},
  });
}

json navigation_json(const NavigationConfig& n) {
  return {{"input_source",
           {{"surge", input_source_name(n.surge_source)},
            {"heading", input_source_name(n.heading_source)}}},
          {"gps_sd_m", optional_json(n.gps_sd_m)},
          {"heading_sd_deg", optional_json(n.heading_sd_deg)},
          {"sog_sd_mps", n.sog_sd_mps},
          {"process_noise",
           {{"speed", optional_json(n.speed_noise)},
            {"yaw", optional_json(n.yaw_noise)},
            {"heading", optional_json(n.heading_noise)},
            {"current", optional_json(n.current_noise)}}},
          {"gps_bias",
           {{"enabled", n.gps_bias},
            {"sd_m", n.gps_bias_sd_m},
            {"time_constant_s", n.gps_bias_time_constant_s}}},
          {"compass_bias", n.compass_bias},
          {"compass_bias_sd_deg", n.compass_bias_sd_deg},
          {"velocity_vector", n.velocity_vector},
          {"yaw_noise_schedule",
           {{"enabled", n.yaw_schedule ? json(*n.yaw_schedule) : json(nullptr)},
            {"quiet_noise", optional_json(n.yaw_quiet_noise)},
            {"full_noise", optional_json(n.yaw_full_noise)},
            {"full_command_pct", optional_json(n.yaw_full_command_pct)}}}};
}

// ---- The HDF5 reader's block ("hdf5": {"paths": {...}, "heading": ..., ...}) ----

void parse_hdf5(const JsonObject& node, Hdf5Config& hdf5) {
  node.allow_only({"paths", "heading", "magnetic_declination_deg"});
  if (node.has("paths")) {
    const JsonObject paths = node.object("paths");
    paths.allow_only(canonical_columns());
    for (const auto& item : paths.json().items()) {
      const JsonValue value = paths.member(item.key());
      if (!item.value().is_string() ||
          item.value().get<std::string>().find('/') == std::string::npos)
        value.fail_expected("a dataset path \"/<group>/<type>/<field>\" (a string)");
      hdf5.paths[item.key()] = item.value().get<std::string>();
    }
  }
  if (node.has("heading")) {
    const std::string source = node.member("heading").text("\"node_status\" or \"imu\"");
    if (source != "node_status" && source != "imu")
      node.member("heading").fail_expected("\"node_status\" or \"imu\"");
    hdf5.heading = source == "imu" ? Hdf5Heading::kImu : Hdf5Heading::kNodeStatus;
  }
  if (node.has("magnetic_declination_deg") && !node.json()["magnetic_declination_deg"].is_null())
    hdf5.magnetic_declination_deg =
        node.member("magnetic_declination_deg").number(rule::finite().described(" (degrees)"));
  if (hdf5.heading == Hdf5Heading::kImu && !hdf5.magnetic_declination_deg)
    node.fail("magnetic_declination_deg",
              "the IMU heading is magnetic: give the declination (degrees, east positive) to "
              "turn it into the true heading the filters need");
}

json hdf5_json(const Hdf5Config& hdf5) {
  json paths = json::object();
  for (const auto& [canonical, path] : hdf5.paths) paths[canonical] = path;
  json out = {{"paths", paths},
              {"heading", hdf5.heading == Hdf5Heading::kImu ? "imu" : "node_status"}};
  out["magnetic_declination_deg"] =
      hdf5.magnetic_declination_deg ? json(*hdf5.magnetic_declination_deg) : json(nullptr);
  return out;
}

}  // namespace jaia_aie::config_sections
