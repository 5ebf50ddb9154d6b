#pragma once
// Set-up shared by the replay tests that run the whole replay on a synthetic log.
#include <gtest/gtest.h>

#include <cstdint>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "config/config.hpp"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {

/// Copies the CSV log at `path` to `out_path` with each cell of the column named `column`
/// replaced by `rewrite(row, cell)` (data rows counted from 0; the header kept); returns
/// `out_path`. A test's way to blank or turn one sensor of a synthetic log.
template <class Rewrite>
std::string rewrite_csv_column(const std::string& path, const std::string& out_path,
                               const std::string& column, Rewrite rewrite) {
  std::ifstream in(path);
  std::ofstream out(out_path);
  std::string line;
  int index = -1;
  for (int row = -1; std::getline(in, line); ++row) {
    std::stringstream cells(line);
    std::string cell, joined;
    for (int c = 0; std::getline(cells, cell, ','); ++c) {
      if (row < 0 && cell == column) index = c;
      joined += (c == 0 ? "" : ",") + (row >= 0 && c == index ? rewrite(row, cell) : cell);
    }
    out << joined << '\n';
  }
  EXPECT_GE(index, 0) << path << " has no column " << column;
  return out_path;
}

/// Replay options for a synthetic log of `rows` rows written to dir/sim.csv, outputs in dir/out,
/// no warnings on stderr.
inline ReplayOptions synthetic_replay_options(const ScratchDir& dir, std::int64_t rows = 300) {
  SyntheticLogOptions log;
  log.rows = rows;
  ReplayOptions options;
  options.log_path = write_synthetic_log_file(dir.file("sim.csv"), log);
  options.output_dir = dir.file("out");
  options.warnings = false;
  return options;
}

/// {"navigation": {KEY: VALUE}} (VALUE as JSON text) is refused by an error that names `named`.
inline void expect_navigation_value_refused(const std::string& key, const std::string& value,
                                            const std::string& named) {
  try {
    parse_config(nlohmann::json::parse(R"({"navigation": {")" + key + "\": " + value + "}}"),
                 "bad.json");
    ADD_FAILURE() << key << ": " << value << " was accepted";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
  }
}

}  // namespace jaia_aie::test
