// The root's own keys: the grid (step_s, max_gap_s) and a CSV log's layout ("columns", "units",
// "commands", "drop_repeated_fixes"; docs/configuration.md, "Foreign CSV logs"), each declared
// once (config_parameters.hpp); the commands' cross-key rules follow parsing.
#include <string>
#include <vector>

#include "config/config_sections.hpp"
#include "log/units.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
namespace rule = number_rule;
using config_parameters::Custom;
using config_parameters::Parameters;

namespace {

// A servo pulse: 500–2500 µs covers every RC and ESC convention; a span is at most that range.
NumberRule neutral_rule() { return rule::range(500.0, 2500.0).described(" (µs)"); }
NumberRule span_rule() { return rule::range(1.0, 1000.0).described(" (µs)"); }

/// A column name: a non-empty string; declared as a Custom of the struct that holds it.
std::string column_of(const JsonValue& v) {
  if (!v.json().is_string() || v.json().get<std::string>().empty())
    v.fail_expected("the log's column name (a non-empty string)");
  return v.json().get<std::string>();
}

void require(const JsonObject& node, const char* key) {
  if (!node.has(key)) node.fail(key, "missing: expected the log's column name (a string)");
}

const NumberRule kNotNumeric{};  // a string or a flag: no number to check
constexpr const char* kColumnValid = "the log's column name (required)";
std::string no_default(const PwmCommand&) { return "–"; }
std::string no_default_pair(const SkidSteer&) { return "–"; }

}  // namespace

const Parameters<PwmCommand>& pwm_parameters() {
  static const Parameters<PwmCommand> parameters = {
      {"pwm",
       Custom<PwmCommand>{[](const JsonValue& v, PwmCommand& c) { c.pwm = column_of(v); },
                          [](const PwmCommand& c) { return json(c.pwm); }, no_default,
                          kColumnValid},
       kNotNumeric, "", "the column of pulse widths"},
      {"neutral_us", &PwmCommand::neutral_us, neutral_rule(), "µs", "the pulse read as 0 %"},
      {"span_us", &PwmCommand::span_us, span_rule(), "µs",
       "the distance from neutral read as 100 %"},
      {"reversed", &PwmCommand::reversed, kNotNumeric, "",
       "a pulse above neutral is a negative command"},
  };
  return parameters;
}

const Parameters<SkidSteer>& skid_steer_parameters() {
  static const Parameters<SkidSteer> parameters = {
      {"left",
       Custom<SkidSteer>{[](const JsonValue& v, SkidSteer& s) { s.left = column_of(v); },
                         [](const SkidSteer& s) { return json(s.left); }, no_default_pair,
                         kColumnValid},
       kNotNumeric, "", "the left thruster's column of pulse widths"},
      {"right",
       Custom<SkidSteer>{[](const JsonValue& v, SkidSteer& s) { s.right = column_of(v); },
                         [](const SkidSteer& s) { return json(s.right); }, no_default_pair,
                         kColumnValid},
       kNotNumeric, "", "the right thruster's column of pulse widths, not the left's"},
      {"neutral_us", &SkidSteer::neutral_us, neutral_rule(), "µs",
       "the pulse read as 0 %, both thrusters"},
      {"span_us", &SkidSteer::span_us, span_rule(), "µs",
       "the distance from neutral read as 100 %, both thrusters"},
      {"left_reversed", &SkidSteer::left_reversed, kNotNumeric, "",
       "the left thruster's pulse above neutral is a negative command"},
      {"right_reversed", &SkidSteer::right_reversed, kNotNumeric, "",
       "the right thruster's pulse above neutral is a negative command"},
      {"rudder_reversed", &SkidSteer::rudder_reversed, kNotNumeric, "",
       "rudder = (right − left) / 2 instead of (left − right) / 2"},
  };
  return parameters;
}

