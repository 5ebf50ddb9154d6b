// The GridReader's header and row parsing: column mapping and required columns, splitting a row
// into fields, the row's time, and the plausible-range checks (the driver is log_reader.cpp).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "log/grid_reader.hpp"

namespace jaia_aie::log {

namespace {

// summary.json's columns_recognised for a command computed from pulse widths.
std::string command_origin(const ColumnMap& columns, int field) {
  std::string out;
  for (int source = 0; source < kCommandSourceCount; ++source) {
    const int c = columns.column_of_source[static_cast<std::size_t>(source)];
    const bool feeds = source >= kLeftPwm || (source == kRudderPwm) == (field == kRudder);
    if (c >= 0 && feeds)
      out += (out.empty() ? "" : ", ") + columns.names[static_cast<std::size_t>(c)];
  }
  return out + " (config.commands)";
}

}  // namespace

void GridReader::parse_header(std::string_view line) {
  std::vector<std::string> names;
  csv::for_each_cell(line, [&](std::string_view cell, std::int64_t) {
    names.emplace_back(csv::trim(cell));
    return true;
  });
  refuse_other_delimiter(line);
  use_header(std::move(names), config_.columns, foreign_layout(config_));
  if (columns_.jdv) held_copies_.emplace(columns_);
  plausibility_.emplace(summary_.file, config_, time_in_us_);
}

// A header split by ';' or tabs (a spreadsheet's export in many locales) reads as one column:
// say so rather than "missing required column". Only a header without any comma: a JDV name
// may carry a ';' (a publisher index).
void GridReader::refuse_other_delimiter(std::string_view line) const {
  if (line.find(',') != std::string_view::npos) return;
  for (const auto& [delimiter, name, tr] :
       {std::tuple{';', "';'", "';'"}, std::tuple{'\t', "tab", "'\\t'"}}) {
    const auto count = std::count(line.begin(), line.end(), delimiter);
    if (count == 0) continue;
    fail(0, "the header is separated by " + std::string(name) + " (" + std::to_string(count) +
                " of them, and no comma): jaia-aie reads comma-separated CSV (docs/outputs.md); "
                "convert it first, e.g. tr " +
                tr + " ',' < LOG > LOG.csv (after changing any decimal commas to points)");
  }
}

void GridReader::use_header(std::vector<std::string> names,
                            const std::map<std::string, std::string>& mapping,
                            const ForeignLayout& layout) {
  columns_ = map_columns(std::move(names), mapping, layout, summary_.file, line_number_);
  for (int field = 0; field < kFieldCount; ++field)
    if (has(field))
      summary_.columns_used[kColumns[static_cast<std::size_t>(field)].name] =
          columns_.derived[static_cast<std::size_t>(field)] ? command_origin(columns_, field)
                                                            : columns_.name_of(field);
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
    for (const auto& name : summary_.columns_ignored)
      list += (list.empty() ? "" : ", ") + (name.empty() ? std::string("(unnamed)") : name);
    warn(summary_.file + ": ignoring " + std::to_string(summary_.columns_ignored.size()) +
         " unrecognised column(s): " + list);
  }
  if (columns_.jdv)
    warn(summary_.file +
         ": Jaia Data Vision CSV export detected: its 1 s sample-and-hold loses most of a 5 Hz "
         "GPS; prefer a full-rate log (goby_log_tool HDF5 converted to CSV)");
}

namespace {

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

}  // namespace

void GridReader::require_columns() {
  // What the header has, and the key that maps it: the message leads to the fix.
  auto header_hint = [&](int field) {
    constexpr std::size_t kNamesShown = 12;
    std::string names;
    for (std::size_t c = 0; c < columns_.names.size() && c < kNamesShown; ++c)
      names += (c == 0 ? "'" : ", '") + columns_.names[c] + "'";
    if (columns_.names.size() > kNamesShown)
      names += ", … (" + std::to_string(columns_.names.size()) + " columns)";
    return "; the header has " + names + ": if one of them is it, map it with \"columns\": {\"" +
           kColumns[static_cast<std::size_t>(field)].name +
           "\": \"<its name>\"} (and its unit with \"units\"; docs/configuration.md, \"Foreign "
           "CSV logs\")";
  };
  auto require = [&](bool ok, const std::string& what, int field) {
    if (!ok) throw_input_error(summary_.file, line_number_, 0, what + header_hint(field));
  };
  require(has(kTimeS) || has(kTimeUs),
          "missing required column: expected 'time_s' (seconds) or 'time_us' (microseconds "
          "since the epoch, JDV '_utime_')",
          kTimeS);
  for (const int field : {kLat, kLon, kHeading})
    require(has(field), "missing required column: " + expected_column(field), field);
  if (config_.surge.measurement == SurgeMeasurement::kSog)
    require(has(kSog),
            "surge.measurement is \"sog\" but the log has no speed over ground column: " +
                expected_column(kSog),
            kSog);
}

