// Parsing the configuration: the channels, the document and its files (the self-contained
// sections: config_sections.cpp; written back as JSON: config_json.cpp).
#include "config/config.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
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
namespace rule = number_rule;
using namespace config_sections;  // the self-contained sections (config_sections.hpp)

/// A square matrix given as a scalar (s I), a list of n numbers (the diagonal) or an n×n list
/// of lists; must be symmetric.
template <class Matrix>
Matrix square_matrix(const JsonObject& object, const std::string& key, const Matrix& fallback,
                     int n) {
  if (!object.has(key)) return fallback;
  const JsonValue value = object.member(key);
  const json& v = value.json();
  const std::string expectation = "a number, a list of " + std::to_string(n) +
                                  " numbers (a diagonal) or a " + std::to_string(n) + "x" +
                                  std::to_string(n) + " list of lists";
  Matrix m = Matrix::Zero(n, n);
  auto element = [&](const json& e) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) value.fail_expected(expectation);
    return e.get<double>();
  };
  if (v.is_number()) {
    m = Matrix::Identity(n, n) * element(v);
  } else if (v.is_array() && static_cast<int>(v.size()) == n &&
             std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); })) {
    for (int i = 0; i < n; ++i) m(i, i) = element(v[static_cast<std::size_t>(i)]);
  } else if (v.is_array() && static_cast<int>(v.size()) == n) {
    for (int i = 0; i < n; ++i) {
      const json& row = v[static_cast<std::size_t>(i)];
      if (!row.is_array() || static_cast<int>(row.size()) != n) value.fail_expected(expectation);
      for (int j = 0; j < n; ++j) m(i, j) = element(row[static_cast<std::size_t>(j)]);
    }
    if (((m - m.transpose()).cwiseAbs().maxCoeff()) > 1e-12 * m.cwiseAbs().maxCoeff())
      value.fail_expected("a symmetric matrix");
  } else {
    value.fail_expected(expectation);
  }
  return m;
}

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
  c.nominal_input = preset.nominal_input;
  c.augkf = preset.augkf;
  return c;
}

/// The default Rθ is a multiple of the identity; a changed ne keeps that multiple.
double default_rtheta_scale(Channel channel) {
  const ChannelPreset<double> preset =
      channel == Channel::kSurge ? surge_preset<double>() : heading_preset<double>();
  return preset.aie.Rtheta(0, 0);
}

/// "model": either a, b (and gain) or the physical pair (surge m, d; heading I, c).
void parse_model(const JsonObject& m, ChannelConfig& c) {
  const bool surge = c.channel == Channel::kSurge;
  const std::string inertia_key = surge ? "m" : "I";
  const std::string drag_key = surge ? "d" : "c";
  m.allow_only({"a", "b", "gain", inertia_key, drag_key});
  const bool physical = m.has(inertia_key) || m.has(drag_key);
  if (physical && (m.has("a") || m.has("b")))
    m.fail(m.has("a") ? "a" : "b",
           "give either 'a' and 'b' or '" + inertia_key + "' and '" + drag_key + "', not both");
  if (physical && !(m.has(inertia_key) && m.has(drag_key)))
    m.fail(m.has(inertia_key) ? drag_key : inertia_key,
           "missing: '" + inertia_key + "' and '" + drag_key + "' go together");
  c.model.gain = m.number("gain", c.model.gain, rule::non_zero());
  if (physical) {
    const double inertia = m.number(inertia_key, 1.0, rule::positive());
    const double drag = m.number(drag_key, 0.0, rule::non_negative());
    c.model.inertia = inertia;
    c.model.drag = drag;
    c.model.a = drag / inertia;
    c.model.b = 1.0 / inertia;
  } else {
    c.model.a = m.number("a", c.model.a, rule::non_negative());
    c.model.b = m.number("b", c.model.b, rule::non_zero());
    if (m.has("a") || m.has("b")) {
      c.model.inertia.reset();
      c.model.drag.reset();
    }
  }
}

void parse_noise(const JsonObject& n, ChannelConfig& c) {
  n.allow_only({"V1", "V2", "P0", "x0"});
  c.noise.V1 = square_matrix(n, "V1", c.noise.V1, 3);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> v1(c.noise.V1);
  if (v1.eigenvalues().minCoeff() < -1e-12 * c.noise.V1.cwiseAbs().maxCoeff())
    n.fail("V1", "expected a positive semidefinite matrix");
  c.noise.V2 = n.number("V2", c.noise.V2, rule::positive());
  c.V2_given = c.V2_given || n.has("V2");
  c.noise.P0 = square_matrix(n, "P0", c.noise.P0, 3);
  if (c.noise.P0.llt().info() != Eigen::Success)
    n.fail("P0", "expected a positive definite matrix");
  if (n.has("x0")) {
    const JsonValue x0 = n.member("x0");
    const json& v = x0.json();
    if (!v.is_array() || v.size() != 3 ||
        !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); }))
      x0.fail_expected("a list of 3 numbers [p, v, p_prev]");
    for (int i = 0; i < 3; ++i) c.noise.x0(i) = v[static_cast<std::size_t>(i)].get<double>();
  }
}

