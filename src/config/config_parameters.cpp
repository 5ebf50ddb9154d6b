#include "config/config_parameters.hpp"

#include <cmath>

#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "config/config.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie {

namespace config_parameters {

NumberRule integer_rule(int low, int high) {
  return {[low, high](double x) { return x >= low && x <= high; },
          "an integer from " + std::to_string(low) + " to " + std::to_string(high)};
}

namespace detail {

int integer_of(const JsonValue& v, const NumberRule& rule) {
  if (!v.json().is_number_integer()) v.fail_expected(rule.expectation);
  const auto x = v.json().get<long long>();
  if (!rule.valid(static_cast<double>(x))) v.fail_expected(rule.expectation);
  return static_cast<int>(x);
}

JsonBinder bind_value(double& target, const NumberRule& rule) { return bind_number(target, rule); }

JsonBinder bind_value(std::optional<double>& target, const NumberRule& rule) {
  return [&target, rule](const JsonValue& v) {
    if (v.json().is_null())
      target.reset();
    else
      target = v.number(rule);
  };
}

JsonBinder bind_value(bool& target, const NumberRule&) {
  return [&target](const JsonValue& v) {
    if (!v.json().is_boolean()) v.fail_expected("true or false");
    target = v.json().get<bool>();
  };
}

JsonBinder bind_value(std::optional<bool>& target, const NumberRule&) {
  return [&target](const JsonValue& v) {
    if (v.json().is_null())
      target.reset();
    else if (v.json().is_boolean())
      target = v.json().get<bool>();
    else
      v.fail_expected("true, false or null");
  };
}

JsonBinder bind_value(int& target, const NumberRule& rule) {
  return [&target, rule](const JsonValue& v) { target = integer_of(v, rule); };
}

JsonBinder bind_value(std::optional<int>& target, const NumberRule& rule) {
  return [&target, rule](const JsonValue& v) {
    if (v.json().is_null())
      target.reset();
    else
      target = integer_of(v, rule);
  };
}

nlohmann::json json_of(double value) { return value; }
nlohmann::json json_of(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}
nlohmann::json json_of(bool value) { return value; }
nlohmann::json json_of(const std::optional<bool>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}
nlohmann::json json_of(int value) { return value; }
nlohmann::json json_of(const std::optional<int>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::pair<std::string, std::string> split_key(const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return {"", key};
  return {key.substr(0, dot), key.substr(dot + 1)};
}

std::string default_cell(const nlohmann::json& value) {
  if (value.is_null() || value.is_string() || value.is_structured())
    return "`" + dump_json(value) + "`";
  // A whole number as the docs write it (120, not 120.0).
  if (value.is_number_float() && std::abs(value.get<double>()) < 1e15 &&
      value.get<double>() == std::trunc(value.get<double>()))
    return std::to_string(static_cast<long long>(value.get<double>()));
  return dump_json(value);
}

std::string valid_cell(const NumberRule& rule, const FieldKind& kind) {
  std::string valid = kind.flag ? "true, false" : rule.expectation;
  if (kind.integer && valid.rfind("an ", 0) == 0)
    valid = valid.substr(3);  // "integer from 0 to 14"
  if (kind.number) {
    // The parser's words without "a number": "> 0", "in (0, 1]", "from 1 to 2", or "finite".
    const std::string prefix = "a number";
    if (valid.rfind(prefix, 0) == 0) valid = valid.substr(prefix.size());
    if (!valid.empty() && valid[0] == ' ') valid = valid.substr(1);
    if (valid.empty()) valid = "finite";
    if (valid == "a non-zero number") valid = "≠ 0";
    if (valid.rfind(">= ", 0) == 0) valid = "≥ " + valid.substr(3);
  }
  if (kind.optional) valid += kind.flag ? ", `null`" : " or `null`";
  return valid;
}

}  // namespace detail
}  // namespace config_parameters

std::string config_table(const std::string& section) {
  using config_parameters::kTableHeader;
  using config_parameters::parameters_rows;
  using namespace config_sections;
  const Config d = default_config();
  if (section == "root")
    return kTableHeader + parameters_rows(root_parameters(), {d}) +
           parameters_rows(pwm_parameters(), {PwmCommand{}}, "commands.throttle.") +
           parameters_rows(skid_steer_parameters(), {SkidSteer{}}, "commands.skid_steer.") +
           parameters_rows(hdf5_parameters(), {d.hdf5}, "hdf5.") +
           parameters_rows(ulog_parameters(), {d.ulog}, "ulog.") +
           parameters_rows(dataflash_parameters(), {d.dataflash}, "dataflash.") +
           parameters_rows(surge_parameters(), {d.surge}, "surge.");
  if (section == "model")
    return kTableHeader + parameters_rows(model_parameters(), {d.surge.model, d.heading.model}) +
           parameters_rows(physical_model_parameters(Channel::kSurge), {physical_model_not_given()},
                           "surge.model.") +
           parameters_rows(physical_model_parameters(Channel::kHeading),
                           {physical_model_not_given()}, "heading.model.");
  if (section == "noise")
    return kTableHeader + parameters_rows(noise_parameters(), {d.surge.noise, d.heading.noise});
  if (section == "aie")
    return kTableHeader + parameters_rows(aie_parameters(), {d.surge.aie, d.heading.aie}) +
           parameters_rows(aie_health_parameters(), {d.surge.aie.health, d.heading.aie.health},
                           "health.") +
           parameters_rows(variable_forgetting_parameters(),
                           {d.surge.aie.variable_forgetting, d.heading.aie.variable_forgetting},
                           "variable_forgetting.");
  if (section == "kf")
    return kTableHeader + parameters_rows(kf_parameters(), {d.surge.kf, d.heading.kf});
  if (section == "augkf")
    return kTableHeader + parameters_rows(augkf_parameters(), {d.surge.augkf, d.heading.augkf});
  if (section == "navigation")
    return kTableHeader + parameters_rows(navigation_config_parameters());
  throw InputError(
      "--config-table: expected root, model, noise, aie, kf, augkf or navigation, got '" + section +
      "'");
}

}  // namespace jaia_aie
