#include "log/log_reader.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "log/columns.hpp"
#include "log/hdf5_source.hpp"
#include "log/held_copies.hpp"
#include "log/measurements.hpp"
#include "log/progress.hpp"
#include "log/resampler.hpp"

namespace jaia_aie {

namespace {

using namespace log;  // NOLINT: the reader is the log component's front end

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr && f != stdin) std::fclose(f);
  }
};

/// One data row's values by field (NaN: missing) and where each field's cell begins.
struct Row {
  std::array<double, kFieldCount> value;
  std::array<std::int64_t, kFieldCount> cell_column{};
  std::int64_t time_us = 0;
  bool have_time = false;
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

  LogSummary run() {
    if (is_hdf5_path(path_)) return run_source(*open_hdf5_source(path_, config_));
    std::unique_ptr<std::FILE, FileCloser> file;
    std::int64_t total_bytes = -1;
    if (path_ == "-") {
      file.reset(stdin);
    } else {
      file.reset(std::fopen(path_.c_str(), "rb"));
      if (!file) throw InputError(path_ + ": cannot open the log: " + std::strerror(errno));
      struct stat info {};
      if (::fstat(::fileno(file.get()), &info) == 0 && S_ISREG(info.st_mode))
        total_bytes = static_cast<std::int64_t>(info.st_size);
    }
    csv::LineReader reader(file.get());
    Progress progress(options_.progress, total_bytes);
    std::string_view line;
    bool have_header = false;
    while (reader.next(line)) {
      line_number_ = reader.line_number();
      if (line.size() > kMaxLineBytes)
        fail(0, "line of " + std::to_string(line.size()) + " bytes: longer than the " +
                    std::to_string(kMaxLineBytes) + " a log line may have");
      if (!have_header) {
        parse_header(line);
        have_header = true;
        if (options_.on_header) options_.on_header(summary_);
        continue;
      }
      parse_row(line);
      ++summary_.rows;
      if ((summary_.rows & 0xffff) == 0) progress.update(summary_.rows, reader.bytes());
    }
    line_number_ = reader.line_number();
    if (!have_header) throw_input_error(summary_.file, 1, 0, "empty log: expected a header row");
    finish();
    summary_.bytes = reader.bytes();
    progress.finish(summary_.rows, reader.bytes());
    return summary_;
  }

 private:
  LogSummary run_source(RowSource& source);
  void parse_header(std::string_view line);
  void use_header(std::vector<std::string> names,
                  const std::map<std::string, std::string>& mapping);
  void accept_row(Row& row);
  void require_columns();
  void parse_row(std::string_view line);
  void check_ranges(const Row& row);
  void tokenise(std::string_view line, Row& row) const;
  double row_time(const Row& row);
  void add_samples(const Row& row, double t);
  void forward_samples(const Row& row, double t);
  void finish();
  void emit(const ResampledStep& step, std::int64_t k);

  bool has(int field) const { return columns_.has(field); }
  void warn(const std::string& message) {
    summary_.warnings.push_back(message);
    if (options_.warnings) std::cerr << "jaia-aie: warning: " << message << '\n';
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
  std::array<LogSample, 4> pre_grid_samples_{};  ///< newest of each kind before the grid starts
  std::array<bool, 4> have_pre_grid_sample_{};
  std::optional<HeldCopies> held_copies_;  // JDV exports only
};

// A log that is not CSV (log/row_source.hpp): the same header and row rules, cell by cell.
LogSummary GridReader::run_source(RowSource& source) {
  line_number_ = 1;
  use_header(source.column_names(), {});
  summary_.format = source.format();
  for (std::size_t c = 0; c < source.column_names().size(); ++c)
    if (summary_.columns_used.count(source.column_names()[c]) > 0)
      summary_.columns_used[source.column_names()[c]] = source.column_origins()[c];
  for (const std::string& note : source.notes()) warn(summary_.file + ": " + note);
  if (options_.on_header) options_.on_header(summary_);
  std::vector<double> cells;
  while (source.next(cells)) {
    ++line_number_;  // in messages, "line" is the merged row's number (the header being 1)
    Row row;
    row.value.fill(kNaN);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int field = columns_.field_of_column[c];
      if (field == kTimeUs) {
        row.have_time = std::isfinite(cells[c]);
        if (row.have_time) row.time_us = std::llround(cells[c]);
      } else if (field >= 0) {
        row.value[static_cast<std::size_t>(field)] = cells[c];
      }
    }
    accept_row(row);
    ++summary_.rows;
  }
  finish();
  summary_.bytes = source.bytes();
  return summary_;
}

