// Parsing the configuration: the channel's model, the document and its files (the sections
// declared key by key: config_sections.hpp; written back as JSON: config_json.cpp).
#include "config/config.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/errors.hpp"
#include "common/json_binding.hpp"
#include "common/json_text.hpp"
#include "config/config_sections.hpp"
#include "jaia_aie/presets.hpp"
#include "log/schema.hpp"

namespace jaia_aie {

namespace {

using json = nlohmann::json;
using namespace config_sections;  // the self-contained sections (config_sections.hpp)

/// Default V2 of the "sog" surge measurement: (T × 0.1 m/s)².
double sog_increment_variance(double step_s) { return (0.1 * step_s) * (0.1 * step_s); }

ChannelConfig default_channel(Channel channel) {
  const ChannelPreset<double> preset =
      channel == Channel::kSurge ? surge_preset<double>() : heading_preset<double>();
  ChannelConfig c;
  c.channel = channel;
  c.model = {preset.a, preset.b, preset.gain, std::nullopt, std::nullopt};
  c.noise = preset.noise;
  c.aie = preset.aie;
  c.kf.nominal_input = preset.nominal_input;
  c.augkf = preset.augkf;
  return c;
}

void parse_channel(const JsonObject& node, ChannelConfig& c, double step_s) {
  const bool surge = c.channel == Channel::kSurge;
  // Sections whose keys are independent bind declaratively; the others check across keys.
  JsonFields fields = {
      {"model", [&c](const JsonValue& v) { parse_model(v.object(), c); }},
      {"noise", [&c](const JsonValue& v) { parse_noise(v.object(), c); }},
      {"aie", [&c](const JsonValue& v) { parse_aie(v.object(), c); }},
      {"kf", bind_object(config_parameters::bind_parameters(kf_parameters(), c.kf))},
      {"augkf", bind_object(config_parameters::bind_parameters(augkf_parameters(), c.augkf))},
  };
  if (surge)
    for (auto& field : config_parameters::bind_parameters(surge_parameters(), c))
      fields.push_back(std::move(field));
  node.bind(fields);
  // The measurement noise default follows the measurement: T × speed over ground is far less
  // noisy than the distance between two fixes (a receiver's speed accuracy is ~0.1 m/s).
  if (surge && c.measurement == SurgeMeasurement::kSog && !c.V2_given)
    c.noise.V2 = sog_increment_variance(step_s);
  // The bound on |û| follows the model (an identified one included), unless it is given.
  if (!c.max_abs_input_given) {
    c.aie.max_abs_input = steady_input_bound(c.model.a, c.model.b, c.model.gain,
                                             surge ? kMaxSteadySpeedMps : kMaxSteadyYawRateRadPerS);
  }
}

}  // namespace

const std::vector<std::string>& canonical_columns() { return log::canonical_column_names(); }

const char* channel_name(Channel channel) {
  return channel == Channel::kSurge ? "surge" : "heading";
}

const char* surge_measurement_name(SurgeMeasurement measurement) {
  switch (measurement) {
    case SurgeMeasurement::kSog:
      return "sog";
    case SurgeMeasurement::kGpsAlongHeading:
      return "gps_along_heading";
    case SurgeMeasurement::kGpsDifference:
      break;
  }
  return "gps_difference";
}

const char* configured_surge_measurement_name(const ChannelConfig& surge) {
  return surge.measurement_from_log ? "auto" : surge_measurement_name(surge.measurement);
}

Config default_config() {
  Config config;
  config.surge = default_channel(Channel::kSurge);
  config.heading = default_channel(Channel::kHeading);
  return config;
}

Config with_surge_measurement(Config config, SurgeMeasurement measurement) {
  config.surge.measurement = measurement;
  config.surge.measurement_from_log = false;
  if (!config.surge.V2_given) {
    config.surge.noise.V2 = measurement == SurgeMeasurement::kSog
                                ? sog_increment_variance(config.step_s)
                                : surge_preset<double>().noise.V2;
  }
  return config;
}

Config parse_config(const json& document, const std::string& source) {
  return parse_config(document, source, default_config());
}

Config parse_config(const json& document, const std::string& source, Config config) {
  const JsonObject root(document, source);
  parse_root(root, config);
  // Where a written file came from (tune's inputs): a record for the reader, no setting.
  if (root.has(kProvenanceKey)) (void)root.object(kProvenanceKey);
  if (root.has("hdf5")) parse_hdf5(root.object("hdf5"), config.hdf5);
  if (root.has("ulog")) parse_ulog(root.object("ulog"), config.ulog);
  if (root.has("dataflash")) parse_dataflash(root.object("dataflash"), config.dataflash);
  if (root.has("surge")) parse_channel(root.object("surge"), config.surge, config.step_s);
  if (root.has("heading")) parse_channel(root.object("heading"), config.heading, config.step_s);
  if (root.has("navigation")) parse_navigation(root.object("navigation"), config.navigation);
  // The models must discretise at this step (a >= 0, b and gain non-zero were checked above).
  for (const ChannelConfig* c : {&config.surge, &config.heading}) {
    try {
      (void)c->make_model(config.step_s);
    } catch (const std::invalid_argument& error) {
      throw InputError(source + ": key '" + channel_name(c->channel) + ".model': " + error.what());
    }
  }
  return config;
}

Config load_config(const std::string& path) { return load_configs({path}); }

namespace {

/// Every leaf of a configuration document by its dotted key ("surge.model.a"); an array is a
/// leaf (a matrix is one value).
void collect_leaves(const json& node, const std::string& key, std::map<std::string, json>& out) {
  if (!node.is_object() || node.empty()) {
    out[key] = node;
    return;
  }
  for (const auto& item : node.items())
    collect_leaves(item.value(), key.empty() ? item.key() : key + "." + item.key(), out);
}

}  // namespace

Config load_configs(const std::vector<std::string>& paths) {
  std::vector<std::string> overrides;
  Config config = load_configs(paths, overrides);
  print_warnings(overrides);
  return config;
}

Config load_configs(const std::vector<std::string>& paths, std::vector<std::string>& overrides) {
  Config config = default_config();
  // key -> (the value, the file that set it): a later file that sets a key an earlier file set
  // to another value is told about, since a complete file (a tuned or effective configuration)
  // silently undoing an earlier file's choice is the usual mistake in a chain of -c files.
  std::map<std::string, std::pair<json, std::string>> explicit_values;
  for (const std::string& path : paths) {
    std::error_code ignored;
    if (std::filesystem::is_directory(path, ignored))
      throw InputError(path + ": cannot open the configuration file: it is a directory");
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path + ": cannot open the configuration file");
    std::stringstream buffer;
    buffer << file.rdbuf();
    const std::string text = buffer.str();
    const json document = parse_json_text(text, path);
    config = parse_config(document, path, config);
    config.files.push_back(path);
    std::map<std::string, json> leaves;
    collect_leaves(document, "", leaves);
    for (auto& [key, value] : leaves) {
      if (key.rfind(kProvenanceKey, 0) == 0) continue;  // a record of its own file, no setting
      const auto earlier = explicit_values.find(key);
      if (earlier != explicit_values.end() && earlier->second.first != value)
        overrides.push_back(path + ": key '" + key + "' = " + dump_json(value) + " overrides " +
                            dump_json(earlier->second.first) + " from " + earlier->second.second +
                            " (later -c files win)");
      explicit_values[key] = {std::move(value), path};
    }
  }
  return config;
}

}  // namespace jaia_aie
