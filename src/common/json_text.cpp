#include "common/json_text.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>

#include "common/errors.hpp"

namespace jaia_aie {

std::string dump_json(const nlohmann::json& document, int indent) {
  return document.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

namespace {

nlohmann::ordered_json leading_keys(const nlohmann::json& value,
                                    std::initializer_list<std::string_view> lead) {
  if (value.is_array()) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const nlohmann::json& item : value) out.push_back(leading_keys(item, lead));
    return out;
  }
  if (!value.is_object()) return nlohmann::ordered_json(value);
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const std::string_view key : lead) {
    const auto it = value.find(std::string(key));
    if (it != value.end()) out[std::string(key)] = leading_keys(*it, lead);
  }
  for (const auto& [key, item] : value.items())
    if (!out.contains(key)) out[key] = leading_keys(item, lead);
  return out;
}

}  // namespace

std::string dump_json_leading(const nlohmann::json& document, int indent,
                              std::initializer_list<std::string_view> lead) {
  return leading_keys(document, lead)
      .dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

namespace {

/// 1-based line and column of the 0-based byte `offset` in `text`.
std::pair<std::int64_t, std::int64_t> line_and_column(const std::string& text, std::size_t offset) {
  std::int64_t line = 1;
  std::int64_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

bool starts_number(char c) { return c == '-' || (c >= '0' && c <= '9'); }
bool in_number(char c) { return starts_number(c) || c == '+' || c == '.' || c == 'e' || c == 'E'; }

/// Checks what nlohmann-json would accept but the rest of the program cannot handle: nesting
/// deeper than kMaxJsonDepth and numbers that overflow a double. Syntax is left to the parser
/// (whose messages are better); this scan only tracks strings, brackets and number tokens.
void check_depth_and_numbers(const std::string& text, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        const auto [line, column] = line_and_column(text, i);
        throw_input_error(file, line, column,
                          "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                              " levels of arrays and objects");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (starts_number(c)) {
      std::size_t end = i;
      while (end < text.size() && in_number(text[end])) ++end;
      const std::string token = text.substr(i, end - i);
      // strtod in the C locale (the program never sets another): overflow gives ±HUGE_VAL.
      if (std::isinf(std::strtod(token.c_str(), nullptr))) {
        const auto [line, column] = line_and_column(text, i);
        throw_input_error(file, line, column,
                          "number " + token +
                              " is too large (expected a finite number, "
                              "at most about 1.8e308 in magnitude)");
      }
      i = end - 1;
    }
  }
}

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  check_depth_and_numbers(text, file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    // error.byte is the 1-based index of the offending byte.
    const auto [line, column] = line_and_column(text, error.byte > 0 ? error.byte - 1 : 0);
    std::string what = error.what();
    // nlohmann's message starts "[json.exception.parse_error.101] parse error at line ...: ".
    const auto detail = what.find("syntax error");
    throw_input_error(
        file, line, column,
        "invalid JSON: " + (detail == std::string::npos ? what : what.substr(detail)));
  } catch (const nlohmann::json::exception& error) {
    // Anything else the parser rejects is still the document's fault, not the program's.
    throw InputError(file + ": invalid JSON: " + error.what());
  }
}

}  // namespace jaia_aie