void GridReader::parse_header(std::string_view line) {
  std::vector<std::string> names;
  csv::for_each_cell(line, [&](std::string_view cell, std::int64_t) {
    names.emplace_back(csv::trim(cell));
    return true;
  });
  use_header(std::move(names), config_.columns);
  if (columns_.jdv) held_copies_.emplace(columns_);
}

void GridReader::use_header(std::vector<std::string> names,
                            const std::map<std::string, std::string>& mapping) {
  columns_ = map_columns(std::move(names), mapping, summary_.file, line_number_);
  for (int field = 0; field < kFieldCount; ++field)
    if (has(field))
      summary_.columns_used[kColumns[static_cast<std::size_t>(field)].name] =
          columns_.names[static_cast<std::size_t>(columns_.column_of_field[field])];
  for (std::size_t c = 0; c < columns_.names.size(); ++c)
    if (columns_.field_of_column[c] < 0) summary_.columns_ignored.push_back(columns_.names[c]);
  summary_.format = columns_.jdv ? "jdv" : "native";
  require_columns();
  time_in_us_ = !has(kTimeS);
  summary_.time_column = time_in_us_ ? "time_us" : "time_s";
  summary_.has_sog = has(kSog);
  summary_.has_commands = has(kThrottle) || has(kRudder);
  summary_.has_truth_position = has(kTrueLat) && has(kTrueLon);
  summary_.has_truth_heading = has(kTrueHeading);
  summary_.has_truth = summary_.has_truth_position || summary_.has_truth_heading ||
                       has(kTrueSpeed) || has(kTrueThrust) || has(kTrueYawTorque);
  if (!summary_.columns_ignored.empty()) {
    std::string list;
    for (const auto& name : summary_.columns_ignored) list += (list.empty() ? "" : ", ") + name;
    warn(summary_.file + ": ignoring " + std::to_string(summary_.columns_ignored.size()) +
         " unrecognised column(s): " + list);
  }
  if (columns_.jdv)
    warn(summary_.file +
         ": Jaia Data Vision CSV export detected: its 1 s sample-and-hold loses most of a 5 Hz "
         "GPS; prefer a full-rate log (goby_log_tool HDF5 converted to CSV)");
}

// "expected 'lat_deg' (GPS latitude, WGS-84; JDV '.../TimePositionVelocity/location/lat', ...)",
// from the schema.
std::string expected_column(int field) {
  const ColumnSpec& column = kColumns[static_cast<std::size_t>(field)];
  std::string out = std::string("expected '") + column.name + "' (" + column.meaning;
  for (const auto& [jdv_field, suffixes] : jdv_suffixes()) {
    if (jdv_field != field) continue;
    for (std::size_t i = 0; i < suffixes.size(); ++i)
      out += (i == 0                     ? "; JDV '.../"
              : i + 1 == suffixes.size() ? " or '.../"
                                         : ", '.../") +
             suffixes[i] + "'";
  }
  return out + ")";
}

void GridReader::require_columns() {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw_input_error(summary_.file, line_number_, 0, what);
  };
  require(has(kTimeS) || has(kTimeUs),
          "missing required column: expected 'time_s' (seconds) or 'time_us' (microseconds "
          "since the epoch, JDV '_utime_')");
  for (const int field : {kLat, kLon, kHeading})
    require(has(field), "missing required column: " + expected_column(field));
  if (config_.surge.measurement == SurgeMeasurement::kSog)
    require(has(kSog),
            "surge.measurement is \"sog\" but the log has no speed over ground column: " +
                expected_column(kSog));
}

