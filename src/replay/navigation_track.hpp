#pragma once
// The navigation filter and its RTS smoother in a replay (docs/navigation.md): every raw sample
// (log/log_sample.hpp) is fused at its own time; the increment filters' input estimates on the
// grid are held over each grid step to drive the filter's dynamics; the forward estimate is
// read out at each grid time. After the log, a backward pass smooths the forward records.
// Memory is bounded whatever the log's length: the sample queue, the forward records and the
// grid points go to temporary files beyond one in-memory chunk each (replay/spill_array.hpp),
// and the smoother keeps one entry per grid step (replay/grid_smoother.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "common/geodesy.hpp"
#include "config/config.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "log/grid_step.hpp"
#include "log/heading_offset.hpp"
#include "log/log_sample.hpp"
#include "replay/evaluation.hpp"
#include "replay/grid_smoother.hpp"
#include "replay/navigation_feed.hpp"
#include "replay/pipeline.hpp"
#include "replay/spill_array.hpp"

namespace jaia_aie {

/// The navigation estimate at one grid time (angles in degrees, [0, 360); 1σ from the
/// covariance; lat/lon NaN unless geodetic).
struct NavigationPoint {
  double north_m = 0.0, east_m = 0.0, lat_deg = 0.0, lon_deg = 0.0;
  double heading_rad = 0.0;  ///< (−π, π], for the increments
  double heading_deg = 0.0, speed_mps = 0.0, course_deg = 0.0;
  double sd_north_m = 0.0, sd_east_m = 0.0, sd_heading_deg = 0.0, sd_speed_mps = 0.0;
  double cov_north_east_m2 = 0.0;  ///< for the 95 % ellipse
  Status status;  ///< forward: every bit raised since the previous grid time; smooth: the step's
};

/// The forward filter's compass_bias_sensitivity() of north, east, heading and speed: the σ of
/// a NavigationPoint carry the unestimated compass bias through it.
using BiasSensitivity = std::array<double, 4>;

/// Both estimates at one grid step, and the smoothed increments.
struct NavigationEstimates {
  NavigationPoint nav, smooth;
  double dS_smooth_m = 0.0, dtheta_smooth_rad = 0.0;  ///< NaN at k = 0
};

/// One sensor's update at a filter time (navigation_samples.csv), in the sensor's display unit
/// (m, deg, m/s): the innovation ν, the square roots of the diagonal of its covariance S, the
/// NIS νᵀ S⁻¹ ν and the χ² gate it was tested against. NaN where the sensor had no update (and
/// in [1] for the scalar sensors).
struct NavigationUpdate {
  std::array<double, 2> innovation{}, sd{};
  double nis = 0.0, gate = 0.0;
};
using NavigationUpdates = std::array<NavigationUpdate, kNavigationSensors>;

/// One filter time of navigation_samples.csv (--every-sample): both estimates there.
struct NavigationSampleRow {
  double t_s = 0.0;  ///< the filter time, on the grid's clock (GridStep::t_s)
  /// Forward: the filtered estimate; status: the bits its prediction and updates raised.
  /// Smooth: the RTS estimate; status: its backward step's.
  NavigationPoint nav, smooth;
  NavigationUpdates updates{};  ///< each sensor's update at this time
};

class NavigationSamples;  // replay/navigation_samples.hpp

/// Errors of the forward filter and the smoother against the truth, and their consistency.
struct NavigationEvaluation {
  struct Errors {
    RmsAccumulator position_m, heading_deg, speed_mps, dS_m, dtheta_rad;
    std::int64_t inside_position = 0, position_checked = 0;  ///< 95 % ellipse
    std::int64_t inside_heading = 0, heading_checked = 0;    ///< 95 % interval
    std::int64_t inside_speed = 0, speed_checked = 0;
  };
  Errors nav, smooth;
  /// Adds "nav" and "smooth" to every entry of truth_json["rmse"] (and "used"), and a
  /// "consistency" object.
  void add_to(nlohmann::json& truth_json) const;
  std::string table() const;
};

class NavigationTrack {
 public:
  /// `chunk`: records per in-memory chunk of each spill (a test makes it small).
  NavigationTrack(const ResolvedSettings& settings, bool geodetic, std::size_t chunk = 1024);
  /// As above with resolve_settings(config).
  NavigationTrack(const Config& config, bool geodetic, std::size_t chunk = 1024);
  ~NavigationTrack();

  /// Before the first sample: also keep every forward record (spilled), so that smooth() gives
  /// the exact RTS estimate at every filter time, not only on the grid (--every-sample).
  void keep_every_sample();

