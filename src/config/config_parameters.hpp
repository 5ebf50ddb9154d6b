#pragma once
// One declaration per configuration parameter (its JSON key, its field, its range, its unit and
// its meaning), from which the section's parsing, its JSON for --effective-config and tune, and
// its table in docs/configuration.md all come. The default is the field's own (the struct's
// default member initialiser), so it has one home too. Model: PX4 ekf2's params_*.yaml.
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/json_binding.hpp"

namespace jaia_aie::config_parameters {

/// A parameter whose JSON is not one number or flag (an enumeration, a per-quality block): how
/// it is read and written, its default's text (nullptr: write(defaults)) and what is valid.
template <class Owner>
struct Custom {
  void (*parse)(const JsonValue& value, Owner& owner);
  nlohmann::json (*write)(const Owner& owner);
  std::string (*default_text)(const Owner& defaults);
  const char* valid;
  std::string (*valid_text)() = nullptr;  ///< instead of `valid`, text made from other tables
};

/// A field one struct down, (owner.*group).*member, for a key "group.key" whose C++ nests as the
/// JSON does: nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::speed>() is
/// "process_noise.speed".
template <class Owner, class T>
struct Nested {
  T& (*of)(Owner& owner);
  const T& (*of_const)(const Owner& owner);
};

namespace detail {
template <class MemberPointer>
struct member_pointer;
template <class Class, class T>
struct member_pointer<T Class::*> {
  using owner = Class;
  using type = T;
};
}  // namespace detail

template <auto Group, auto Member>
auto nested() {
  using Owner = typename detail::member_pointer<decltype(Group)>::owner;
  using T = typename detail::member_pointer<decltype(Member)>::type;
  return Nested<Owner, T>{[](Owner& o) -> T& { return (o.*Group).*Member; },
                          [](const Owner& o) -> const T& { return (o.*Group).*Member; }};
}

template <class Owner>
struct Parameter {
  using Field =
      std::variant<double Owner::*, std::optional<double> Owner::*, bool Owner::*,
                   std::optional<bool> Owner::*, int Owner::*, std::optional<int> Owner::*,
                   Nested<Owner, double>, Nested<Owner, std::optional<double>>, Nested<Owner, bool>,
                   Nested<Owner, std::optional<bool>>, Nested<Owner, int>,
                   Nested<Owner, std::optional<int>>, Custom<Owner>>;
  /// The key under the section: "sog_sd_mps", or "group.key" (one level of nesting).
  const char* key;
  Field field;
  NumberRule rule;  ///< numbers only (integer_rule for an int): what is valid, also the table's
  const char* unit;
  const char* meaning;
};

template <class Owner>
using Parameters = std::vector<Parameter<Owner>>;

/// An int field's rule: "an integer from LOW to HIGH", as JsonValue::integer words it.
NumberRule integer_rule(int low, int high);

namespace detail {

/// An int in the rule's range, with JsonValue::integer's message.
int integer_of(const JsonValue& v, const NumberRule& rule);

/// A field's value type (double, std::optional<int>, ...); Custom: void.
template <class Field>
struct value_of {
  using type = void;
};
template <class Owner, class T>
struct value_of<T Owner::*> {
  using type = T;
};
template <class Owner, class T>
struct value_of<Nested<Owner, T>> {
  using type = T;
};
template <class Field>
using value_t = typename value_of<Field>::type;

/// The value a plain or nested field refers to in `owner`.
template <class Owner, class T>
T& field_ref(T Owner::*field, Owner& owner) {
  return owner.*field;
}
template <class Owner, class T>
const T& field_ref(T Owner::*field, const Owner& owner) {
  return owner.*field;
}
template <class Owner, class T>
T& field_ref(const Nested<Owner, T>& field, Owner& owner) {
  return field.of(owner);
}
template <class Owner, class T>
const T& field_ref(const Nested<Owner, T>& field, const Owner& owner) {
  return field.of_const(owner);
}

/// Where the parameter's value is in `owner` (nullptr for a Custom value): key_of's identity.
template <class Owner>
const void* address_in(const typename Parameter<Owner>::Field& field, const Owner& owner) {
  return std::visit(
      [&owner](const auto& f) -> const void* {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, Custom<Owner>>)
          return nullptr;
        else
          return &field_ref(f, owner);
      },
      field);
}

/// The binder and the JSON of one value, by its type: defined once in config_parameters.cpp
/// rather than in every section's instantiation of binder and value_json (their closures and
/// std::function handlers were a third of the config library's compile time).
JsonBinder bind_value(double& target, const NumberRule& rule);
JsonBinder bind_value(std::optional<double>& target, const NumberRule& rule);
JsonBinder bind_value(bool& target, const NumberRule& rule);
JsonBinder bind_value(std::optional<bool>& target, const NumberRule& rule);
JsonBinder bind_value(int& target, const NumberRule& rule);
JsonBinder bind_value(std::optional<int>& target, const NumberRule& rule);
nlohmann::json json_of(double value);
nlohmann::json json_of(const std::optional<double>& value);
nlohmann::json json_of(bool value);
nlohmann::json json_of(const std::optional<bool>& value);
nlohmann::json json_of(int value);
nlohmann::json json_of(const std::optional<int>& value);

template <class Owner>
JsonBinder binder(const Parameter<Owner>& p, Owner& owner) {
  return std::visit(
      [&owner, &p](const auto& field) -> JsonBinder {
        if constexpr (std::is_same_v<std::decay_t<decltype(field)>, Custom<Owner>>)
          return [&owner, parse = field.parse](const JsonValue& v) { parse(v, owner); };
        else
          return bind_value(field_ref(field, owner), p.rule);
      },
      p.field);
}

template <class Owner>
nlohmann::json value_json(const Parameter<Owner>& p, const Owner& owner) {
  return std::visit(
      [&owner](const auto& field) -> nlohmann::json {
        if constexpr (std::is_same_v<std::decay_t<decltype(field)>, Custom<Owner>>)
          return field.write(owner);
        else
          return json_of(field_ref(field, owner));
      },
      p.field);
}

/// What kind of value a field holds, for the table's "valid" cell.
struct FieldKind {
  bool number = false, integer = false, flag = false, optional = false;
};
template <class Owner>
FieldKind kind_of(const typename Parameter<Owner>::Field& field) {
  return std::visit(
      [](const auto& f) {
        using T = value_t<std::decay_t<decltype(f)>>;
        FieldKind k;
        k.number = std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>;
        k.integer = std::is_same_v<T, int> || std::is_same_v<T, std::optional<int>>;
        k.flag = std::is_same_v<T, bool> || std::is_same_v<T, std::optional<bool>>;
        k.optional = std::is_same_v<T, std::optional<double>> ||
                     std::is_same_v<T, std::optional<int>> ||
                     std::is_same_v<T, std::optional<bool>>;
        return k;
      },
      field);
}

/// "group.key" -> ("group", "key"); "key" -> ("", "key").
std::pair<std::string, std::string> split_key(const std::string& key);

/// The table's cells: a default value as the docs show it, and what is valid.
std::string default_cell(const nlohmann::json& value);
std::string valid_cell(const NumberRule& rule, const FieldKind& kind);

}  // namespace detail