// Splits the row into the fields it maps; checks the field count and every number.
void GridReader::tokenise(std::string_view line, Row& row) const {
  const std::size_t expected = columns_.names.size();
  std::size_t column = 0;
  const std::size_t found = csv::for_each_cell(line, [&](std::string_view raw, std::int64_t at) {
    if (column >= expected) fail(at, csv::field_count_message(expected, "more"));
    const int field = columns_.field_of_column[column];
    if (field >= 0) {
      const std::string_view text = csv::trim(raw);
      row.cell_column[static_cast<std::size_t>(field)] = at;
      if (!csv::is_missing(text)) {
        double value = 0.0;
        bool integer_us = false;  // time_us is read exactly as an integer when it is one
        if (field == kTimeUs) {
          const auto parsed = std::from_chars(text.data(), text.data() + text.size(), row.time_us);
          integer_us = parsed.ec == std::errc() && parsed.ptr == text.data() + text.size();
        }
        if (!integer_us && !csv::parse_number(text, value))
          fail(at, csv::expected_number_message(columns_.names[column], text));
        if (field == kTimeUs && !integer_us) {
          if (std::fabs(value) > 9.0e18) fail(at, "time_us out of range");
          row.time_us = std::llround(value);
        }
        if (field != kTimeUs) row.value[static_cast<std::size_t>(field)] = value;
        if (field == kTimeS || field == kTimeUs) row.have_time = true;
      }
    }
    ++column;
    return true;
  });
  if (found != expected)
    fail(static_cast<std::int64_t>(line.size()) + 1,
         csv::field_count_message(expected, std::to_string(found)));
}

// The row's time relative to the first row; it must not go backwards.
double GridReader::row_time(const Row& row) {
  const int time_field = time_in_us_ ? kTimeUs : kTimeS;
  const std::int64_t at = row.cell_column[static_cast<std::size_t>(time_field)];
  if (!row.have_time)
    fail(at, "expected a time in column '" +
                 columns_.names[static_cast<std::size_t>(columns_.column_of_field[time_field])] +
                 "'");
  double t = 0.0;
  if (time_in_us_) {
    if (!have_first_time_) {
      first_time_us_ = row.time_us;
      first_time_s_ = static_cast<double>(row.time_us) * 1e-6;
    } else if (row.time_us < last_time_us_) {
      fail(at, "time goes backwards: " + std::to_string(row.time_us) + " after " +
                   std::to_string(last_time_us_));
    }
    last_time_us_ = row.time_us;
    // Not before the first row, so only a negative first time can overflow the difference.
    if (first_time_us_ < 0 &&
        row.time_us > std::numeric_limits<std::int64_t>::max() + first_time_us_)
      fail(at, "time_us out of range: " + std::to_string(row.time_us) +
                   " is more than 2^63 µs after " + std::to_string(first_time_us_));
    t = static_cast<double>(row.time_us - first_time_us_) * 1e-6;
  } else {
    const double seconds = row.value[kTimeS];
    if (!have_first_time_) {
      first_time_s_ = seconds;
    } else if (seconds < last_time_s_raw_) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "time goes backwards: %.17g after %.17g", seconds,
                    last_time_s_raw_);
      fail(at, buffer);
    }
    last_time_s_raw_ = seconds;
    t = seconds - first_time_s_;
  }
  have_first_time_ = true;
  return t;
}

