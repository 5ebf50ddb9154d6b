#pragma once
// The estimators of a replay, one grid step at a time: per channel the adaptive input
// estimator (AIE), the Kalman filter with the nominal input (KF) and the random-walk augmented
// Kalman filter (augKF); the tracks reconstructed from each (docs/algorithm.md §5); counts,
// innovation statistics and, when the log has ground truth, the errors against it.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "common/geodesy.hpp"
#include "config/config.hpp"
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/status.hpp"
#include "log/grid_step.hpp"
#include "log/log_reader.hpp"
#include "replay/channel_aie.hpp"
#include "replay/evaluation.hpp"
#include "replay/resolved_settings.hpp"

namespace jaia_aie {

/// One reconstructed track (docs/algorithm.md §5): position in the tangent plane and the heading
/// θ̂_k = θ(t_0) + Σ_{1≤j≤k} Δθ̂_j (radians, clockwise from north, not wrapped).
struct TrackPoint {
  double north_m = 0.0, east_m = 0.0, heading_rad = 0.0;
};

/// N_{k+1} = N_k + ΔŜ_{k+1} cos(θ̂_k + Δθ̂_{k+1}/2), E likewise with sin, θ̂_{k+1} = θ̂_k + Δθ̂_{k+1}:
/// the chord of the circular arc, at the mid heading.
inline TrackPoint advance_track(const TrackPoint& p, double dS_m, double dtheta_rad) {
  const double mid = p.heading_rad + 0.5 * dtheta_rad;
  return {p.north_m + dS_m * std::cos(mid), p.east_m + dS_m * std::sin(mid),
          p.heading_rad + dtheta_rad};
}

/// Everything computed at one grid step.
struct StepEstimates {
  struct Channel {
    std::array<double, kEstimatorCount> increment{};  ///< ΔS [m] or Δθ [rad]; [kMeasured] = meas
    /// û of the AIE and the augmented KF; NaN for the measurement and the KF (nominal input).
    std::array<double, kEstimatorCount> input{};
    std::array<double, kEstimatorCount> innovation{};  ///< [kMeasured] unused (NaN)
    std::array<Status, kEstimatorCount> status{};      ///< [kMeasured] unused (0)
  };
  Channel surge, heading;
  // Tracks, per estimator ([kMeasured] = the measured, interpolated positions).
  std::array<double, kEstimatorCount> heading_deg{}, north_m{}, east_m{}, lat_deg{}, lon_deg{};
  /// The log's ground truth at this step, for the outputs' figures (NaN where the log has none).
  struct Truth {
    double north_m = 0.0, east_m = 0.0, lat_deg = 0.0, lon_deg = 0.0, heading_deg = 0.0,
           speed_mps = 0.0;
  };
  Truth truth;
};

/// The surge increment a filter taking `measurement` sees at `g` (NaN: none): replay's and tune's.
inline double surge_increment_m(const GridStep& g, SurgeMeasurement measurement) {
  return select_surge_increment(measurement, g.dS_gps_difference_m, g.dS_gps_along_heading_m,
                                g.dS_sog_m);
}

/// With kf.input = "command" the log must have the channel's command column: InputError naming
/// the log and the column otherwise (call once the header is read).
void check_command_columns(const Config& config, const LogSummary& log);

class ReplayPipeline {
 public:
  /// `geodetic`: also convert the tracks back to latitude/longitude (not needed to evaluate).
  /// Throws InputError if a filter rejects the configuration.
  /// `fixed_size_aie` false: always the run-time-sized AIE (replay/channel_aie.hpp).
  ReplayPipeline(const ResolvedSettings& settings, bool geodetic, bool fixed_size_aie = true);
  /// As above with resolve_settings(config, surge_measurement).
  ReplayPipeline(const Config& config, SurgeMeasurement surge_measurement, bool geodetic,
                 bool fixed_size_aie = true);

  /// Runs every estimator on step g (steps must come in order, from k = 0).
  const StepEstimates& step(const GridStep& g);

  const StepEstimates& last() const { return estimates_; }
  const ChannelAie& aie(Channel channel) const {
    return channel == Channel::kSurge ? *surge_.aie : *heading_.aie;
  }
  int theta_size(Channel channel) const { return aie(channel).theta_size(); }
  std::int64_t steps() const { return steps_; }
  /// The surge measurement the filters take (with "auto": "gps_difference" until the log chose).
  SurgeMeasurement surge_measurement() const { return surge_measurement_; }
  const TruthEvaluation& truth() const { return truth_; }

  /// RMS innovation of filter `estimator` of `channel`, over steps with a measurement.
  double innovation_rms(Channel channel, int estimator) const {
    return (channel == Channel::kSurge ? surge_ : heading_).innovation[estimator].rms();
  }
  /// How many steps filter `estimator` of `channel` raised status bit kStatusBitNames[bit].
  std::int64_t status_count(Channel channel, int estimator, std::size_t bit) const {
    return (channel == Channel::kSurge ? surge_ : heading_).status_counts[estimator][bit];
  }

 private:
  struct ChannelFilters {
    std::unique_ptr<ChannelAie> aie;
    std::unique_ptr<KalmanFilter<double>> kf;
    std::unique_ptr<AugmentedKalmanFilter<double>> augkf;
    double nominal_input = 1.0;
    ChannelConfig config;  ///< kf.input and the command mapping
    double held_command = std::numeric_limits<double>::quiet_NaN();
    std::array<std::array<std::int64_t, kStatusBitNames.size()>, kEstimatorCount> status_counts{};
    std::array<RmsAccumulator, kEstimatorCount> innovation{};  ///< [kMeasured] unused
  };
  static void make_filters(ChannelFilters& filters, const ChannelConfig& channel, double step_s,
                           bool fixed_size_aie);
  static void run_channel(ChannelFilters& filters, double measurement, double command,
                          StepEstimates::Channel& out);
  void evaluate(const GridStep& g);

  SurgeMeasurement surge_measurement_;
  bool geodetic_;
  ChannelFilters surge_, heading_;
  /// surge.measurement "auto", until the log has chosen: `surge_` takes "gps_difference" and
  /// these the "sog" V2; both see only steps without an increment until then.
  std::unique_ptr<ChannelFilters> surge_if_sog_;
  SurgeMeasurementChoice surge_choice_;
  std::optional<LocalPlane> plane_;
  std::array<TrackPoint, kEstimatorCount> track_{};
  StepEstimates estimates_;
  std::int64_t steps_ = 0;
  TruthEvaluation truth_;
  GridStep previous_;
};

}  // namespace jaia_aie
