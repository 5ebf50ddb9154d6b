// `jaia-aie convert LOG -o OUT.csv [-c CONFIG]`: what the reader takes from a log of any format
// it reads, row by row, as a native CSV log (canonical columns; docs/outputs.md), so that a
// user can check it and any other tool can read it.
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/number_format.hpp"
#include "config/config.hpp"
#include "log/log_reader.hpp"

namespace jaia_aie::cli {

namespace {

/// The native CSV text of the rows the reader hands over: the header from the columns the log
/// has (schema order), then one line per row, a missing value as an empty cell.
class NativeCsvWriter {
 public:
  explicit NativeCsvWriter(std::ostream& out) : out_(out) {}

  void header(const LogSummary& summary) {
    for (int field = 0; field < log::kFieldCount; ++field) {
      const char* name = log::kColumns[static_cast<std::size_t>(field)].name;
      if (summary.columns_used.count(name) == 0) continue;
      fields_.push_back(field);
      line_ += (line_.empty() ? "" : ",") + std::string(name);
    }
    integer_time_ = summary.time_column == "time_us";
    out_ << line_ << '\n';
  }

  void row(const std::array<double, log::kFieldCount>& value) {
    line_.clear();
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (i > 0) line_ += ',';
      const int field = fields_[i];
      const double v = value[static_cast<std::size_t>(field)];
      if (!std::isfinite(v)) continue;
      if (field == log::kTimeUs && integer_time_)
        line_ += std::to_string(static_cast<long long>(v));  // exact: µs since 1970 < 2^53
      else
        append_shortest(line_, v);
    }
    line_ += '\n';
    out_ << line_;
    ++rows_;
  }

  std::int64_t rows() const { return rows_; }

 private:
  std::ostream& out_;
  std::vector<int> fields_;
  std::string line_;
  bool integer_time_ = false;
  std::int64_t rows_ = 0;
};

}  // namespace

Command add_convert_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "convert",
      "Write what jaia-aie reads from a log (CSV, JDV export, HDF5, ArduPilot DataFlash) as a\n"
      "native CSV log: one row per row read, canonical columns with units in their names");
  struct Flags {
    std::string log, output;
    std::vector<std::string> configs;
    bool quiet = false;
  };
  auto flags = std::make_shared<Flags>();
  app->add_option("LOG", flags->log, kLogHelp)->required();
  app->add_option("-o,--output", flags->output, "the native CSV to write; '-' = stdout")
      ->required();
  app->add_option("-c,--config", flags->configs,
                  "JSON configuration (column mapping, hdf5, dataflash); repeat to combine")
      ->allow_extra_args(false);
  app->add_flag("-q,--quiet", flags->quiet, "No warnings on stderr");
  return {app, [flags]() {
            const Config config = load_configs(flags->configs);
            std::optional<AtomicOutputFile> file;
            if (flags->output != "-") file.emplace(flags->output);
            NativeCsvWriter writer(file ? file->stream() : std::cout);
            LogReadOptions options;
            options.warnings = !flags->quiet;
            options.allow_no_grid = true;
            options.on_header = [&writer](const LogSummary& summary) { writer.header(summary); };
            options.on_row = [&writer](const std::array<double, log::kFieldCount>& value) {
              writer.row(value);
            };
            const LogSummary summary = read_log_grid(
                flags->log, config, [](const GridStep&) {}, options);
            if (file) file->commit();
            if (!flags->quiet)
              std::cerr << "jaia-aie: convert: " << writer.rows() << " rows (" << summary.fixes
                        << " fixes, " << summary.headings << " headings) from " << summary.file
                        << " (" << summary.format << ")"
                        << (file ? " to " + file->path() : std::string()) << '\n';
            return 0;
          }};
}

}  // namespace jaia_aie::cli
