#include "common/json_binding.hpp"

#include <algorithm>
#include <cmath>

#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "common/number_format.hpp"

namespace jaia_aie {

namespace {

/// A range's bound as people write it: "1e5", "1e-4", "0.05" (shortest, without "e+0").
std::string bound_text(double value) {
  std::string text = shortest(value);
  const auto e = text.find('e');
  if (e == std::string::npos) return text;
  std::size_t digits = e + 1;
  std::string sign;
  if (text[digits] == '+' || text[digits] == '-') {
    if (text[digits] == '-') sign = "-";
    ++digits;
  }
  while (digits + 1 < text.size() && text[digits] == '0') ++digits;
  return text.substr(0, e + 1) + sign + text.substr(digits);
}

}  // namespace

namespace number_rule {
NumberRule finite() {
  return {[](double) { return true; }, "a number"};
}
NumberRule positive() {
  return {[](double x) { return x > 0.0; }, "a number > 0"};
}
NumberRule non_negative() {
  return {[](double x) { return x >= 0.0; }, "a number >= 0"};
}
NumberRule non_zero() {
  return {[](double x) { return x != 0.0; }, "a non-zero number"};
}
NumberRule probability() {
  return {[](double x) { return x >= 0.0 && x <= 1.0; }, "a number in [0, 1]"};
}
NumberRule unit_interval_open_closed() {
  return {[](double x) { return x > 0.0 && x <= 1.0; }, "a number in (0, 1]"};
}
NumberRule range(double low, double high) {
  return {[low, high](double x) { return x >= low && x <= high; },
          "a number from " + bound_text(low) + " to " + bound_text(high)};
}
NumberRule zero_or_range(double low, double high) {
  return {[low, high](double x) { return x == 0.0 || (x >= low && x <= high); },
          "0 (off) or a number from " + bound_text(low) + " to " + bound_text(high)};
}
}  // namespace number_rule

std::string describe_json(const nlohmann::json& value) {
  std::string text = dump_json(value);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// ---- JsonValue ----

JsonValue::JsonValue(const nlohmann::json& value, std::string source, std::string path)
    : value_(value), source_(std::move(source)), path_(std::move(path)) {}

std::string JsonValue::where() const {
  return path_.empty() ? source_ : source_ + ": key '" + path_ + "'";
}

void JsonValue::fail(const std::string& what) const { throw InputError(where() + ": " + what); }

void JsonValue::fail_expected(const std::string& expectation) const {
  fail("expected " + expectation + ", got " + describe_json(value_));
}

double JsonValue::number(const NumberRule& rule) const {
  if (!value_.is_number()) fail_expected(rule.expectation);
  const double x = value_.get<double>();
  if (!std::isfinite(x) || !rule.valid(x)) fail_expected(rule.expectation);
  return x;
}

long long JsonValue::integer(long long low, long long high) const {
  const std::string expectation =
      "an integer from " + std::to_string(low) + " to " + std::to_string(high);
  if (!value_.is_number_integer()) fail_expected(expectation);
  const auto x = value_.get<long long>();
  if (x < low || x > high) fail_expected(expectation);
  return x;
}

std::uint64_t JsonValue::unsigned_integer(std::uint64_t high,
                                          const std::string& expectation) const {
  // nlohmann-json stores every non-negative integer as unsigned.
  if (!value_.is_number_unsigned() || value_.get<std::uint64_t>() > high) {
    fail_expected(expectation);
  }
  return value_.get<std::uint64_t>();
}

std::string JsonValue::text(const std::string& expectation) const {
  if (!value_.is_string()) fail_expected(expectation);
  return value_.get<std::string>();
}

JsonObject JsonValue::object() const { return JsonObject(value_, source_, path_); }

// ---- JsonObject ----

JsonObject::JsonObject(const nlohmann::json& value, std::string source, std::string path)
    : JsonValue(value, std::move(source), std::move(path)) {
  if (value_.is_object()) return;
  if (path_.empty()) fail_expected("a JSON object at the top level");
  fail_expected("an object");
}

JsonValue JsonObject::member(const std::string& key) const {
  return JsonValue(value_.at(key), source_, path_.empty() ? key : path_ + "." + key);
}

void JsonObject::fail(const std::string& key, const std::string& what) const {
  JsonValue(value_, source_, path_.empty() ? key : path_ + "." + key).fail(what);
}

void JsonObject::allow_only(const std::vector<std::string>& known) const {
  for (const auto& item : value_.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const auto& key : known) list += (list.empty() ? "" : ", ") + key;
    fail(item.key(), "unknown key (known here: " + list + ")");
  }
}

void JsonObject::bind(const JsonFields& fields) const {
  std::vector<std::string> known;
  known.reserve(fields.size());
  for (const auto& field : fields) known.push_back(field.first);
  allow_only(known);
  for (const auto& item : value_.items()) {
    const auto field = std::find_if(fields.begin(), fields.end(),
                                    [&](const auto& entry) { return entry.first == item.key(); });
    field->second(member(item.key()));
  }
}

double JsonObject::number(const std::string& key, double fallback, const NumberRule& rule) const {
  return has(key) ? member(key).number(rule) : fallback;
}

int JsonObject::integer(const std::string& key, int fallback, int low, int high) const {
  return has(key) ? static_cast<int>(member(key).integer(low, high)) : fallback;
}

// ---- binders ----

JsonBinder bind_number(double& target, NumberRule rule) {
  return [&target, rule = std::move(rule)](const JsonValue& value) { target = value.number(rule); };
}

JsonBinder bind_object(JsonFields fields) {
  return [fields = std::move(fields)](const JsonValue& value) { value.object().bind(fields); };
}

}  // namespace jaia_aie
