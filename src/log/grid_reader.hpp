#pragma once
// The log reader's internals (log_reader.cpp, grid_reader_rows.cpp): one pass over a log, its
// header and rows parsed into fields and fed to the resampler. Internal to jaia_aie_log.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"
#include "log/columns.hpp"
#include "log/held_copies.hpp"
#include "log/log_format.hpp"
#include "log/log_reader.hpp"
#include "log/measurements.hpp"
#include "log/plausibility.hpp"
#include "log/resampler.hpp"
#include "log/row_source.hpp"

namespace jaia_aie::log {

using grid::kNaN;

/// One data row's values by field (NaN: missing) and where each field's cell begins.
struct Row {
  std::array<double, kFieldCount> value;
  std::array<std::int64_t, kFieldCount> cell_column{};
  std::int64_t time_us = 0;
  bool have_time = false;
  std::array<double, kCommandSourceCount> pwm{};  ///< the `commands` columns' pulse widths (CSV)
};

class GridReader {
 public:
  GridReader(const std::string& path, const Config& config,
             const std::function<void(const GridStep&)>& on_step, const LogReadOptions& options)
      : path_(path),
        config_(config),
        on_step_(on_step),
        options_(options),
        resampler_(config.step_s, config.max_gap_s,
                   [this](const ResampledStep& step, std::int64_t k) { emit(step, k); }) {
    summary_.file = path == "-" ? "<stdin>" : path;
    summary_.origin_lat_deg = kNaN;
    summary_.origin_lon_deg = kNaN;
    summary_.first_grid_time_s = kNaN;
    summary_.step_s = config.step_s;
    summary_.surge_measurement = config.surge.measurement;
  }

  LogSummary run();

 private:
  LogSummary run_csv(LogInput& input);
  LogSummary run_source(RowSource& source);
  void parse_header(std::string_view line);
  void refuse_other_delimiter(std::string_view line) const;
  void use_header(std::vector<std::string> names, const std::map<std::string, std::string>& mapping,
                  const ForeignLayout& layout = {});
  void drop_repeated_fix(Row& row);
  void warn_csv_only_keys(const char* format);
  void accept_row(Row& row);
  void require_columns();
  void parse_row(std::string_view line);
  void check_ranges(const Row& row);
  void tokenise(std::string_view line, Row& row) const;
  double row_time(const Row& row);
  /// A fix the navigation uses: latitude and longitude, gps_mode >= 2 if given, and a
  /// gps_quality that navigation.fix_quality uses.
  bool usable_fix(const std::array<double, kFieldCount>& value) const;
  /// The fix of a row with a usable one, at time t.
  static FixSample fix_sample(const std::array<double, kFieldCount>& value, double t);
  void add_samples(const Row& row, double t);
  void forward_samples(const Row& row, double t);
  void finish();
  void emit(const ResampledStep& step, std::int64_t k);

  bool has(int field) const { return columns_.has(field); }
  void warn(const std::string& message) {
    summary_.warnings.push_back(message);
    if (options_.warnings) print_warning(message);
  }
  [[noreturn]] void fail(std::int64_t column, const std::string& what) const {
    throw_input_error(summary_.file, line_number_, column, what);
  }

  const std::string& path_;
  const Config& config_;
  const std::function<void(const GridStep&)>& on_step_;
  const LogReadOptions& options_;
  LogSummary summary_;
  std::int64_t line_number_ = 0;
  ColumnMap columns_;
  bool time_in_us_ = false;
  bool have_first_time_ = false;
  std::int64_t first_time_us_ = 0, last_time_us_ = 0;
  double first_time_s_ = 0.0, last_time_s_raw_ = 0.0;
  Resampler resampler_;
  std::optional<MeasurementBuilder> measurements_;
  struct WrapCount {
    std::int64_t values = 0;
    std::string first;  // "FILE:LINE:COL: "
  };
  std::array<WrapCount, kFieldCount> wrapped_{};
  /// The newest of each kind before the grid starts.
  std::array<LogSample, kLogSampleKinds> pre_grid_samples_{};
  std::array<bool, kLogSampleKinds> have_pre_grid_sample_{};
  /// The commands last forwarded: a command is held until it changes, so a repeated one is not
  /// forwarded again (NaN: none yet).
  CommandSample forwarded_command_{0.0, std::numeric_limits<double>::quiet_NaN()};
  std::optional<HeldCopies> held_copies_;             // JDV exports only
  std::optional<PlausibilityChecks> plausibility_;    // CSV logs only
  double last_fix_lat_ = kNaN, last_fix_lon_ = kNaN;  // drop_repeated_fixes
  std::int64_t repeated_fixes_dropped_ = 0;
};

}  // namespace jaia_aie::log
