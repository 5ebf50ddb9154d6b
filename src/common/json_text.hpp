#pragma once
// JSON text: parsing a document with errors that name FILE:LINE:COLUMN, and the numbers the
// output documents write.
#include <nlohmann/json.hpp>
#include <string>

namespace jaia_aie {

/// The deepest nesting of arrays and objects a document may have. The configuration and the
/// scenario nest 4 levels at most; the bound keeps the recursive JSON code (destruction,
/// printing a value in a message) far from the stack's limit whatever the input.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text` (read from `file`). Throws InputError "FILE:LINE:COLUMN: ..." on a syntax
/// error ("invalid JSON: ..."), on nesting deeper than kMaxJsonDepth, and on a number too large
/// for a double (e.g. 1e999).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

/// A number for an output document: null when it is not finite (JSON has no NaN or infinity;
/// the outputs write null for "not available").
nlohmann::json number_or_null(double value);

}  // namespace jaia_aie