/// The binders of `parameters` into `owner`, nested keys grouped under their group's object.
template <class Owner>
JsonFields bind_parameters(const Parameters<Owner>& parameters, Owner& owner) {
  JsonFields top;
  std::vector<std::pair<std::string, JsonFields>> groups;
  for (const Parameter<Owner>& p : parameters) {
    const auto [group, key] = detail::split_key(p.key);
    if (group.empty()) {
      top.emplace_back(key, detail::binder(p, owner));
      continue;
    }
    auto it = groups.begin();
    while (it != groups.end() && it->first != group) ++it;
    if (it == groups.end()) it = groups.insert(groups.end(), {group, {}});
    it->second.emplace_back(key, detail::binder(p, owner));
  }
  for (auto& [group, fields] : groups) top.emplace_back(group, bind_object(std::move(fields)));
  return top;
}

/// Refuses the keys of `node` other than the declared ones and `other_keys` (sections parsed by
/// the caller), and any undeclared key inside a group ("unknown key (known here: ...)").
template <class Owner>
void check_keys(const Parameters<Owner>& parameters, const JsonObject& node,
                const std::vector<std::string>& other_keys = {}) {
  std::vector<std::string> known;  // the declared keys, then the others ("known here: ...")
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  for (const Parameter<Owner>& p : parameters) {
    const auto [group, key] = detail::split_key(p.key);
    if (group.empty()) {
      known.push_back(key);
      continue;
    }
    auto it = groups.begin();
    while (it != groups.end() && it->first != group) ++it;
    if (it == groups.end()) {
      known.push_back(group);
      it = groups.insert(groups.end(), {group, {}});
    }
    it->second.push_back(key);
  }
  known.insert(known.end(), other_keys.begin(), other_keys.end());
  node.allow_only(known);
  for (const auto& [group, keys] : groups)
    if (node.has(group)) node.object(group).allow_only(keys);
}

