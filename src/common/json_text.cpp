#include "common/json_text.hpp"

#include <cstdint>
#include <utility>

#include "common/errors.hpp"

namespace jaia_aie {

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

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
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
  }
}

}  // namespace jaia_aie