void parse_aie(const JsonObject& a, ChannelConfig& c) {
  a.allow_only({"ne", "nf", "Rz", "Rd", "Rtheta", "lambda", "max_abs_input", "health", "forgetting",
                "variable_forgetting"});
  if (a.has("health")) parse_aie_health(a.object("health"), c.aie.health);
  if (a.has("forgetting")) c.aie.forgetting = parse_forgetting(a.member("forgetting"));
  if (a.has("variable_forgetting"))
    parse_variable_forgetting(a.object("variable_forgetting"), c.aie.variable_forgetting);
  const int old_size = 2 * c.aie.ne + 1;
  c.aie.ne = a.integer("ne", c.aie.ne, 1, kMaxNe);
  c.aie.nf = a.integer("nf", c.aie.nf, 1, kMaxNf);
  c.aie.Rz = a.number("Rz", c.aie.Rz, rule::positive());
  c.aie.Rd = a.number("Rd", c.aie.Rd, rule::positive());
  c.aie.lambda = a.number("lambda", c.aie.lambda, rule::unit_interval_open_closed());
  c.aie.max_abs_input = a.number("max_abs_input", c.aie.max_abs_input, rule::positive());
  c.max_abs_input_given = c.max_abs_input_given || a.has("max_abs_input");
  const int size = 2 * c.aie.ne + 1;
  if (size != old_size) {
    c.aie.Rtheta =
        AieSettings<double>::ThetaMatrix::Identity(size, size) * default_rtheta_scale(c.channel);
  }
  c.aie.Rtheta = square_matrix(a, "Rtheta", c.aie.Rtheta, size);
  if (Eigen::LLT<AieSettings<double>::ThetaMatrix>(c.aie.Rtheta).info() != Eigen::Success)
    a.fail("Rtheta", "expected a positive definite matrix");
}

SurgeMeasurement parse_surge_measurement(const JsonValue& value) {
  const json& v = value.json();
  if (v == "gps_difference") return SurgeMeasurement::kGpsDifference;
  if (v == "sog") return SurgeMeasurement::kSog;
  value.fail_expected("\"gps_difference\" or \"sog\"");
}

void parse_channel(const JsonObject& node, ChannelConfig& c, double step_s) {
  const bool surge = c.channel == Channel::kSurge;
  // Sections whose keys are independent bind declaratively; the others check across keys.
  JsonFields fields = {
      {"model", [&c](const JsonValue& v) { parse_model(v.object(), c); }},
      {"noise", [&c](const JsonValue& v) { parse_noise(v.object(), c); }},
      {"aie", [&c](const JsonValue& v) { parse_aie(v.object(), c); }},
      {"kf", bind_object(config_parameters::bind_parameters(kf_parameters(), c))},
      {"augkf", bind_object(config_parameters::bind_parameters(augkf_parameters(), c.augkf))},
  };
  if (surge) {
    fields.push_back(
        {"measurement", [&c](const JsonValue& v) { c.measurement = parse_surge_measurement(v); }});
  }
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
  return measurement == SurgeMeasurement::kSog ? "sog" : "gps_difference";
}

Config default_config() {
  Config config;
  config.surge = default_channel(Channel::kSurge);
  config.heading = default_channel(Channel::kHeading);
  return config;
}

Config with_surge_measurement(Config config, SurgeMeasurement measurement) {
  config.surge.measurement = measurement;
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
  root.allow_only({"step_s", "max_gap_s", "columns", "units", "commands", "drop_repeated_fixes",
                   "hdf5", "ulog", "dataflash", "surge", "heading", "navigation", kProvenanceKey});
  // Where a written file came from (tune's inputs): a record for the reader, no setting.
  if (root.has(kProvenanceKey)) (void)root.object(kProvenanceKey);
  // Bounded so that the work per log row (at most max_gap_s / step_s grid steps) and the number of
  // grid steps are bounded by the log's size, never by these values (docs/cli.md).
  config.step_s =
      root.number("step_s", config.step_s, rule::range(1e-3, 60.0).described(" (seconds)"));
  config.max_gap_s =
      root.number("max_gap_s", config.max_gap_s, rule::range(1e-3, 3600.0).described(" (seconds)"));
  parse_csv_layout(root, config);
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
  for (const std::string& message : overrides)
    std::cerr << "jaia-aie: warning: " << message << '\n';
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
