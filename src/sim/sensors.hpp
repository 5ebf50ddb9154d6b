#pragma once
// The sensors: when they sample (SampleClock) and what they report (GPS, compass, the tank's
// distance and speed instruments), each drawing from its own random streams.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "common/random.hpp"
#include "sim/log_row.hpp"
#include "sim/scenario.hpp"

namespace jaia_aie::sim {

/// Resolutions of the values the sensors report (and the log writes with their decimals).
constexpr double kTankDistanceResolutionM = 0.001;
constexpr double kTankSpeedResolutionMps = 0.001;
constexpr double kHdopResolution = 0.01;
/// GGA's quality of a fix before the first of gps.fix_quality_changes: autonomous.
constexpr int kAutonomousQuality = 1;

/// `value` rounded to a multiple of `quantum` (0: unchanged).
inline double quantize(double value, double quantum) {
  return quantum > 0.0 ? std::round(value / quantum) * quantum : value;
}

/// Sample instants are whole microseconds, like the vehicle's `_utime_`.
inline double round_to_microsecond(double time_s) { return std::round(time_s * 1e6) / 1e6; }

/// Sample instants k / rate + uniform jitter, rounded to µs, never before 0.
class SampleClock {
 public:
  SampleClock(double rate_hz, double jitter_s, std::uint64_t seed, std::uint64_t stream);
  double next_s() const { return next_s_; }
  void advance();

 private:
  void draw();

  double period_s_;
  double jitter_s_;
  RandomStream random_;
  long long index_ = 0;
  double next_s_ = 0.0;
};

/// GPS: white noise + a correlated Gauss–Markov error ("bias") + outliers, drop-outs as
/// alternating exponential up/down periods; speed and course over ground from the ground
/// velocity (current included) plus white noise per axis; hdop; the GGA quality along the run
/// (gps.fix_quality_changes) scales the white and correlated errors.
class GpsModel {
 public:
  explicit GpsModel(const Scenario& scenario);

  /// Fills the GPS fields of `row` (whose truth is set) from the true velocity over ground;
  /// returns false inside a drop-out. The fix is left in the local frame (gps_north_m, ...).
  bool measure(LogRow& row, double ground_north_mps, double ground_east_mps);

 private:
  /// The last of gps.fix_quality_changes with from_s <= time_s (null: none yet); times in
  /// order, so a run costs one pass over the list.
  const FixQualityChange* quality_at(double time_s);

  /// The next gap starts an exponential up-time after `from_s` and lasts an exponential time.
  void schedule_gap(double from_s);

  GpsParameters p_;
  RandomStream noise_;
  RandomStream bias_random_;
  RandomStream dropout_;
  RandomStream outlier_;
  RandomStream velocity_;
  RandomStream hdop_;
  GaussMarkov bias_north_;
  GaussMarkov bias_east_;
  bool has_previous_ = false;
  double previous_s_ = 0.0;
  double gap_start_s_ = 0.0;
  double gap_end_s_ = 0.0;
  std::size_t changes_passed_ = 0;  // fix_quality_changes with from_s <= the latest fix's time
};

/// Compass: the true heading + a bias (constant + Gauss–Markov drift) + white noise, quantised,
/// in [0, 360).
class CompassModel {
 public:
  explicit CompassModel(const Scenario& scenario);
  /// Sets `row.heading_deg` from `row.true_heading_deg` (samples in time order).
  void measure(LogRow& row);

 private:
  CompassParameters p_;
  RandomStream noise_;
  RandomStream drift_random_;
  GaussMarkov drift_deg_;
  bool has_previous_ = false;
  double previous_s_ = 0.0;
};

/// The tank's instruments: distance from the start line and speed through the water, white
/// noise, quantised to kTankDistanceResolutionM and kTankSpeedResolutionMps.
class TankInstruments {
 public:
  explicit TankInstruments(const Scenario& scenario);
  /// Sets `row.distance_m` and `row.speed_mps` from the truth of `row`.
  void measure(LogRow& row);

 private:
  double distance_noise_m_;
  double speed_noise_mps_;
  RandomStream noise_;
};

}  // namespace jaia_aie::sim
