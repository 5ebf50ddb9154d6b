#include "tune/tune_log.hpp"

#include <cmath>

#include "jaia_aie/nan.hpp"
#include "replay/navigation_feed.hpp"
#include "replay/pipeline.hpp"

namespace jaia_aie::tune {

namespace {

/// Only the increment filters (the navigation filter tune runs itself, on the samples kept), no
/// reconstructed tracks, no geodetic output.
ForwardPassOptions increment_filters_only(bool warnings, bool progress) {
  ForwardPassOptions options;
  options.navigation = false;
  options.tracks = false;
  options.geodetic = false;
  options.warnings = warnings;
  options.progress = progress;
  return options;
}

void blank_truth(GridStep& g) {
  using grid::kNaN;
  g.true_north_m = g.true_east_m = g.true_heading_rad = g.true_speed_mps = kNaN;
  g.true_thrust_n = g.true_yaw_torque_nm = kNaN;
}

/// Tune's reading of the forward pass: every raw sample and grid step kept, the truth blanked.
class LogRecorder : public ForwardPassObserver {
 public:
  explicit LogRecorder(TuneLog& log) : log_(log) {}
  bool on_sample(const LogSample& sample) override {
    log_.samples.push_back(sample);
    return true;
  }
  void on_step(std::size_t /*lane*/, const GridStep& g, const StepEstimates& /*e*/,
               const ReplayPipeline& /*pipeline*/) override {
    log_.steps.push_back(g);
    blank_truth(log_.steps.back());
  }

 private:
  TuneLog& log_;
};

/// The inputs a navigation filter of `config` holds after each grid step, as replay's does.
class HeldInputs : public ForwardPassObserver {
 public:
  HeldInputs(const NavigationConfig& config, std::vector<std::array<double, 2>>& inputs)
      : config_(config), inputs_(inputs) {}
  void on_step(std::size_t /*lane*/, const GridStep& /*g*/, const StepEstimates& e,
               const ReplayPipeline& /*pipeline*/) override {
    const NavigationInputs u = navigation_inputs(config_, e);
    inputs_.push_back({u.surge, u.yaw});
  }

 private:
  const NavigationConfig& config_;
  std::vector<std::array<double, 2>>& inputs_;
};

}  // namespace

TuneLog load_tune_log(const std::string& path, const Config& config,
                      const LogReadOptions& options) {
  TuneLog log;
  ForwardPass pass(config, increment_filters_only(options.warnings, options.progress));
  LogRecorder recorder(log);
  log.summary = pass.run(path, recorder);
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
  if (n.input_source.surge == InputSource::kNone && n.input_source.heading == InputSource::kNone)
    return series;
  series.inputs.reserve(log.steps.size());
  ForwardPass pass(config, increment_filters_only(false, false));
  HeldInputs inputs(n, series.inputs);
  pass.run(log, inputs);
  return series;
}

ChannelSeries channel_series(const TuneLog& log, Channel channel,
                             SurgeMeasurement surge_measurement) {
  ChannelSeries series;
  series.measured.reserve(log.steps.size());
  for (const GridStep& g : log.steps) {
    const double y =
        channel == Channel::kSurge ? surge_increment_m(g, surge_measurement) : g.dtheta_meas_rad;
    series.measured.push_back(y);
    if (std::isfinite(y)) ++series.measurements;
  }
  return series;
}

}  // namespace jaia_aie::tune