/// Parses `node` into `owner` by the declarations, in their order (a later key may depend on an
/// earlier one: the AIE's Rtheta on ne), after check_keys.
template <class Owner>
void parse_parameters(const Parameters<Owner>& parameters, const JsonObject& node, Owner& owner,
                      const std::vector<std::string>& other_keys = {}) {
  check_keys(parameters, node, other_keys);
  for (const Parameter<Owner>& p : parameters) {
    const auto [group, key] = detail::split_key(p.key);
    if (group.empty()) {
      if (node.has(key)) detail::binder(p, owner)(node.member(key));
    } else if (node.has(group)) {
      const JsonObject inner = node.object(group);
      if (inner.has(key)) detail::binder(p, owner)(inner.member(key));
    }
  }
}

/// The section's JSON, every parameter (the shape bind_parameters reads).
template <class Owner>
nlohmann::json parameters_json(const Parameters<Owner>& parameters, const Owner& owner) {
  nlohmann::json out = nlohmann::json::object();
  for (const Parameter<Owner>& p : parameters) {
    const auto [group, key] = detail::split_key(p.key);
    (group.empty() ? out : out[group])[key] = detail::value_json(p, owner);
  }
  return out;
}

/// The markdown table's header (parameters_rows follow it).
inline const char* const kTableHeader =
    "| key | default | unit | valid | meaning |\n|---|---|---|---|---|\n";

/// The rows of docs/configuration.md's table: key (after `prefix`: "health."), default, unit,
/// valid, meaning. The default is `defaults`' value ("a; b" where they differ: the surge and
/// heading channels').
template <class Owner>
std::string parameters_rows(const Parameters<Owner>& parameters,
                            const std::vector<Owner>& defaults = {Owner{}},
                            const std::string& prefix = "") {
  std::string out;
  for (const Parameter<Owner>& p : parameters) {
    std::string default_text, valid;
    const auto* custom = std::get_if<Custom<Owner>>(&p.field);
    for (const Owner& owner : defaults) {
      const std::string cell = custom && custom->default_text
                                   ? custom->default_text(owner)
                                   : detail::default_cell(detail::value_json(p, owner));
      if (default_text.empty())
        default_text = cell;
      else if (default_text != cell)
        default_text += "; " + cell;
    }
    if (custom)
      valid = custom->valid_text ? custom->valid_text() : custom->valid;
    else
      valid = detail::valid_cell(p.rule, detail::kind_of<Owner>(p.field));
    const std::string unit = *p.unit ? std::string(" ") + p.unit + " " : " ";
    out += "| `" + prefix + p.key + "` | " + default_text + " |" + unit + "| " + valid + " | " +
           p.meaning + " |\n";
  }
  return out;
}

/// The whole table: the header and parameters_rows.
template <class Owner>
std::string parameters_table(const Parameters<Owner>& parameters,
                             const std::vector<Owner>& defaults = {Owner{}}) {
  return kTableHeader + parameters_rows(parameters, defaults);
}

/// The declared key of the field at `address_in(probe)`, `probe` a default Owner; throws
/// std::logic_error if no parameter declares that field.
template <class Owner>
std::string key_at(const Parameters<Owner>& parameters, const Owner& probe, const void* address) {
  for (const Parameter<Owner>& p : parameters)
    if (detail::address_in(p.field, probe) == address) return p.key;
  throw std::logic_error("config_parameters: a field without a declaration");
}

namespace detail {
/// A value a parameter can hold directly (not a group: its address is its first field's).
template <class T>
inline constexpr bool kIsValue =
    std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>> ||
    std::is_same_v<T, bool> || std::is_same_v<T, std::optional<bool>> || std::is_same_v<T, int> ||
    std::is_same_v<T, std::optional<int>>;
}  // namespace detail

/// The declared key of `member` ("gps_sd_m").
template <class T, class Owner>
std::string key_of(const Parameters<Owner>& parameters, T Owner::*member) {
  static_assert(detail::kIsValue<T>, "key_of: a number or flag field, not a group");
  static const Owner probe{};
  return key_at(parameters, probe, &(probe.*member));
}

/// The declared key of the nested field `group`.`member` ("process_noise.speed").
template <class Group, class T, class Owner>
std::string key_of(const Parameters<Owner>& parameters, Group Owner::*group, T Group::*member) {
  static_assert(detail::kIsValue<T>, "key_of: a number or flag field, not a group");
  static const Owner probe{};
  return key_at(parameters, probe, &((probe.*group).*member));
}

}  // namespace jaia_aie::config_parameters