// Splits the row into the fields it maps; checks the field count and every number.
void GridReader::tokenise(std::string_view line, Row& row) const {
  const std::size_t expected = columns_.names.size();
  std::size_t column = 0;
  row.pwm.fill(kNaN);
  const std::size_t found = csv::for_each_cell(line, [&](std::string_view raw, std::int64_t at) {
    if (column >= expected) fail(at, csv::field_count_message(expected, "more"));
    const int field = columns_.field_of_column[column];
    if (field >= kFieldCount) {  // a command source: a pulse width
      const std::string_view text = csv::trim(raw);
      double& pwm = row.pwm[static_cast<std::size_t>(field - kFieldCount)];
      if (!csv::is_missing(text) && !csv::parse_number(text, pwm))
        fail(at, csv::expected_number_message(columns_.names[column], text));
      row.cell_column[field == kFieldCount + kRudderPwm ? kRudder : kThrottle] = at;
      if (field >= kFieldCount + kLeftPwm) row.cell_column[kRudder] = at;
    } else if (field >= 0) {
      const std::string_view text = csv::trim(raw);
      const double factor = columns_.unit_factor[static_cast<std::size_t>(field)];
      row.cell_column[static_cast<std::size_t>(field)] = at;
      if (!csv::is_missing(text)) {
        double value = 0.0;
        bool integer_us = false;  // time_us is read exactly as an integer when it is one
        if (field == kTimeUs && factor == 1.0) {
          const auto parsed = std::from_chars(text.data(), text.data() + text.size(), row.time_us);
          integer_us = parsed.ec == std::errc() && parsed.ptr == text.data() + text.size();
        }
        if (!integer_us && !csv::parse_number(text, value))
          fail(at, csv::expected_number_message(columns_.names[column], text));
        value *= factor;  // `units`: 1 for a canonical unit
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
  if (config_.commands.any()) derive_commands(config_.commands, row.pwm, row.value);
}

// The keys that say how a CSV is laid out mean nothing to another format: say they are unused.
void GridReader::warn_csv_only_keys(const char* format) {
  std::string keys;
  if (!config_.columns.empty()) keys += "'columns'";
  if (!config_.units.empty()) keys += std::string(keys.empty() ? "" : ", ") + "'units'";
  if (config_.commands.any()) keys += std::string(keys.empty() ? "" : ", ") + "'commands'";
  if (!keys.empty())
    warn(summary_.file + ": config " + keys + " appl" +
         (keys.find(',') == std::string::npos ? "ies" : "y") +
         " to CSV logs only: not used for this " + format + " log");
}

// drop_repeated_fixes: a fix equal to the last one kept is a copy held by a logger faster than
// the GPS (e.g. a 10 Hz table of a 5 Hz receiver), not a new fix; it would stair-step the track.
void GridReader::drop_repeated_fix(Row& row) {
  if (!config_.drop_repeated_fixes || !std::isfinite(row.value[kLat]) ||
      !std::isfinite(row.value[kLon]))
    return;
  if (row.value[kLat] == last_fix_lat_ && row.value[kLon] == last_fix_lon_) {
    row.value[kLat] = row.value[kLon] = kNaN;
    ++repeated_fixes_dropped_;
    return;
  }
  last_fix_lat_ = row.value[kLat];
  last_fix_lon_ = row.value[kLon];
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
    fail(at, "column '" + columns_.name_of(field) + "': " + shortest(v) +
                 " is outside the plausible range " + shortest(spec.low) + ".." +
                 shortest(spec.high) + " " + spec.unit);
  }
}

}  // namespace jaia_aie::log
