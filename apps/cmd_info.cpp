// `jaia-aie info LOG [-c CONFIG] [--json]`: what a log holds and what the tool will make of it:
// the format, the streams found (their origin in the file, count, rate, gaps, first and last
// values), what each feeds, what is missing, and what a replay would read (grid steps, gaps,
// warnings). For a ULog, every topic instance too, as pyulog's ulog_info lists them.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/columns.hpp"
#include "log/dataflash_source.hpp"
#include "log/hdf5_source.hpp"
#include "log/log_format.hpp"
#include "log/log_info.hpp"
#include "log/log_reader.hpp"
#include "log/nmea_source.hpp"
#include "log/schema.hpp"
#include "log/ulog_roles.hpp"
#include "log/ulog_source.hpp"

namespace jaia_aie::cli {

namespace {

using json = nlohmann::json;

/// One column of a row source: how often it has a value, and when.
struct StreamStats {
  std::string name, origin;
  std::int64_t count = 0;
  double first_us = 0, last_us = 0, longest_gap_us = 0, first = 0, last = 0;
  void add(double t_us, double value) {
    if (!std::isfinite(value) || !std::isfinite(t_us)) return;
    if (count == 0) {
      first_us = t_us;
      first = value;
    } else {
      longest_gap_us = std::max(longest_gap_us, t_us - last_us);
    }
    last_us = t_us;
    last = value;
    ++count;
  }
  double rate_hz() const {
    return count > 1 && last_us > first_us ? (count - 1) / ((last_us - first_us) * 1e-6) : 0.0;
  }
};

std::vector<StreamStats> stream_stats(log::RowSource& source) {
  std::vector<StreamStats> out(source.column_names().size());
  for (std::size_t c = 0; c < out.size(); ++c) {
    out[c].name = source.column_names()[c];
    out[c].origin = source.column_origins()[c];
  }
  std::vector<double> cells;
  while (source.next(cells)) {
    const double t = cells[0];
    for (std::size_t c = 0; c < cells.size(); ++c) {
      out[c].add(t, cells[c]);
    }
  }
  return out;
}

json topics_json(const log::ULogSource& source) {
  const log::ulog::Stats& st = source.stats();
  json topics = json::array();
  for (const log::ulog::Subscription& s : source.topics()) {
    const double span_s = static_cast<double>(s.last_us - s.first_us) * 1e-6;
    topics.push_back({{"topic", s.topic},
                      {"multi_id", s.multi_id},
                      {"messages", s.messages},
                      {"first_us", s.first_us},
                      {"last_us", s.last_us},
                      {"rate_hz", s.messages > 1 && span_s > 0 ? (s.messages - 1) / span_s : 0.0},
                      {"longest_gap_s", static_cast<double>(s.longest_gap_us) * 1e-6}});
  }
  json warnings = json::array();
  for (const log::ulog::LoggedText& text : st.warnings)
    warnings.push_back(
        {{"level", text.level}, {"timestamp_us", text.timestamp_us}, {"text", text.text}});
  return {{"version", st.version},
          {"start_us", st.start_us},
          {"utc_offset_us", source.utc_offset_us()},
          {"info", st.info},
          {"formats", st.formats},
          {"parameters", st.parameters},
          {"output_parameters", log::ulog_role_parameters(st.parameter_values)},
          {"output_roles", source.output_roles()},
          {"logged_messages", st.logged_texts},
          {"logged_warnings", warnings},
          {"dropouts", st.dropouts},
          {"dropout_ms", st.dropout_ms},
          {"syncs", st.syncs},
          {"appended_data", st.appended},
          {"truncated", st.truncated},
          {"corrupt_bytes", st.corrupt_bytes},
          {"bad_data_messages", st.bad_data_messages},
          {"unknown_messages", st.unknown_messages},
          {"topics", topics}};
}

/// A CSV's columns: each used one with its canonical column, unit and statistics, then the
/// ignored ones (header order).
json csv_columns(const LogSummary& summary, const Config& config,
                 const std::array<StreamStats, log::kFieldCount>& stats) {
  const std::map<std::string, std::string> units = log::foreign_layout(config).units;
  json columns = json::array();
  for (const auto& [canonical, column] : summary.columns_used) {
    const int field = log::field_of(canonical);
    const auto unit = units.find(canonical);
    json entry = {{"column", column}, {"canonical", canonical}};
    if (field >= 0) {
      const log::ColumnSpec& spec = log::kColumns[static_cast<std::size_t>(field)];
      const StreamStats& s = stats[static_cast<std::size_t>(field)];
      entry.update({{"unit", unit != units.end() ? unit->second : std::string(spec.unit)},
                    {"feeds", spec.meaning},
                    {"count", s.count},
                    {"rate_hz", s.rate_hz()},
                    {"longest_gap_s", s.longest_gap_us * 1e-6},
                    {"first", s.count > 0 ? json(s.first) : json(nullptr)},
                    {"last", s.count > 0 ? json(s.last) : json(nullptr)}});
    }
    columns.push_back(entry);
  }
  for (const std::string& column : summary.columns_ignored)
    columns.push_back({{"column", column}, {"canonical", nullptr}});
  return {{"columns", columns}};
}

/// The format, the per-stream statistics (sources only) and the format's own listing.
json describe_source(const std::string& path, const Config& config) {
  log::LogInput input(path);
  json out = {{"file", input.name()}, {"format", log::format_name(input.format().format)}};
  std::unique_ptr<log::RowSource> source;
  const log::ULogSource* ulog_source = nullptr;
  if (input.format().format == log::LogFormat::kULog) {
    auto opened = log::open_ulog_source(input, config);
    ulog_source = opened.get();
    source = std::move(opened);
  } else if (input.format().format == log::LogFormat::kHdf5 && !input.is_stdin()) {
    source = log::open_hdf5_source(path, config);
  } else if (input.format().format == log::LogFormat::kDataFlash) {
    if (input.size_bytes() >= 0) out["dataflash"] = log::dataflash_listing(path, config);
    source = log::open_dataflash_source(input, config);
  } else if (input.format().format == log::LogFormat::kNmea) {
    if (input.size_bytes() >= 0) out["nmea"] = log::nmea_listing(path);
    source = log::open_nmea_source(input, config);
  }
  if (!source) return out;
  std::vector<StreamStats> stats;
  try {
    stats = stream_stats(*source);
  } catch (const InputError& error) {  // NMEA with no usable fix or heading: listed anyway
    out["streams_error"] = error.what();
  }
  json streams = json::array();
  for (const StreamStats& s : stats) {
    if (s.name == log::kColumns[log::kTimeUs].name) {
      out["first_time_us"] = s.first_us;
      out["last_time_us"] = s.last_us;
      out["duration_s"] = (s.last_us - s.first_us) * 1e-6;
      out["time_origin"] = s.origin;
      continue;
    }
    const int field = log::field_of(s.name);
    streams.push_back({{"column", s.name},
                       {"origin", s.origin},
                       {"feeds", field >= 0 ? log::kColumns[field].meaning : ""},
                       {"count", s.count},
                       {"rate_hz", s.rate_hz()},
                       {"longest_gap_s", s.longest_gap_us * 1e-6},
                       {"first_time_us", s.count > 0 ? json(s.first_us) : json(nullptr)},
                       {"last_time_us", s.count > 0 ? json(s.last_us) : json(nullptr)},
                       {"first", s.count > 0 ? json(s.first) : json(nullptr)},
                       {"last", s.count > 0 ? json(s.last) : json(nullptr)}});
  }
  out["streams"] = streams;
  out["notes"] = source->notes();
  if (ulog_source) out["ulog"] = topics_json(*ulog_source);
  return out;
}

// Standard input can be read once: then only what a replay reads (no streams, no topics).
json describe(const std::string& path, const Config& config) {
  json out = path == "-" ? json{{"file", "<stdin>"}} : describe_source(path, config);
  std::set<std::string> present;
  if (out.contains("streams"))
    for (const json& s : out["streams"])
      if (s["count"].get<std::int64_t>() > 0) present.insert(s["column"].get<std::string>());
  {
    LogReadOptions options;
    options.warnings = false;
    std::int64_t steps = 0;
    // A CSV has no row source: its columns' statistics from the rows as the reader reads them.
    std::array<StreamStats, log::kFieldCount> csv_stats{};
    std::string time_column;
    if (!out.contains("streams")) {
      options.on_header = [&time_column](const LogSummary& s) { time_column = s.time_column; };
      options.on_row = [&](const std::array<double, log::kFieldCount>& value) {
        const double t = time_column == "time_s" ? value[log::kTimeS] * 1e6 : value[log::kTimeUs];
        for (std::size_t f = 0; f < value.size(); ++f) csv_stats[f].add(t, value[f]);
      };
    }
    try {
      const LogSummary s = read_log_grid(
          path, config, [&steps](const GridStep&) { ++steps; }, options);
      if (!out.contains("format")) out["format"] = s.format;
      out["replay"] = {
          {"format", s.format},
          {"rows", s.rows},
          {"fixes", s.fixes},
          {"fixes_rejected_gps_mode", s.fixes_rejected_gps_mode},
          {"headings", s.headings},
          {"grid_steps", s.grid_steps},
          {"step_s", s.step_s},
          {"gaps", s.gaps},
          {"grid_steps_skipped", s.grid_steps_skipped},
          {"surge_measurement", surge_measurement_name(s.surge_measurement)},
          {"surge_measurement_configured", configured_surge_measurement_name(config.surge)},
          {"columns_used", s.columns_used},
          {"columns_ignored", s.columns_ignored},
          {"warnings", s.warnings}};
      if (!out.contains("streams")) {  // a CSV: a column used is a column present
        for (const auto& [canonical, origin] : s.columns_used) present.insert(canonical);
        out["csv"] = csv_columns(s, config, csv_stats);
      }
    } catch (const InputError& error) {
      out["replay_error"] = error.what();
    }
  }
  json missing = json::array();
  for (const log::Field f : {log::kLat, log::kLon, log::kHeading, log::kSog, log::kCog,
                             log::kThrottle, log::kRudder, log::kGpsMode})
    // NMEA's gps_quality (GGA's fix quality) is what gps_mode is to the other formats.
    if (present.count(log::kColumns[f].name) == 0 &&
        !(f == log::kGpsMode && present.count(log::kColumns[log::kGpsQuality].name) > 0))
      missing.push_back(log::kColumns[f].name);
  out["missing"] = missing;
  return out;
}

std::string number(double value, int precision = 6) {
  std::ostringstream text;
  text << std::setprecision(precision) << value;
  return text.str();
}

void print_dataflash(const json& df, std::ostream& out) {
  out << "\nDataFlash: " << df["messages"].size() << " message types, " << df["parameters"]
      << " parameters; heading from " << df["heading_source"].get<std::string>() << '\n';
  out << "  messages (name: count, rate on the boot clock, instances):\n";
  for (const json& m : df["messages"]) {
    out << "    " << std::left << std::setw(5) << m["name"].get<std::string>() << ": " << m["count"]
        << ", " << number(m["rate_hz"].get<double>(), 3) << " Hz";
    for (const auto& [instance, of_instance] : m["instances"].items())
      out << ", [" << instance << "] " << of_instance["count"] << " at "
          << number(of_instance["rate_hz"].get<double>(), 3) << " Hz";
    out << '\n';
  }
  if (df["gps_instances"].size() > 1)
    out << "  GPS: " << df["gps_instances"].size() << " instances; fixes are read from [0]\n";
  out << "  output channels (SERVOn_FUNCTION, min/trim/max, reversed; read as):\n";
  if (df["outputs"].empty()) out << "    none with a function\n";
  for (const json& o : df["outputs"]) {
    const auto value = [&o](const char* key) {
      return o.contains(key) ? number(o[key].get<double>()) : std::string("-");
    };
    const std::string role = o["function_name"].get<std::string>();
    out << "    " << o["rcou"].get<std::string>() << ": function "
        << (o["function"].is_null() ? std::string("not logged") : o["function"].dump())
        << (role.empty() ? "" : " (" + role + ")") << ", " << value("MIN") << "/" << value("TRIM")
        << "/" << value("MAX") << ", reversed " << value("REVERSED") << "; read as "
        << (o["read_as"].get<std::string>().empty() ? std::string("nothing")
                                                    : o["read_as"].get<std::string>())
        << '\n';
  }
  for (const json& t : df["texts"])
    out << "  MSG " << (t["time_us"].is_null() ? std::string("-") : t["time_us"].dump())
        << " us: " << t["text"].get<std::string>() << '\n';
  for (const auto& [reason, count] : df["skipped"].items())
    if (count.get<std::int64_t>() > 0) out << "  skipped: " << reason << " " << count << '\n';
}

void print_nmea(const json& n, std::ostream& out) {
  out << "\nNMEA: " << n["lines"] << " lines, " << n["not_sentence_lines"]
      << " not a sentence\n  sentences (talker id: count (decoded), rate, bad checksums, "
         "malformed; feeds):\n";
  for (const json& s : n["sentences"])
    out << "    " << s["talker"].get<std::string>() << " " << std::left << std::setw(4)
        << s["sentence"].get<std::string>() << ": " << s["count"] << " (" << s["decoded"] << "), "
        << number(s["rate_hz"].get<double>(), 3) << " Hz, " << s["bad_checksum"] << ", "
        << s["malformed"] << "; " << s["feeds"].get<std::string>() << '\n';
  if (n["sentences_not_listed"].get<std::int64_t>() > 0)
    out << "  " << n["sentences_not_listed"] << " sentences of further addresses not listed\n";
}

void print_text(const json& d, std::ostream& out) {
  out << d["file"].get<std::string>() << ": " << d.value("format", std::string("?")) << '\n';
  if (d.contains("duration_s"))
    out << "  duration " << number(d["duration_s"].get<double>()) << " s, time_us from "
        << d["time_origin"].get<std::string>() << "\n";
  if (d.contains("streams")) {
    out << "\nStreams (column <- origin: count, rate, longest gap, first .. last; feeds)\n";
    for (const json& s : d["streams"])
      out << "  " << std::left << std::setw(13) << s["column"].get<std::string>() << " <- "
          << s["origin"].get<std::string>() << ": " << s["count"].get<std::int64_t>() << ", "
          << number(s["rate_hz"].get<double>(), 3) << " Hz, gap "
          << number(s["longest_gap_s"].get<double>(), 3) << " s, "
          << (s["first"].is_null() ? std::string("no value")
                                   : number(s["first"].get<double>(), 9) + " .. " +
                                         number(s["last"].get<double>(), 9))
          << "\n      feeds: " << s["feeds"].get<std::string>() << '\n';
    for (const json& note : d["notes"]) out << "  note: " << note.get<std::string>() << '\n';
  }
  if (d.contains("ulog")) {
    const json& u = d["ulog"];
    out << "\nULog version " << u["version"] << ": " << u["formats"] << " formats, "
        << u["parameters"] << " parameters, " << u["logged_messages"] << " logged messages, "
        << u["dropouts"] << " dropouts (" << u["dropout_ms"] << " ms)"
        << (u["truncated"].get<bool>() ? ", truncated" : "") << '\n';
    if (!u["output_roles"].get<std::string>().empty())
      out << "  output roles from " << u["output_roles"].get<std::string>() << '\n';
    if (!u["output_parameters"].empty()) {
      out << "  output parameters:";
      const char* separator = " ";
      for (const auto& [name, value] : u["output_parameters"].items()) {
        out << separator << name << " = " << number(value.get<double>());
        separator = ", ";
      }
      out << '\n';
    }
    for (const auto& [key, value] : u["info"].items())
      out << "  " << key << ": " << value.get<std::string>() << '\n';
    out << "  topics (name [multi_id]: messages, rate, longest gap):\n";
    for (const json& t : u["topics"])
      out << "    " << t["topic"].get<std::string>() << " [" << t["multi_id"]
          << "]: " << t["messages"] << ", " << number(t["rate_hz"].get<double>(), 3) << " Hz, gap "
          << number(t["longest_gap_s"].get<double>(), 3) << " s\n";
    for (const json& w : u["logged_warnings"])
      out << "  logged (level " << w["level"] << ") at " << w["timestamp_us"]
          << " us: " << w["text"].get<std::string>() << '\n';
  }
  if (d.contains("streams_error"))
    out << "  the streams stop: " << d["streams_error"].get<std::string>() << '\n';
  if (d.contains("dataflash")) print_dataflash(d["dataflash"], out);
  if (d.contains("nmea")) print_nmea(d["nmea"], out);
  if (d.contains("csv")) {
    out << "\nColumns (the log's -> canonical [unit]: count, rate, longest gap; feeds)\n";
    for (const json& c : d["csv"]["columns"]) {
      const std::string column = c["column"].get<std::string>();
      out << "  " << std::left << std::setw(16) << (column.empty() ? "(unnamed)" : column)
          << " -> ";
      if (c["canonical"].is_null()) {
        out << "(not used)\n";
        continue;
      }
      out << c["canonical"].get<std::string>();
      if (c.contains("unit"))
        out << " [" << c["unit"].get<std::string>() << "]: " << c["count"] << ", "
            << number(c["rate_hz"].get<double>(), 3) << " Hz, gap "
            << number(c["longest_gap_s"].get<double>(), 3) << " s; "
            << c["feeds"].get<std::string>();
      out << '\n';
    }
  }
  if (d.contains("replay")) {
    const json& r = d["replay"];
    out << "\nA replay reads " << r["rows"] << " rows: " << r["fixes"] << " fixes ("
        << r["fixes_rejected_gps_mode"] << " rejected by gps_mode), " << r["headings"]
        << " headings; " << r["grid_steps"] << " grid steps of " << r["step_s"] << " s, "
        << r["gaps"] << " gap(s) (" << r["grid_steps_skipped"]
        << " steps skipped); surge measurement " << r["surge_measurement"].get<std::string>()
        << (r.value("surge_measurement_configured", "") == "auto" ? " (the log's, under \"auto\")"
                                                                  : "")
        << '\n';
    for (const json& w : r["warnings"]) out << "  warning: " << w.get<std::string>() << '\n';
  } else if (d.contains("replay_error")) {
    out << "\nA replay cannot read it: " << d["replay_error"].get<std::string>() << '\n';
  }
  out << "\nMissing: ";
  if (d["missing"].empty()) out << "nothing";
  for (std::size_t i = 0; i < d["missing"].size(); ++i)
    out << (i ? ", " : "") << d["missing"][i].get<std::string>();
  out << '\n';
}

}  // namespace

Command add_info_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "info",
      "Describe a log: its format, the streams found (rates, gaps, first and last values),\n"
      "what each feeds, what is missing, and what a replay would read");
  struct Flags {
    std::string log;
    std::vector<std::string> configs;
    bool json = false;
  };
  auto flags = std::make_shared<Flags>();
  app->add_option("LOG", flags->log, kLogHelp)->required();
  app->add_option("-c,--config", flags->configs,
                  "JSON configuration (column mapping, ulog instance, ...); repeat to combine")
      ->allow_extra_args(false);
  app->add_flag("--json", flags->json, "Print JSON instead of text");
  return {app, [flags]() {
            const Config config = load_configs(flags->configs);
            const json description = describe(flags->log, config);
            if (flags->json)
              std::cout << description.dump(2) << '\n';
            else
              print_text(description, std::cout);
            return description.contains("replay") ? 0 : 1;
          }};
}

}  // namespace jaia_aie::cli
