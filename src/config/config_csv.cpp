// The configuration of a CSV log's own layout ("columns", "units", "commands",
// "drop_repeated_fixes"; docs/configuration.md, "Foreign CSV logs"): parsed and written here.
#include <string>
#include <vector>

#include "config/config_sections.hpp"
#include "log/units.hpp"

namespace jaia_aie::config_sections {

namespace {

using nlohmann::json;
namespace rule = number_rule;

// A servo pulse: 500–2500 µs covers every RC and ESC convention; a span is at most that range.
NumberRule neutral_rule() { return rule::range(500.0, 2500.0).described(" (µs)"); }
NumberRule span_rule() { return rule::range(1.0, 1000.0).described(" (µs)"); }

bool flag(const JsonObject& node, const std::string& key, bool fallback) {
  if (!node.has(key)) return fallback;
  const JsonValue v = node.member(key);
  if (!v.json().is_boolean()) v.fail_expected("true or false");
  return v.json().get<bool>();
}

std::string column_name(const JsonObject& node, const std::string& key) {
  if (!node.has(key)) node.fail(key, "missing: expected the log's column name (a string)");
  const JsonValue v = node.member(key);
  if (!v.json().is_string() || v.json().get<std::string>().empty())
    v.fail_expected("the log's column name (a non-empty string)");
  return v.json().get<std::string>();
}

PwmCommand parse_pwm(const JsonObject& node) {
  node.allow_only({"pwm", "neutral_us", "span_us", "reversed"});
  PwmCommand c;
  c.column = column_name(node, "pwm");
  c.neutral_us = node.number("neutral_us", c.neutral_us, neutral_rule());
  c.span_us = node.number("span_us", c.span_us, span_rule());
  c.reversed = flag(node, "reversed", c.reversed);
  return c;
}

SkidSteer parse_skid_steer(const JsonObject& node) {
  node.allow_only({"left", "right", "neutral_us", "span_us", "left_reversed", "right_reversed",
                   "rudder_reversed"});
  SkidSteer s;
  s.left = column_name(node, "left");
  s.right = column_name(node, "right");
  if (s.left == s.right) node.fail("right", "the same column as 'left': expected two thrusters");
  s.neutral_us = node.number("neutral_us", s.neutral_us, neutral_rule());
  s.span_us = node.number("span_us", s.span_us, span_rule());
  s.left_reversed = flag(node, "left_reversed", s.left_reversed);
  s.right_reversed = flag(node, "right_reversed", s.right_reversed);
  s.rudder_reversed = flag(node, "rudder_reversed", s.rudder_reversed);
  return s;
}

void parse_commands(const JsonObject& node, const std::map<std::string, std::string>& columns,
                    CommandMapping& commands) {
  node.allow_only({"throttle", "rudder", "skid_steer"});
  auto present = [&node](const char* key) { return node.has(key) && !node.json()[key].is_null(); };
  if (present("throttle")) commands.throttle = parse_pwm(node.object("throttle"));
  if (present("rudder")) commands.rudder = parse_pwm(node.object("rudder"));
  if (present("skid_steer")) commands.skid_steer = parse_skid_steer(node.object("skid_steer"));
  if (commands.skid_steer && (commands.throttle || commands.rudder))
    node.fail("skid_steer", "gives both commands: leave out 'throttle' and 'rudder' with it");
  // One source per command: a mapped column or the PWM / skid-steer mapping, never both.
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
  if (!c) return nullptr;
  return {{"pwm", c->column},
          {"neutral_us", c->neutral_us},
          {"span_us", c->span_us},
          {"reversed", c->reversed}};
}

}  // namespace

void parse_csv_layout(const JsonObject& root, Config& config) {
  if (root.has("columns")) {
    const JsonObject columns = root.object("columns");
    columns.allow_only(canonical_columns());
    for (const auto& item : columns.json().items()) {
      if (!item.value().is_string() || item.value().get<std::string>().empty())
        columns.member(item.key()).fail_expected("the log's column name (a non-empty string)");
      config.columns[item.key()] = item.value().get<std::string>();
    }
  }
  if (root.has("units")) {
    const JsonObject units = root.object("units");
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
  if (root.has("commands"))
    parse_commands(root.object("commands"), config.columns, config.commands);
  config.drop_repeated_fixes = flag(root, "drop_repeated_fixes", config.drop_repeated_fixes);
}

void csv_layout_json(const Config& config, json& out) {
  json columns = json::object();
  for (const auto& [canonical, name] : config.columns) columns[canonical] = name;
  out["columns"] = columns;
  json units = json::object();
  for (const auto& [canonical, unit] : config.units) units[canonical] = unit;
  out["units"] = units;
  json skid = nullptr;
  if (const auto& s = config.commands.skid_steer)
    skid = {{"left", s->left},
            {"right", s->right},
            {"neutral_us", s->neutral_us},
            {"span_us", s->span_us},
            {"left_reversed", s->left_reversed},
            {"right_reversed", s->right_reversed},
            {"rudder_reversed", s->rudder_reversed}};
  out["commands"] = {{"throttle", pwm_json(config.commands.throttle)},
                     {"rudder", pwm_json(config.commands.rudder)},
                     {"skid_steer", skid}};
  out["drop_repeated_fixes"] = config.drop_repeated_fixes;
}

}  // namespace jaia_aie::config_sections
