#include "config/config_parameters.hpp"

#include <cmath>

#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "config/config.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie {

namespace config_parameters::detail {

std::pair<std::string, std::string> split_key(const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return {"", key};
  return {key.substr(0, dot), key.substr(dot + 1)};
}

std::string default_cell(const nlohmann::json& value) {
  if (value.is_null() || value.is_string()) return "`" + dump_json(value) + "`";
  // A whole number as the docs write it (120, not 120.0).
  if (value.is_number_float() && std::abs(value.get<double>()) < 1e15 &&
      value.get<double>() == std::trunc(value.get<double>()))
    return std::to_string(static_cast<long long>(value.get<double>()));
  return dump_json(value);
}

std::string valid_cell(const NumberRule& rule, bool number, bool optional, bool flag) {
  std::string valid = flag ? "true, false" : rule.expectation;
  if (number) {
    // The parser's words without "a number": "> 0", "in (0, 1]", "from 1 to 2", or "finite".
    const std::string prefix = "a number";
    if (valid.rfind(prefix, 0) == 0) valid = valid.substr(prefix.size());
    if (!valid.empty() && valid[0] == ' ') valid = valid.substr(1);
    if (valid.empty()) valid = "finite";
    if (valid.rfind(">= ", 0) == 0) valid = "≥ " + valid.substr(3);
  }
  if (optional) valid += flag ? ", `null`" : " or `null`";
  return valid;
}

}  // namespace config_parameters::detail

std::string config_table(const std::string& section) {
  using config_parameters::parameters_table;
  const Config defaults = default_config();
  if (section == "navigation")
    return parameters_table(config_sections::navigation_config_parameters());
  if (section == "kf")
    return parameters_table(config_sections::kf_parameters(), {defaults.surge, defaults.heading});
  if (section == "augkf")
    return parameters_table(config_sections::augkf_parameters(),
                            {defaults.surge.augkf, defaults.heading.augkf});
  throw InputError("--config-table: expected navigation, kf or augkf, got '" + section + "'");
}

}  // namespace jaia_aie