// Every value against its column's plausible range (log/schema.hpp): an error at the cell, or
// for angles a count reported once at the end (finish()).
void GridReader::check_ranges(const Row& row) {
  for (int field = 0; field < kFieldCount; ++field) {
    const ColumnSpec& spec = kColumns[static_cast<std::size_t>(field)];
    const double v = field == kTimeUs ? static_cast<double>(row.time_us)
                                      : row.value[static_cast<std::size_t>(field)];
    if (field == kTimeUs ? !row.have_time || !time_in_us_ : !std::isfinite(v)) continue;
    if (v >= spec.low && v <= spec.high) continue;
    const std::int64_t at = row.cell_column[static_cast<std::size_t>(field)];
    if (spec.out_of_range == OutOfRange::kWrapWarn) {
      WrapCount& count = wrapped_[static_cast<std::size_t>(field)];
      if (count.values++ == 0) count.first = located_message(summary_.file, line_number_, at, "");
      continue;
    }
    const int column = columns_.column_of_field[static_cast<std::size_t>(field)];
    fail(at, "column '" + columns_.names[static_cast<std::size_t>(column)] + "': " + shortest(v) +
                 " is outside the plausible range " + shortest(spec.low) + ".." +
                 shortest(spec.high) + " " + spec.unit);
  }
}

void GridReader::parse_row(std::string_view line) {
  Row row;
  row.value.fill(kNaN);
  tokenise(line, row);
  if (held_copies_) held_copies_->drop_held(line, row.value);
  accept_row(row);
}

void GridReader::accept_row(Row& row) {
  check_ranges(row);
  const double t = row_time(row);
  resampler_.begin_row(t);
  add_samples(row, t);
  if (!resampler_.started()) {  // the grid may start at this row (and emit step 0 at once)
    summary_.first_grid_time_s = first_time_s_ + t;
    if (time_in_us_) summary_.first_grid_time_s = static_cast<double>(first_time_us_) * 1e-6 + t;
  }
  if (!resampler_.end_row(t) && !resampler_.started()) summary_.first_grid_time_s = kNaN;
  if (options_.on_sample) forward_samples(row, t);
}

// The row's raw samples on the grid's clock (on_sample); held until the grid starts.
void GridReader::forward_samples(const Row& row, double t) {
  const auto& value = row.value;
  LogSample samples[4];
  int count = 0;
  if (std::isfinite(value[kLat]) && std::isfinite(value[kLon]) &&
      !(std::isfinite(value[kGpsMode]) && value[kGpsMode] < 2.0))
    samples[count++] = {LogSample::kFix, t, value[kLat], value[kLon]};
  if (std::isfinite(value[kHeading]))
    samples[count++] = {LogSample::kHeading, t, wrap_360(value[kHeading]), 0.0};
  if (std::isfinite(value[kSog])) samples[count++] = {LogSample::kSog, t, value[kSog], 0.0};
  if (std::isfinite(value[kCog]))
    samples[count++] = {LogSample::kCog, t, wrap_360(value[kCog]), 0.0};
  if (!resampler_.started()) {
    for (int i = 0; i < count; ++i) {
      pre_grid_samples_[samples[i].kind] = samples[i];
      have_pre_grid_sample_[samples[i].kind] = true;
    }
    return;
  }
  const double t0 = resampler_.grid_t0();
  for (;;) {  // the held samples first, oldest first
    int oldest = -1;
    for (int kind = 0; kind < 4; ++kind)
      if (have_pre_grid_sample_[kind] &&
          (oldest < 0 || pre_grid_samples_[kind].t_s < pre_grid_samples_[oldest].t_s))
        oldest = kind;
    if (oldest < 0) break;
    have_pre_grid_sample_[oldest] = false;
    LogSample held = pre_grid_samples_[oldest];
    held.t_s -= t0;
    options_.on_sample(held);
  }
  for (int i = 0; i < count; ++i) {
    samples[i].t_s -= t0;
    options_.on_sample(samples[i]);
  }
}

