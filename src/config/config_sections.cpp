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

/// navigation.fix_quality: {"rtk_fixed": {"use": .., "sd_m": .., "gps_bias": ..}, ...}; an invalid
/// fix (quality 0) is never used, so it has no key.
JsonBinder bind_fix_quality(std::array<FixQualityRule, kFixQualities>& rules) {
  JsonFields qualities;
  for (int q = 1; q < kFixQualities; ++q) {
    FixQualityRule& entry = rules[static_cast<std::size_t>(q)];
    qualities.emplace_back(
        kFixQualityNames[q],
        bind_object({
            {"use", [&entry](const JsonValue& v) { entry.use = boolean(v); }},
            {"sd_m", bind_optional_number(entry.sd_m, rule::positive())},
            {"gps_bias", [&entry](const JsonValue& v) { entry.gps_bias = boolean(v); }},
        }));
  }
  return bind_object(std::move(qualities));
}

json fix_quality_json(const std::array<FixQualityRule, kFixQualities>& rules) {
  json out = json::object();
  for (int q = 1; q < kFixQualities; ++q) {
    const FixQualityRule& entry = rules[static_cast<std::size_t>(q)];
    out[kFixQualityNames[q]] = {
        {"use", entry.use}, {"sd_m", optional_json(entry.sd_m)}, {"gps_bias", entry.gps_bias}};
  }
  return out;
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
      {"fix_quality", bind_fix_quality(n.fix_quality)},
      {"fix_sd_from_log", [&n](const JsonValue& v) { n.fix_sd_from_log = boolean(v); }},
      {"hdop_reference", bind_optional_number(n.hdop_reference, rule::positive())},
      {"heading_sd_deg", bind_optional_number(n.heading_sd_deg, rule::positive())},
      {"sog_sd_mps", bind_number(n.sog_sd_mps, rule::positive())},
      {"crab_sd_deg", bind_number(n.crab_sd_deg, rule::range(0.0, 90.0))},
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
      {"heading_offset_deg",
       bind_number(n.heading_offset_deg,
                   rule::finite().described(" (degrees, added to every compass heading)"))},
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
          {"fix_quality", fix_quality_json(n.fix_quality)},
          {"fix_sd_from_log", n.fix_sd_from_log},
          {"hdop_reference", optional_json(n.hdop_reference)},
          {"heading_sd_deg", optional_json(n.heading_sd_deg)},
          {"sog_sd_mps", n.sog_sd_mps},
          {"crab_sd_deg", n.crab_sd_deg},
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
          {"heading_offset_deg", n.heading_offset_deg},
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
      if (item.key() == "time_us" || item.key() == "time_s")
        value.fail_expected(
            "no time mapping: each table's time is its own _utime_ dataset (docs/hdf5.md)");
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
        node.member("magnetic_declination_deg")
            .number(rule::range(-180.0, 180.0).described(" (degrees, east positive)"));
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

// ---- The ULog reader's block ("ulog": {"instance": 0, ...}) ----

void parse_ulog(const JsonObject& node, ULogConfig& ulog) {
  node.allow_only(
      {"instance", "throttle_channel", "rudder_channel", "pwm_neutral_us", "pwm_span_us"});
  ulog.instance = node.integer("instance", ulog.instance, 0, 255);  // multi_id is a uint8
  ulog.throttle_channel = node.integer("throttle_channel", ulog.throttle_channel, 0, 255);
  if (node.has("rudder_channel")) {
    if (node.json()["rudder_channel"].is_null())
      ulog.rudder_channel.reset();
    else
      ulog.rudder_channel = node.integer("rudder_channel", 0, 0, 255);
  }
  ulog.pwm_neutral_us = node.number("pwm_neutral_us", ulog.pwm_neutral_us,
                                    rule::range(0.0, 65535.0).described(" (microseconds)"));
  ulog.pwm_span_us = node.number("pwm_span_us", ulog.pwm_span_us,
                                 rule::range(1.0, 65535.0).described(" (microseconds)"));
}

json ulog_json(const ULogConfig& ulog) {
  return {{"instance", ulog.instance},
          {"throttle_channel", ulog.throttle_channel},
          {"rudder_channel", ulog.rudder_channel ? json(*ulog.rudder_channel) : json(nullptr)},
          {"pwm_neutral_us", ulog.pwm_neutral_us},
          {"pwm_span_us", ulog.pwm_span_us}};
}

// ---- The DataFlash reader's block ("dataflash": {"heading": ..., "channels": {...}}) ----

void parse_dataflash(const JsonObject& node, DataFlashConfig& dataflash) {
  node.allow_only({"heading", "magnetic_declination_deg", "channels"});
  if (node.has("heading")) {
    const char* const expected = "\"att\", \"ahr2\" or \"mag\"";
    const std::string source = node.member("heading").text(expected);
    if (source != "att" && source != "ahr2" && source != "mag")
      node.member("heading").fail_expected(expected);
    dataflash.heading = source == "mag"    ? DataFlashHeading::kMag
                        : source == "ahr2" ? DataFlashHeading::kAhr2
                                           : DataFlashHeading::kAtt;
  }
  if (node.has("magnetic_declination_deg") && !node.json()["magnetic_declination_deg"].is_null())
    dataflash.magnetic_declination_deg =
        node.member("magnetic_declination_deg")
            .number(rule::range(-180.0, 180.0).described(" (degrees, east positive)"));
  if (dataflash.heading == DataFlashHeading::kMag && !dataflash.magnetic_declination_deg)
    node.fail("magnetic_declination_deg",
              "the MAG heading is magnetic: give the declination (degrees, east positive) to "
              "turn it into the true heading the filters need");
  if (node.has("channels")) {
    const JsonObject channels = node.object("channels");
    channels.allow_only({"throttle", "steering", "throttle_left", "throttle_right"});
    // RCOU carries C1..C14; 0 leaves the role to the log's SERVOn_FUNCTION.
    dataflash.throttle_channel = channels.integer("throttle", dataflash.throttle_channel, 0, 14);
    dataflash.steering_channel = channels.integer("steering", dataflash.steering_channel, 0, 14);
    dataflash.throttle_left_channel =
        channels.integer("throttle_left", dataflash.throttle_left_channel, 0, 14);
    dataflash.throttle_right_channel =
        channels.integer("throttle_right", dataflash.throttle_right_channel, 0, 14);
    if ((dataflash.throttle_left_channel == 0) != (dataflash.throttle_right_channel == 0))
      node.fail("channels", "skid steer needs both throttle_left and throttle_right");
  }
}

json dataflash_json(const DataFlashConfig& dataflash) {
  const char* heading = dataflash.heading == DataFlashHeading::kMag    ? "mag"
                        : dataflash.heading == DataFlashHeading::kAhr2 ? "ahr2"
                                                                       : "att";
  json out = {{"heading", heading},
              {"channels",
               {{"throttle", dataflash.throttle_channel},
                {"steering", dataflash.steering_channel},
                {"throttle_left", dataflash.throttle_left_channel},
                {"throttle_right", dataflash.throttle_right_channel}}}};
  out["magnetic_declination_deg"] = dataflash.magnetic_declination_deg
                                        ? json(*dataflash.magnetic_declination_deg)
                                        : json(nullptr);
  return out;
}

}  // namespace jaia_aie::config_sections
