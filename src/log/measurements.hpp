#pragma once
// The filters' measurements from the resampled grid (docs/algorithm.md §2): the surge increment
// ΔS_k (GPS difference |r_k − r_{k−1}| or the integral of the interpolated speed over ground) and
// the heading increment Δθ_k = wrap(θ_k − θ_{k−1}), with angles converted to radians. The rule is
// grid::IncrementRule, shared with the firmware's IncrementBuilder.
#include <cstdint>
#include <string>

#include "config/config.hpp"
#include "jaia_aie/step_grid.hpp"
#include "log/grid_step.hpp"
#include "log/resampler.hpp"

namespace jaia_aie::log {

class MeasurementBuilder {
 public:
  /// `surge`: its measurement, or the log's choice where it is "auto" (measurement_from_log).
  MeasurementBuilder(const ChannelConfig& surge, double origin_lat_deg, double origin_lon_deg)
      : surge_measurement_(surge.measurement),
        from_log_(surge.measurement_from_log),
        origin_lat_deg_(origin_lat_deg),
        origin_lon_deg_(origin_lon_deg) {}

  /// Grid step k (in order from 0) at t_s seconds after the first grid time.
  GridStep build(const ResampledStep& step, std::int64_t k, double t_s);
  /// What dS_meas_m is (with "auto": "gps_difference" until the log has chosen).
  SurgeMeasurement surge_measurement() const { return surge_measurement_; }
  /// Under "auto", once every step is built: why the choice made at the first increment does not
  /// fit the whole log by tune's rule (SOG is data where it has an increment on at least half as
  /// many steps as the GPS difference); empty when it fits or the measurement was named.
  std::string choice_doubt() const;

 private:
  SurgeMeasurement surge_measurement_;
  bool from_log_;
  SurgeMeasurementChoice choice_;
  std::int64_t sog_steps_ = 0, gps_steps_ = 0;  ///< steps with each increment (under "auto")
  double origin_lat_deg_, origin_lon_deg_;
  grid::IncrementRule rule_;
};

}  // namespace jaia_aie::log
