#pragma once
// The one CSV dialect of every reader (logs, identification tables); docs/outputs.md describes it.
//  - One header row naming the columns, then one row per sample, fields separated by ','.
//  - A UTF-8 byte-order mark before the header is skipped; so is a '\r' before each '\n'.
//  - Blank lines and lines whose first non-blank character is '#' are skipped (comments).
//  - A cell is trimmed of spaces and tabs, then of one pair of enclosing double quotes (there is
//    no escaping: a quoted cell cannot hold a comma).
//  - A missing value is an empty cell or one of the words nan, null, na (any case).
//  - A number is what std::from_chars reads (decimal or exponent form, optional leading '+'),
//    and must be finite.
//  - Errors read "FILE:LINE:COLUMN: what" (common/errors.hpp); LINE is the 1-based line of the
//    file (skipped lines counted), COLUMN the 1-based character position where the cell begins
//    (the character after its comma; BOM not counted), or absent when the error concerns the line.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace jaia_aie::csv {

/// The cell's text without surrounding blanks and quotes. (Inline: it runs on every cell.)
inline std::string_view trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

/// True for a trimmed cell that holds no value: "", nan, null, na (any case).
inline bool is_missing(std::string_view s) {
  if (s.empty()) return true;
  if (s.size() > 4 || (s[0] | 0x20) != 'n') return false;  // fast path for numbers
  std::string lower(s);
  for (char& c : lower)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return lower == "nan" || lower == "null" || lower == "na";
}

/// Parses a trimmed cell as a finite number; false if it is not one.
bool parse_number(std::string_view trimmed, double& value);

/// "column 'NAME': expected a finite number (or an empty/nan/null/na cell), got 'TEXT'".
std::string expected_number_message(std::string_view column_name, std::string_view text);

/// "expected N fields as in the header, found M" (M may be a word, e.g. "more").
std::string field_count_message(std::size_t expected, const std::string& found);

/// Calls on_cell(raw_cell, column) for each comma-separated cell of `line`, column being the
/// 1-based character position where the cell begins; returns the number of cells.
template <class OnCell>
std::size_t for_each_cell(std::string_view line, OnCell&& on_cell) {
  std::size_t count = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    ++count;
    if (!on_cell(line.substr(start, end - start), static_cast<std::int64_t>(start) + 1))
      return count;
    if (comma == std::string_view::npos) return count;
    start = comma + 1;
  }
}

/// The dialect's lines of a file or stream, through a large buffer: skipped lines, line ends
/// and the byte-order mark are removed. A line stays valid until the next call.
class LineReader {
 public:
  explicit LineReader(std::FILE* file);
  explicit LineReader(std::istream& stream);
  /// Reads through `read(into, capacity)`, which returns the bytes it gave (0 at the end) and
  /// throws InputError on a read error (log/log_format.hpp's LogInput).
  explicit LineReader(std::function<std::size_t(char*, std::size_t)> read);

  /// The next line that is neither blank nor a comment; false at the end.
  bool next(std::string_view& line);
  /// 1-based number of the line last returned (counting skipped lines).
  std::int64_t line_number() const { return line_number_; }
  /// Bytes read so far.
  std::int64_t bytes() const { return bytes_; }

 private:
  bool next_raw(std::string_view& line);
  std::size_t refill(char* into, std::size_t capacity);

  std::FILE* file_ = nullptr;
  std::istream* stream_ = nullptr;
  std::function<std::size_t(char*, std::size_t)> read_;
  std::vector<char> buffer_;
  std::size_t pos_ = 0, size_ = 0;
  bool eof_ = false;
  std::int64_t bytes_ = 0, line_number_ = 0;
};

}  // namespace jaia_aie::csv
