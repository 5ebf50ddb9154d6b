#pragma once
// Helpers shared by the simulator tests: a calm scenario, CSV parsing and first-order fits.
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "jaia_aie/angles.hpp"
#include "sim/log_writer.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::sim::test {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream stream(line);
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

inline Table parse_csv(const std::string& text) {
  Table table;
  std::istringstream stream(text);
  std::string line;
  if (std::getline(stream, line)) table.header = split_csv_line(line);
  while (std::getline(stream, line)) table.rows.push_back(split_csv_line(line));
  return table;
}

/// A scenario without current, disturbance or compass error, so that heading hold is exact.
inline Scenario calm(Mission mission, double duration_s) {
  Scenario scenario = default_scenario(mission);
  scenario.duration_s = duration_s;
  scenario.environment.current_speed_mps = 0.0;
  scenario.environment.disturbance_surge_std_n = 0.0;
  scenario.environment.disturbance_sway_std_n = 0.0;
  scenario.environment.disturbance_yaw_std_n_m = 0.0;
  scenario.compass.noise_std_deg = 0.0;
  scenario.compass.bias_deg = 0.0;
  scenario.compass.bias_drift_std_deg = 0.0;
  scenario.compass.quantization_deg = 0.0;
  return scenario;
}

inline std::string to_csv(const SimulationResult& result,
                          TimeColumn time_column = TimeColumn::kSeconds) {
  std::ostringstream out;
  write_csv(result, time_column, out);
  return out.str();
}

/// Minimises a unimodal `cost` on [low, high] (golden section).
inline double golden_section(const std::function<double(double)>& cost, double low, double high) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double left = high - ratio * (high - low);
    const double right = low + ratio * (high - low);
    if (cost(left) < cost(right)) {
      high = right;
    } else {
      low = left;
    }
  }
  return 0.5 * (low + high);
}

/// Least squares y ≈ c1 x1 + c0; returns the residual sum of squares.
inline double linear_fit_rss(const std::vector<double>& x1, const std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  double s1 = 0, s11 = 0, sy = 0, s1y = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    s1 += x1[i];
    s11 += x1[i] * x1[i];
    sy += y[i];
    s1y += x1[i] * y[i];
  }
  const double determinant = n * s11 - s1 * s1;
  const double c1 = (n * s1y - s1 * sy) / determinant;
  const double c0 = (sy - c1 * s1) / n;
  double rss = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double residual = y[i] - c1 * x1[i] - c0;
    rss += residual * residual;
  }
  return rss;
}

/// First-order step fit: y = c0 + c1 (1 − e^{−a τ}), τ = max(0, t − t_step).
inline double fit_step_exponent(const std::vector<double>& t, const std::vector<double>& y,
                                double t_step) {
  return golden_section(
      [&](double a) {
        std::vector<double> regressor(t.size());
        for (std::size_t i = 0; i < t.size(); ++i) {
          regressor[i] = 1.0 - std::exp(-a * std::max(0.0, t[i] - t_step));
        }
        return linear_fit_rss(regressor, y);
      },
      0.05, 20.0);
}

/// First-order ramp fit of a heading (already unwrapped):
/// ψ = c0 + c1 (τ − (1 − e^{−a τ}) / a), τ = max(0, t − t_start).
inline double fit_ramp_exponent(const std::vector<double>& t, const std::vector<double>& heading,
                                double t_start) {
  return golden_section(
      [&](double a) {
        std::vector<double> regressor(t.size());
        for (std::size_t i = 0; i < t.size(); ++i) {
          const double tau = std::max(0.0, t[i] - t_start);
          regressor[i] = tau - (1.0 - std::exp(-a * tau)) / a;
        }
        return linear_fit_rss(regressor, heading);
      },
      0.05, 20.0);
}

inline std::vector<double> unwrap_degrees(const std::vector<double>& wrapped) {
  std::vector<double> unwrapped;
  for (std::size_t i = 0; i < wrapped.size(); ++i) {
    if (i == 0) {
      unwrapped.push_back(wrapped[0]);
      continue;
    }
    unwrapped.push_back(unwrapped.back() + angle_difference_deg(wrapped[i], wrapped[i - 1]));
  }
  return unwrapped;
}

}  // namespace jaia_aie::sim::test
