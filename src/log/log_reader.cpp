// The log reader's driver: the pass over a CSV or HDF5 log, the samples fed to the resampler and
// the grid steps built from it (row parsing: grid_reader_rows.cpp).
#include "log/log_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/angles.hpp"
#include "log/dataflash_source.hpp"
#include "log/grid_reader.hpp"
#include "log/hdf5_source.hpp"
#include "log/log_format.hpp"
#include "log/nmea_source.hpp"
#include "log/progress.hpp"
#include "log/ulog_source.hpp"

namespace jaia_aie {

namespace log {

namespace {

constexpr const char* kReadableFormats =
    "(jaia-aie reads CSV logs, Jaia Data Vision exports, goby_log_tool HDF5 logs, NMEA 0183, "
    "PX4 ULog and ArduPilot DataFlash logs; docs/formats.md)";

/// A command differs from the one last forwarded (NaN, not in the log, equals NaN).
bool changed(double value, double forwarded) {
  return !(value == forwarded || (std::isnan(value) && std::isnan(forwarded)));
}

}  // namespace

LogSummary GridReader::run() {
  LogInput input(path_);
  switch (input.format().format) {
    case LogFormat::kCsv:
      return run_csv(input);
    case LogFormat::kHdf5:
      if (input.is_stdin())
        throw InputError(input.name() +
                         ": an HDF5 file cannot be read from standard input (HDF5 needs to seek "
                         "in the file): give the file's path instead of '-'");
      return run_source(*open_hdf5_source(path_, config_));
    case LogFormat::kNmea:
      return run_source(*open_nmea_source(input, config_));
    case LogFormat::kULog:
      return run_source(*open_ulog_source(input, config_));
    case LogFormat::kDataFlash:
      return run_source(*open_dataflash_source(input, config_));
    case LogFormat::kMavlinkTlog:
      throw InputError(input.name() + ": " + input.format().what +
                       ", not read by jaia-aie: read the vehicle's own DataFlash log, or extract "
                       "the GPS, attitude and outputs with pymavlink " +
                       kReadableFormats);
    case LogFormat::kUnreadable:
      break;
  }
  throw InputError(input.name() + ": " + input.format().what + ", not a log: " + kReadableFormats);
}

LogSummary GridReader::run_csv(LogInput& input) {
  csv::LineReader reader(
      [&input](char* into, std::size_t capacity) { return input.read(into, capacity); });
  const std::int64_t total_bytes = input.size_bytes();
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

// A log that is not CSV (log/row_source.hpp): the same header and row rules, cell by cell.
LogSummary GridReader::run_source(RowSource& source) {
  line_number_ = 1;
  use_header(source.column_names(), {});
  summary_.format = source.format();
  warn_csv_only_keys(source.format());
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
  summary_.format_counts = source.counts();
  for (const std::string& note : source.closing_notes()) warn(summary_.file + ": " + note);
  finish();
  summary_.bytes = source.bytes();
  return summary_;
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
  drop_repeated_fix(row);
  // The compass's mounting offset (navigation.heading_offset_deg), before any use of the heading.
  row.value[kHeading] += config_.navigation.heading_offset_deg;
  const double t = row_time(row);
  if (plausibility_) plausibility_->add_row(t, row.value, line_number_);
  if (options_.hide_fix && resampler_.started() && usable_fix(row.value) &&
      options_.hide_fix(fix_sample(row.value, t - resampler_.grid_t0())))
    row.value[kLat] = row.value[kLon] = kNaN;
  resampler_.begin_row(t);
  add_samples(row, t);
  if (!resampler_.started()) {  // the grid may start at this row (and emit step 0 at once)
    summary_.first_grid_time_s = first_time_s_ + t;
    if (time_in_us_) summary_.first_grid_time_s = static_cast<double>(first_time_us_) * 1e-6 + t;
  }
  if (!resampler_.end_row(t) && !resampler_.started()) summary_.first_grid_time_s = kNaN;
  if (options_.on_sample) forward_samples(row, t);
  if (options_.on_row) {
    if (time_in_us_) row.value[kTimeUs] = static_cast<double>(row.time_us);
    options_.on_row(row.value);
  }
}

FixSample GridReader::fix_sample(const std::array<double, kFieldCount>& value, double t) {
  return FixSample{t,
                   value[kLat],
                   value[kLon],
                   static_cast<float>(value[kGpsQuality]),
                   static_cast<float>(value[kFixSd]),
                   static_cast<float>(value[kHdop])};
}

// The row's raw samples on the grid's clock (on_sample); held until the grid starts.
void GridReader::forward_samples(const Row& row, double t) {
  const auto& value = row.value;
  LogSample samples[kLogSampleKinds];
  int count = 0;
  if (usable_fix(value)) samples[count++] = fix_sample(value, t);
  if (std::isfinite(value[kHeading]))
    samples[count++] = HeadingSample{t, wrap_360(value[kHeading])};
  if (std::isfinite(value[kSog])) samples[count++] = SogSample{t, value[kSog]};
  if (std::isfinite(value[kCog])) samples[count++] = CogSample{t, wrap_360(value[kCog])};
  const double rudder = value[kRudder], throttle = value[kThrottle];
  if ((std::isfinite(rudder) || std::isfinite(throttle)) &&
      (changed(rudder, forwarded_command_.rudder_pct) ||
       changed(throttle, forwarded_command_.throttle_pct))) {
    forwarded_command_ = CommandSample{t, rudder, throttle};
    samples[count++] = forwarded_command_;
  }
  if (!resampler_.started()) {
    for (int i = 0; i < count; ++i) {
      pre_grid_samples_[samples[i].index()] = samples[i];
      have_pre_grid_sample_[samples[i].index()] = true;
    }
    return;
  }
  const double t0 = resampler_.grid_t0();
  for (;;) {  // the held samples first, oldest first
    int oldest = -1;
    for (int kind = 0; kind < kLogSampleKinds; ++kind)
      if (have_pre_grid_sample_[kind] && (oldest < 0 || sample_time(pre_grid_samples_[kind]) <
                                                            sample_time(pre_grid_samples_[oldest])))
        oldest = kind;
    if (oldest < 0) break;
    have_pre_grid_sample_[oldest] = false;
    LogSample held = pre_grid_samples_[oldest];
    shift_sample_time(held, -t0);
    options_.on_sample(held);
  }
  for (int i = 0; i < count; ++i) {
    shift_sample_time(samples[i], -t0);
    options_.on_sample(samples[i]);
  }
}

bool GridReader::usable_fix(const std::array<double, kFieldCount>& value) const {
  return std::isfinite(value[kLat]) && std::isfinite(value[kLon]) &&
         !(std::isfinite(value[kGpsMode]) && value[kGpsMode] < 2.0) &&
         fix_use(config_.navigation, value[kGpsQuality], value[kFixSd], value[kHdop]).use;
}

void GridReader::add_samples(const Row& row, double t) {
  const auto& value = row.value;
  if (std::isfinite(value[kLat]) && std::isfinite(value[kLon])) {
    if (std::isfinite(value[kGpsMode]) && value[kGpsMode] < 2.0) {
      ++summary_.fixes_rejected_gps_mode;
    } else if (!usable_fix(value)) {
      ++summary_.fixes_rejected_quality;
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
  if (repeated_fixes_dropped_ > 0)
    warn(summary_.file + ": " + std::to_string(repeated_fixes_dropped_) +
         " repeated fix(es) dropped as held copies (drop_repeated_fixes)");
  if (plausibility_)
    for (const std::string& warning : plausibility_->finish(line_number_))
      warn(summary_.file + ": " + warning);
  if (!resampler_.started() && options_.allow_no_grid) {
    warn(summary_.file + ": " +
         (summary_.fixes == 0 ? "no usable fix" : "no heading at or after the first fix") +
         ": no grid steps");
    return;
  }
  if (!resampler_.started()) {
    throw_input_error(
        summary_.file, line_number_, 0,
        summary_.fixes == 0
            ? "no usable fix in the log (expected rows with both latitude and longitude" +
                  std::string(summary_.fixes_rejected_gps_mode > 0 ? " and gps_mode >= 2" : "") +
                  std::string(summary_.fixes_rejected_quality > 0
                                  ? "; " + std::to_string(summary_.fixes_rejected_quality) +
                                        " fixes of a gps_quality navigation.fix_quality rejects)"
                                  : ")")
            : "no heading in the log at or after the first fix: the grid needs both a fix and a "
              "heading");
  }
  resampler_.finish();
  if (measurements_) {
    const std::string doubt = measurements_->choice_doubt();
    if (!doubt.empty()) warn(summary_.file + ": " + doubt);
  }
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
    measurements_.emplace(config_.surge, summary_.origin_lat_deg, summary_.origin_lon_deg);
  GridStep out = measurements_->build(step, k, step.t - resampler_.grid_t0());
  summary_.surge_measurement = measurements_->surge_measurement();
  out.log_time_s = summary_.first_grid_time_s + out.t_s;
  if (!std::isfinite(out.dS_meas_m)) ++summary_.steps_without_surge_measurement;
  if (!std::isfinite(out.dtheta_meas_rad)) ++summary_.steps_without_heading_measurement;
  ++summary_.grid_steps;
  on_step_(out);
}

}  // namespace log

LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step) {
  return read_log_grid(path, config, on_step, LogReadOptions{});
}

LogSummary read_log_grid(const std::string& path, const Config& config,
                         const std::function<void(const GridStep&)>& on_step,
                         const LogReadOptions& options) {
  log::GridReader reader(path, config, on_step, options);
  return reader.run();
}

}  // namespace jaia_aie