namespace {

// The keys are declared; a column is required, and the two thrusters are two columns.
PwmCommand parse_pwm(const JsonObject& node) {
  PwmCommand c;
  config_parameters::check_keys(pwm_parameters(), node);
  require(node, "pwm");
  config_parameters::parse_parameters(pwm_parameters(), node, c);
  return c;
}

SkidSteer parse_skid_steer(const JsonObject& node) {
  SkidSteer s;
  config_parameters::check_keys(skid_steer_parameters(), node);
  require(node, "left");
  (void)column_of(node.member("left"));  // a bad left is named before a missing right
  require(node, "right");
  config_parameters::parse_parameters(skid_steer_parameters(), node, s);
  if (s.left == s.right) node.fail("right", "the same column as 'left': expected two thrusters");
  return s;
}

/// One source per command: the PWM mappings or the skid steer, and never a mapped column too.
void check_commands(const JsonObject& node, const std::map<std::string, std::string>& columns,
                    const CommandMapping& commands) {
  if (commands.skid_steer && (commands.throttle || commands.rudder))
    node.fail("skid_steer", "gives both commands: leave out 'throttle' and 'rudder' with it");
  const char* throttle_key = commands.throttle ? "throttle" : "skid_steer";
  const char* rudder_key = commands.rudder ? "rudder" : "skid_steer";
  const bool throttle = commands.throttle || commands.skid_steer;
  const bool rudder = commands.rudder || commands.skid_steer;
  if (throttle && columns.count("throttle_pct") > 0)
    node.fail(throttle_key, "feeds throttle_pct, which columns.throttle_pct maps too: give one");
  if (rudder && columns.count("rudder_pct") > 0)
    node.fail(rudder_key, "feeds rudder_pct, which columns.rudder_pct maps too: give one");
}

json pwm_json(const std::optional<PwmCommand>& c) {
  return c ? config_parameters::parameters_json(pwm_parameters(), *c) : json(nullptr);
}

void parse_columns(const JsonValue& value, Config& config) {
  const JsonObject columns = value.object();
  columns.allow_only(canonical_columns());
  for (const auto& item : columns.json().items()) {
    if (!item.value().is_string() || item.value().get<std::string>().empty())
      columns.member(item.key()).fail_expected("the log's column name (a non-empty string)");
    config.columns[item.key()] = item.value().get<std::string>();
  }
}

void parse_units(const JsonValue& value, Config& config) {
  const JsonObject units = value.object();
  std::vector<std::string> keys;
  for (const auto& [field, choices] : log::unit_choices())
    keys.emplace_back(log::kColumns[static_cast<std::size_t>(field)].name);
  units.allow_only(keys);
  for (const auto& item : units.json().items()) {
    const int field = log::field_of(item.key());
    std::string expected;
    for (const log::UnitChoice& choice : *log::unit_choices_of(field))
      expected += (expected.empty() ? "\"" : ", \"") + std::string(choice.name) + "\"";
    if (!item.value().is_string() ||
        log::unit_factor(field, item.value().get<std::string>()) == 0.0)
      units.member(item.key()).fail_expected("one of " + expected);
    config.units[item.key()] = item.value().get<std::string>();
  }
}

/// The units' valid cell: each column's choices, as log/units.hpp declares them.
std::string units_valid() {
  std::string out = "canonical name → unit:";
  const char* separator = " ";
  for (const auto& [field, choices] : log::unit_choices()) {
    out +=
        separator + std::string("`") + log::kColumns[static_cast<std::size_t>(field)].name + "`: ";
    std::string names;
    for (const log::UnitChoice& choice : *log::unit_choices_of(field))
      names += (names.empty() ? "`\"" : ", `\"") + std::string(choice.name) + "\"`";
    out += names;
    separator = "; ";
  }
  return out;
}

json string_map_json(const std::map<std::string, std::string>& map) {
  json out = json::object();
  for (const auto& [key, value] : map) out[key] = value;
  return out;
}

json skid_steer_json(const std::optional<SkidSteer>& s) {
  return s ? config_parameters::parameters_json(skid_steer_parameters(), *s) : json(nullptr);
}

// A command block given as null leaves the command as it was (an earlier file's).
const Custom<Config> kColumns = {parse_columns,
                                 [](const Config& c) { return string_map_json(c.columns); },
                                 nullptr, "canonical name → non-empty string"};
const Custom<Config> kUnits = {parse_units,
                               [](const Config& c) { return string_map_json(c.units); }, nullptr,
                               nullptr, units_valid};
const Custom<Config> kThrottle = {[](const JsonValue& v, Config& c) {
                                    if (!v.json().is_null())
                                      c.commands.throttle = parse_pwm(v.object());
                                  },
                                  [](const Config& c) { return pwm_json(c.commands.throttle); },
                                  nullptr, "an object: the keys `commands.throttle.*` below"};
const Custom<Config> kRudder = {[](const JsonValue& v, Config& c) {
                                  if (!v.json().is_null())
                                    c.commands.rudder = parse_pwm(v.object());
                                },
                                [](const Config& c) { return pwm_json(c.commands.rudder); },
                                nullptr, "an object: the keys of `commands.throttle`"};
const Custom<Config> kSkidSteer = {
    [](const JsonValue& v, Config& c) {
      if (!v.json().is_null()) c.commands.skid_steer = parse_skid_steer(v.object());
    },
    [](const Config& c) { return skid_steer_json(c.commands.skid_steer); }, nullptr,
    "an object: the keys `commands.skid_steer.*` below"};

const NumberRule kNoNumber{};  // a flag or a custom value: no number to check

}  // namespace

