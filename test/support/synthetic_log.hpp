#pragma once
// A small deterministic log generator (native CSV with ground truth) for tests, the golden
// replay and the benchmark. Not the project's simulator (src/sim): just a vehicle with a
// first-order surge and yaw response to sinusoidal commands, GPS at a fraction of the compass
// rate, deterministic noise (common/random.hpp, one stream per source, identical on every
// platform). Used only by tests and the replay benchmark.
#include <cstdint>
#include <ostream>
#include <string>

namespace jaia_aie {

struct SyntheticLogOptions {
  std::int64_t rows = 600;
  double rate_hz = 10.0;  ///< row (compass) rate
  int gps_every = 2;      ///< a fix on every n-th row (10 Hz / 2 = 5 Hz)
  std::uint64_t seed = 1;
  bool truth = true;     ///< write the true_* columns
  bool sog = true;       ///< write sog_mps
  bool time_us = false;  ///< time_us (µs since the epoch) instead of time_s
  double start_time_s = 1000.0;
  double gps_noise_m = 0.5;  ///< standard deviation per axis
  double heading_noise_deg = 1.0;
  double sog_noise_mps = 0.05;
  /// No fix in [gps_gap_start_s, gps_gap_start_s + gps_gap_length_s) (relative to the start).
  double gps_gap_start_s = -1.0, gps_gap_length_s = 0.0;
  double origin_lat_deg = 42.3601, origin_lon_deg = -71.0589;
};

/// Writes the header and `options.rows` rows.
void write_synthetic_log(std::ostream& out, const SyntheticLogOptions& options);
/// Writes the log to the file `path` and returns `path` (for tests that replay from a file).
std::string write_synthetic_log_file(const std::string& path, const SyntheticLogOptions& options);

}  // namespace jaia_aie
