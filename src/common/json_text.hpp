#pragma once
// Parsing a JSON document from text with errors that name FILE:LINE:COLUMN.
#include <nlohmann/json.hpp>
#include <string>

namespace jaia_aie {

/// Parses `text` (read from `file`); a syntax error throws InputError
/// "FILE:LINE:COLUMN: invalid JSON: ...".
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

}  // namespace jaia_aie
