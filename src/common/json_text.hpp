#pragma once
// JSON text: parsing a document with errors that name FILE:LINE:COLUMN, and the numbers the
// output documents write.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace jaia_aie {

/// The deepest nesting of arrays and objects a document may have. The configuration and the
/// scenario nest 4 levels at most; the bound keeps the recursive JSON code (destruction,
/// printing a value in a message) far from the stack's limit whatever the input.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text` (read from `file`). Throws InputError "FILE:LINE:COLUMN: ..." on a syntax
/// error ("invalid JSON: ..."), on nesting deeper than kMaxJsonDepth, and on a number too large
/// for a double (e.g. 1e999).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

/// The text of an output document. Strings that are not UTF-8 (a file name or a log's column
/// header in Latin-1, say) are written with U+FFFD for each bad byte, never an exception.
std::string dump_json(const nlohmann::json& document, int indent = -1);

/// dump_json with the object keys named in `lead` first, in that order, at every depth; the
/// others follow in the usual (sorted) order. For documents a person reads from the top.
std::string dump_json_leading(const nlohmann::json& document, int indent,
                              std::initializer_list<std::string_view> lead);

/// A number for an output document: null when it is not finite (JSON has no NaN or infinity;
/// the outputs write null for "not available").
nlohmann::json number_or_null(double value);

}  // namespace jaia_aie
