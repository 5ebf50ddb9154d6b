#pragma once
// A log that is not CSV text (an HDF5 file): its columns by canonical name and its rows as
// numbers. The one reader (log_reader.cpp) resamples its rows exactly as it does a CSV's, so
// the grid, the measurements and the summary follow the same rules for every format.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace jaia_aie::log {

class RowSource {
 public:
  virtual ~RowSource() = default;
  /// "hdf5": LogSummary::format.
  virtual const char* format() const = 0;
  /// The canonical column names (log/schema.hpp), the first one "time_us".
  virtual const std::vector<std::string>& column_names() const = 0;
  /// Where each column comes from (a dataset path), parallel to column_names().
  virtual const std::vector<std::string>& column_origins() const = 0;
  /// The next row in time order: one value per column, NaN where missing. False at the end.
  virtual bool next(std::vector<double>& cells) = 0;
  virtual std::int64_t bytes() const = 0;
  /// Notes on what was left out (absent optional datasets, rows of another scheme).
  virtual const std::vector<std::string>& notes() const = 0;
  /// After the last row: what the format counted (summary.json's input.format_counts: NMEA's
  /// sentences and bad ones, DataFlash's skipped bytes and messages, ...) and the warnings that
  /// go with them.
  virtual std::map<std::string, std::int64_t> counts() const { return {}; }
  virtual std::vector<std::string> closing_notes() const { return {}; }
};

}  // namespace jaia_aie::log