  /// A raw sample (before the grid step at or after its time).
  void add_sample(const LogSample& sample);
  /// Fuses the samples up to g's time, predicts to it and returns the forward estimate there.
  const NavigationPoint& step(const GridStep& g);
  /// After the increment filters ran step g: their inputs, held until the next grid step.
  void hold_inputs(const StepEstimates& e) { hold_inputs(inputs(e)); }
  void hold_inputs(const NavigationInputs& inputs);
  /// The inputs of the configured sources in e. Reads only what the constructor set, so another
  /// thread may call it while this one runs (replay/navigation_thread.hpp).
  NavigationInputs inputs(const StepEstimates& e) const;
  /// After the last step: the backward pass. Then smoothed(k) is available.
  void smooth();
  /// The estimates at grid step k, after smooth(), in order k = 0, 1, ... (each call is the
  /// next step; also evaluates against the truth).
  NavigationEstimates next_smoothed();
  std::int64_t grid_steps() const { return grid_.size(); }
  /// After smooth(), with keep_every_sample(): the rows of navigation_samples.csv, in time
  /// order (0 <= i < sample_rows()); none without it.
  std::int64_t sample_rows() const;
  NavigationSampleRow sample_row(std::int64_t i);

  const NavigationEvaluation& evaluation() const { return evaluation_; }
  /// summary.json's "navigation": input sources, per-sensor counts, innovation RMS, mean NIS.
  nlohmann::json summary_json() const;
  /// For stderr: each divergence's recovery, each sensor whose mean NIS per degree of freedom is
  /// outside the 0.1–99.9 % quantiles of χ²(10)/10 (docs/navigation.md, "Divergence"), and a
  /// heading off the course under way by a constant offset as tune would write it (a compass off
  /// the keel: log/heading_offset.hpp). `surge_along_heading`: the increment filters take the
  /// fixes' difference along the heading, which that offset scales by its cosine (said with it).
  std::vector<std::string> warnings(bool surge_along_heading = false) const;

 private:
  friend class NavigationFeed;  // advance, fuse and fuse_velocity are its updates
  using Filter = NavigationFilter<double>;
  using Record = Filter::Record;
  struct GridEntry {
    NavigationPoint nav;
    double true_north_m, true_east_m, true_heading_rad, true_speed_mps;
    BiasSensitivity bias_sensitivity;
  };
  struct SensorStatistics {
    RmsAccumulator innovation;
    /// The velocity vector's innovations and their predicted σ, along and across the filter's
    /// heading: which way a model that does not fit is off (summary.json, the warnings).
    RmsAccumulator along, across, predicted_along, predicted_across;
    double nis_sum = 0.0;
    std::int64_t nis_count = 0;
    /// Σ log N(ν; 0, S) over every innovation formed (gated ones too) but a sensor's first,
    /// which re-initialises from a guess: the log-likelihood the model gives the log.
    double log_likelihood = 0.0;
    std::int64_t log_likelihood_terms = 0;
  };

  void advance(double t);
  void add_record();
  void fuse(const LogSample& sample);
  /// SOG and COG of one epoch as the ground-velocity vector (NavigationConfig::velocity_vector).
  void fuse_velocity(const SogSample& sog, const CogSample& cog);
  /// After an update: its innovation into the statistics (and the every-sample rows); the
  /// mean NIS only when the gate accepted it (`before`: the sensor's counts before it).
  void note(NavigationSensor sensor, const NavigationSensorCounts& before, double scale);
  /// The point of x and P, its σ with the unestimated compass bias's share σ_b² j jᵀ added.
  NavigationPoint point(const Filter::Vector& x, const Filter::Matrix& P,
                        const BiasSensitivity& j) const;
  NavigationPoint covariance_point(const Filter::Vector& x, const Filter::Matrix& P) const;
  BiasSensitivity bias_sensitivity() const;
  void evaluate(NavigationEvaluation::Errors& errors, const NavigationPoint& p, const GridEntry& g,
                double dS, double dtheta, const GridEntry* previous) const;

  NavigationConfig config_;
  bool geodetic_;
  Filter filter_;
  std::optional<LocalPlane> plane_;
  SpillArray<LogSample> samples_;
  std::int64_t next_sample_ = 0;
  GridSmoother<Filter::kStates> smoother_;
  SpillArray<GridEntry> grid_;
  SpillArray<NavigationPoint> smoothed_;  ///< in reverse order of k
  std::int64_t pending_k_ = -1;           ///< the grid step at the filter's current time
  Status since_grid_;
  Status since_time_;  ///< the bits raised at the filter's current time (every-sample rows)
  std::unique_ptr<NavigationSamples> every_sample_;  ///< null without keep_every_sample()
  NavigationPoint current_;
  std::array<SensorStatistics, kNavigationSensors> statistics_{};
  /// The filter's times of divergence (kNavigationDiverged), the first kDivergenceTimesKept.
  static constexpr std::size_t kDivergenceTimesKept = 100;
  std::vector<double> divergence_times_;
  std::int64_t next_k_ = 0;
  std::int64_t yaw_commands_ = 0;    ///< rudder commands held (changes of rudder_pct)
  std::int64_t speed_commands_ = 0;  ///< throttle commands held (with a change of either)
  NavigationPoint previous_smoothed_;
  GridEntry previous_grid_{}, previous_forward_{};
  bool started_ = false;
  NavigationEvaluation evaluation_;
  std::size_t chunk_;
  /// Course against heading under way, from every sample: the offset the headings still carry.
  HeadingOffsetComparisons heading_offset_;
};

}  // namespace jaia_aie