void GridReader::add_samples(const Row& row, double t) {
  const auto& value = row.value;
  if (std::isfinite(value[kLat]) && std::isfinite(value[kLon])) {
    if (std::isfinite(value[kGpsMode]) && value[kGpsMode] < 2.0) {
      ++summary_.fixes_rejected_gps_mode;
    } else {
      ++summary_.fixes;
      if (!resampler_.has_origin()) {
        resampler_.set_origin(value[kLat], value[kLon]);
        summary_.origin_lat_deg = value[kLat];
        summary_.origin_lon_deg = value[kLon];
      }
      resampler_.add(kPositionSignal, t, value[kLat], value[kLon]);
    }
  }
  if (std::isfinite(value[kHeading])) {
    ++summary_.headings;
    resampler_.add(kHeadingSignal, t, wrap_360(value[kHeading]));
  }
  if (std::isfinite(value[kSog])) resampler_.add(kSogSignal, t, value[kSog]);
  if (std::isfinite(value[kTrueLat]) && std::isfinite(value[kTrueLon]))
    resampler_.add(kTruePositionSignal, t, value[kTrueLat], value[kTrueLon]);
  if (std::isfinite(value[kTrueHeading]))
    resampler_.add(kTrueHeadingSignal, t, wrap_360(value[kTrueHeading]));
  const std::pair<int, SignalId> plain[] = {{kTrueSpeed, kTrueSpeedSignal},
                                            {kTrueThrust, kTrueThrustSignal},
                                            {kTrueYawTorque, kTrueTorqueSignal},
                                            {kThrottle, kThrottleSignal},
                                            {kRudder, kRudderSignal}};
  for (const auto& [field, signal] : plain)
    if (std::isfinite(value[static_cast<std::size_t>(field)]))
      resampler_.add(signal, t, value[static_cast<std::size_t>(field)]);
}

void GridReader::finish() {
  if (held_copies_ && held_copies_->total() > 0) {
    summary_.held_copies = held_copies_->counts();
    warn(summary_.file + ": " + held_copies_->describe());
  }
  if (!resampler_.started()) {
    throw_input_error(
        summary_.file, line_number_, 0,
        summary_.fixes == 0
            ? "no usable fix in the log (expected rows with both latitude and longitude" +
                  std::string(summary_.fixes_rejected_gps_mode > 0 ? " and gps_mode >= 2)" : ")")
            : "no heading in the log at or after the first fix: the grid needs both a fix and a "
              "heading");
  }
  resampler_.finish();
  summary_.gaps = resampler_.gaps();
  summary_.grid_steps_skipped = resampler_.skipped_steps();
  if (summary_.gaps > 0) {
    warn(summary_.file + ": " + std::to_string(summary_.gaps) + " gap(s) longer than max_gap_s = " +
         shortest(config_.max_gap_s) + " s between rows: no grid steps inside them (" +
         std::to_string(summary_.grid_steps_skipped) + " steps skipped)");
  }
  for (int field = 0; field < kFieldCount; ++field) {
    const WrapCount& count = wrapped_[static_cast<std::size_t>(field)];
    const ColumnSpec& spec = kColumns[static_cast<std::size_t>(field)];
    if (count.values == 0) continue;
    warn(count.first + std::to_string(count.values) + " value(s) of " + spec.name + " outside " +
         shortest(spec.low) + ".." + shortest(spec.high) + " " + spec.unit +
         " (here the first), wrapped into [0, 360)");
  }
}

void GridReader::emit(const ResampledStep& step, std::int64_t k) {
  if (!measurements_)
    measurements_.emplace(config_.surge.measurement, summary_.origin_lat_deg,
                          summary_.origin_lon_deg);
  GridStep out = measurements_->build(step, k, step.t - resampler_.grid_t0());
  out.log_time_s = summary_.first_grid_time_s + out.t_s;
  if (!std::isfinite(out.dS_meas_m)) ++summary_.steps_without_surge_measurement;
  if (!std::isfinite(out.dtheta_meas_rad)) ++summary_.steps_without_heading_measurement;
  ++summary_.grid_steps;
  on_step_(out);
}

}  // namespace

LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step) {
  return read_log_grid(path, config, on_step, LogReadOptions{});
}

LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step,
                         const LogReadOptions& options) {
  GridReader reader(path, config, on_step, options);
  return reader.run();
}

}  // namespace jaia_aie
