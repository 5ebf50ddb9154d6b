#pragma once
// Helpers of the log and replay tests: scratch directories, inline logs written to files, grids
// collected, CSV outputs read back.
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "gtest/gtest.h"
#include "jaia_aie/angles.hpp"
#include "log/log_reader.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie::test {

constexpr double kDeg = kRadiansPerDegree;

inline std::vector<GridStep> read_grid(const std::string& path, const Config& config,
                                       LogSummary* summary = nullptr) {
  std::vector<GridStep> steps;
  LogReadOptions options;
  options.warnings = false;
  LogSummary s = read_log_grid(
      path, config, [&](const GridStep& g) { steps.push_back(g); }, options);
  if (summary != nullptr) *summary = s;
  return steps;
}

/// Latitude/longitude of a point `north`, `east` metres from (lat0, lon0) in its tangent plane.
inline std::pair<double, double> geodetic(double lat0, double lon0, double north, double east) {
  GeographicLib::LocalCartesian plane(lat0, lon0, 0.0);
  double lat = 0.0, lon = 0.0, h = 0.0;
  plane.Reverse(east, north, 0.0, lat, lon, h);
  return {lat, lon};
}

inline std::string fixed(double value, int decimals = 12) {
  std::ostringstream out;
  out.precision(decimals);
  out << std::fixed << value;
  return out.str();
}

/// The CSV as rows of cells (header included).
inline std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

inline int column_index(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// Whether any of `warnings` contains `text`.
inline bool has_warning(const std::vector<std::string>& warnings, const std::string& text) {
  for (const std::string& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace jaia_aie::test
