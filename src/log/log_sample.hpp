#pragma once
// One raw sample of a log, at its own time (not resampled): what the event-driven navigation
// filter fuses, or the command it holds (LogReadOptions::on_sample). Each kind is its own type
// with its unit in its field names (PX4 ekf2's gnssSample, magSample are the model), so that
// fusing a course as a heading, or degrees as radians, does not compile. The log reader makes
// them in one place (GridReader::forward_samples, from the canonical columns every format is read
// into), so every reader hands on the same types.
//
// t_s is seconds since the first grid time (GridStep::t_s's clock; negative before the grid
// starts). The samples are small and trivially copyable: replay queues them per navigation
// thread and may spill them to a file as raw bytes (replay/spill_array.hpp).
#include <limits>
#include <type_traits>
#include <variant>

namespace jaia_aie {

/// A GPS fix. gps_quality, fix_sd_m (the receiver's own σ per axis, m; NMEA GST) and hdop are
/// the log's for this fix (NaN: not in the log): fix_use (config/config.hpp) turns them into the
/// variance the filter fuses and whether the GPS-bias state applies, when it is fused, so that
/// `tune` may change the configuration after reading.
struct FixSample {
  double t_s = 0.0;
  double latitude_deg = 0.0, longitude_deg = 0.0;  ///< WGS-84
  float gps_quality = std::numeric_limits<float>::quiet_NaN();
  float fix_sd_m = std::numeric_limits<float>::quiet_NaN();
  float hdop = std::numeric_limits<float>::quiet_NaN();
};

/// A compass heading, the mounting offset applied: degrees clockwise from north in [0, 360).
struct HeadingSample {
  double t_s = 0.0;
  double heading_deg = 0.0;
};

/// A speed over ground [m/s].
struct SogSample {
  double t_s = 0.0;
  double sog_mps = 0.0;
};

/// A course over ground: degrees clockwise from north in [0, 360).
struct CogSample {
  double t_s = 0.0;
  double cog_deg = 0.0;
};

/// A change of the rudder or throttle command [%] (NaN: not in the log). No measurement: they
/// schedule the yaw rate's and the speed's process noise (docs/navigation.md).
struct CommandSample {
  double t_s = 0.0;
  double rudder_pct = 0.0;
  double throttle_pct = std::numeric_limits<double>::quiet_NaN();
};

/// Any one of them. The sensors come first, in NavigationSensor's order (the index orders the
/// samples the reader holds until the grid starts), then the command.
using LogSample = std::variant<FixSample, HeadingSample, SogSample, CogSample, CommandSample>;
inline constexpr int kLogSampleKinds = static_cast<int>(std::variant_size_v<LogSample>);

static_assert(std::is_trivially_copyable_v<LogSample>, "samples are spilled as raw bytes");
static_assert(sizeof(LogSample) <= 48, "a sample is queued per thread: keep it small");

/// The sample's time (its t_s).
inline double sample_time(const LogSample& sample) {
  return std::visit([](const auto& s) { return s.t_s; }, sample);
}

/// Moves the sample's time by dt_s.
inline void shift_sample_time(LogSample& sample, double dt_s) {
  std::visit([dt_s](auto& s) { s.t_s += dt_s; }, sample);
}

/// A visitor made of one lambda per sample type (std::visit(Overloaded{...}, sample)): a type
/// without its lambda does not compile.
template <class... Visitors>
struct Overloaded : Visitors... {
  using Visitors::operator()...;
};
template <class... Visitors>
Overloaded(Visitors...) -> Overloaded<Visitors...>;

}  // namespace jaia_aie
