#include "identify/csv_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "common/errors.hpp"

namespace jaia_aie::identify {

namespace {

struct Cell {
  std::string text;
  std::int64_t column = 1;  // 1-based character position of the cell's first character
};

std::vector<Cell> split_row(const std::string& line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    Cell cell;
    cell.column = static_cast<std::int64_t>(start) + 1;
    std::size_t first = start;
    std::size_t last = end;
    while (first < last && std::isspace(static_cast<unsigned char>(line[first]))) ++first;
    while (last > first && std::isspace(static_cast<unsigned char>(line[last - 1]))) --last;
    if (last - first >= 2 && line[first] == '"' && line[last - 1] == '"') {
      ++first;
      --last;
    }
    cell.text = line.substr(first, last - first);
    cells.push_back(std::move(cell));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool is_missing(const std::string& text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.empty() || lower == "nan" || lower == "null" || lower == "na";
}

bool parse_number(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream input(path);
  if (!input) throw InputError(path + ": cannot open the file for reading");
  return parse(input, path);
}

CsvTable CsvTable::parse(std::istream& input, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  std::string line;
  std::int64_t line_number = 0;
  bool have_header = false;
  while (std::getline(input, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // UTF-8 byte-order mark
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<Cell> cells = split_row(line);
    if (!have_header) {
      for (const Cell& cell : cells) {
        if (cell.text.empty())
          throw_input_error(source, line_number, cell.column, "empty column name in the header");
        if (std::find(table.names_.begin(), table.names_.end(), cell.text) != table.names_.end())
          throw_input_error(source, line_number, cell.column,
                            "column '" + cell.text + "' appears twice in the header");
        table.names_.push_back(cell.text);
      }
      table.values_.resize(table.names_.size());
      have_header = true;
      continue;
    }
    if (cells.size() != table.names_.size()) {
      throw_input_error(source, line_number, 0,
                        "expected " + std::to_string(table.names_.size()) +
                            " comma-separated cells (as in the header), got " +
                            std::to_string(cells.size()));
    }
    std::vector<std::int64_t> positions;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double value = std::numeric_limits<double>::quiet_NaN();
      if (!is_missing(cells[i].text) && !parse_number(cells[i].text, value)) {
        throw_input_error(source, line_number, cells[i].column,
                          "column '" + table.names_[i] +
                              "': expected a finite number (or an empty/nan/null cell), got '" +
                              cells[i].text + "'");
      }
      table.values_[i].push_back(value);
      positions.push_back(cells[i].column);
    }
    table.lines_.push_back(line_number);
    table.cell_columns_.push_back(std::move(positions));
  }
  if (!have_header) throw_input_error(source, 1, 0, "expected a header row naming the columns");
  return table;
}

int CsvTable::index_of(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const int index = index_of(name);
  if (index < 0) {
    std::string known;
    for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
    throw_input_error(source_, 1, 0,
                      "missing column '" + name + "' (the header has: " + known + ")");
  }
  return values_[static_cast<std::size_t>(index)];
}

std::int64_t CsvTable::character(std::size_t row, const std::string& name) const {
  const int index = index_of(name);
  return index < 0 ? 0 : cell_columns_[row][static_cast<std::size_t>(index)];
}

void CsvTable::fail_at(std::size_t row, const std::string& name, const std::string& what) const {
  throw_input_error(source_, line(row), character(row, name), what);
}

}  // namespace jaia_aie::identify
