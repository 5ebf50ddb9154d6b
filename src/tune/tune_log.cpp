#include "tune/tune_log.hpp"

#include <cmath>

#include "jaia_aie/nan.hpp"
#include "replay/navigation_feed.hpp"
#include "replay/pipeline.hpp"

namespace jaia_aie::tune {

namespace {

void blank_truth(GridStep& g) {
  using grid::kNaN;
  g.true_north_m = g.true_east_m = g.true_heading_rad = g.true_speed_mps = kNaN;
  g.true_thrust_n = g.true_yaw_torque_nm = kNaN;
}

}  // namespace

TuneLog load_tune_log(const std::string& path, const Config& config,
                      const LogReadOptions& options) {
  TuneLog log;
  LogReadOptions read = options;
  read.on_sample = [&log](const LogSample& sample) { log.samples.push_back(sample); };
  log.summary = read_log_grid(
      path, config,
      [&log](const GridStep& g) {
        log.steps.push_back(g);
        blank_truth(log.steps.back());
      },
      read);
  return log;
}

NavigationSeries navigation_series(const TuneLog& log, const Config& config) {
  NavigationSeries series;
  series.samples = log.samples;
  for (const LogSample& sample : log.samples)
    if (std::holds_alternative<FixSample>(sample)) ++series.fixes;
  series.grid_t_s.reserve(log.steps.size());
  for (const GridStep& g : log.steps) series.grid_t_s.push_back(g.t_s);
  if (!log.steps.empty()) {
    series.origin_lat_deg = log.steps.front().origin_lat_deg;
    series.origin_lon_deg = log.steps.front().origin_lon_deg;
  }
  const NavigationConfig& n = config.navigation;
  if (n.surge_source == InputSource::kNone && n.heading_source == InputSource::kNone) return series;
  ReplayPipeline pipeline(config, config.surge.measurement, false);
  series.inputs.reserve(log.steps.size());
  for (const GridStep& g : log.steps) {
    const StepEstimates& e = pipeline.step(g);
    series.inputs.push_back(
        {navigation_input(n.surge_source, e.surge), navigation_input(n.heading_source, e.heading)});
  }
  return series;
}

ChannelSeries channel_series(const TuneLog& log, Channel channel,
                             SurgeMeasurement surge_measurement) {
  ChannelSeries series;
  series.measured.reserve(log.steps.size());
  for (const GridStep& g : log.steps) {
    const double dS =
        surge_measurement == SurgeMeasurement::kSog ? g.dS_sog_m : g.dS_gps_difference_m;
    const double y = channel == Channel::kSurge ? dS : g.dtheta_meas_rad;
    series.measured.push_back(y);
    if (std::isfinite(y)) ++series.measurements;
  }
  return series;
}

}  // namespace jaia_aie::tune