const Parameters<Config>& root_parameters() {
  // step_s and max_gap_s are bounded so that the work per log row (at most max_gap_s / step_s
  // grid steps) and the number of grid steps are bounded by the log's size (docs/cli.md).
  static const Parameters<Config> parameters = {
      {"step_s", &Config::step_s, rule::range(1e-3, 60.0).described(" (seconds)"), "s",
       "the grid step `T` (the paper's)"},
      {"max_gap_s", &Config::max_gap_s, rule::range(1e-3, 3600.0).described(" (seconds)"), "s",
       "the longest gap between two samples that is still interpolated "
       "([algorithm.md §2](algorithm.md#2-measurements-from-a-log))"},
      {"columns", kColumns, kNoNumber, "",
       "the log's own column names for canonical columns, e.g. `{\"lat_deg\": \"Latitude\"}`. The "
       "keys must be canonical column names ([cli.md](cli.md#input-logs)). A mapped column "
       "missing from the log's header is an error."},
      {"units", kUnits, kNoNumber, "",
       "the unit a CSV column is in, when not the canonical one; its values are converted before "
       "the range checks ([Foreign CSV logs](#foreign-csv-logs))"},
      {"commands.throttle", kThrottle, kNoNumber, "",
       "a command logged as a servo pulse width: % = ±(pwm − `neutral_us`) / `span_us` × 100"},
      {"commands.rudder", kRudder, kNoNumber, "", "as `commands.throttle`, for the rudder"},
      {"commands.skid_steer", kSkidSteer, kNoNumber, "",
       "two thrusters: each pulse width as above, then `throttle_pct` = (left + right) / 2 and "
       "`rudder_pct` = (left − right) / 2, or (right − left) / 2 with `rudder_reversed`; not with "
       "`commands.throttle`/`rudder` nor a mapped `throttle_pct`/`rudder_pct`"},
      {"drop_repeated_fixes", &Config::drop_repeated_fixes, kNoNumber, "",
       "a fix whose latitude and longitude equal the last fix kept is a held copy (a table "
       "written faster than its GPS), dropped with a count in the warnings"},
  };
  return parameters;
}

const std::vector<std::string>& root_sections() {
  static const std::vector<std::string> sections = {"hdf5",    "ulog",       "dataflash",   "surge",
                                                    "heading", "navigation", kProvenanceKey};
  return sections;
}

void parse_root(const JsonObject& root, Config& config) {
  config_parameters::parse_parameters(root_parameters(), root, config, root_sections());
  if (root.has("commands"))
    check_commands(root.object("commands"), config.columns, config.commands);
}

void root_json(const Config& config, json& out) {
  const json own = config_parameters::parameters_json(root_parameters(), config);
  for (const auto& item : own.items()) out[item.key()] = item.value();
}

}  // namespace jaia_aie::config_sections
