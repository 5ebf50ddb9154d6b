#include "replay/pipeline.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "common/errors.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/nan.hpp"

namespace jaia_aie {

namespace {

using grid::kNaN;

double degrees_0_360(double rad) { return wrap_360(rad * kDegreesPerRadian); }

}  // namespace

void check_command_columns(const Config& config, const LogSummary& log) {
  for (const ChannelConfig* c : {&config.surge, &config.heading}) {
    const char* column = c->channel == Channel::kSurge ? "throttle_pct" : "rudder_pct";
    if (c->kf.input == KfInput::kCommand && log.columns_used.count(column) == 0)
      throw InputError(log.file + ": " + channel_name(c->channel) +
                       ".kf.input is \"command\" but the log has no '" + column + "' column");
  }
}

ReplayPipeline::ReplayPipeline(const ResolvedSettings& settings, bool geodetic, bool fixed_size_aie)
    : surge_measurement_(settings.surge_measurement), geodetic_(geodetic) {
  make_filters(surge_, settings.surge, settings.step_s, fixed_size_aie);
  make_filters(heading_, settings.heading, settings.step_s, fixed_size_aie);
  if (settings.surge_measurement_from_log) {
    surge_if_sog_ = std::make_unique<ChannelFilters>();
    make_filters(*surge_if_sog_, settings.surge_if_sog, settings.step_s, fixed_size_aie);
  }
  truth_.surge_measurement = settings.surge_measurement;
}

ReplayPipeline::ReplayPipeline(const Config& config, SurgeMeasurement surge_measurement,
                               bool geodetic, bool fixed_size_aie)
    : ReplayPipeline(resolve_settings(config, surge_measurement), geodetic, fixed_size_aie) {}

void ReplayPipeline::make_filters(ChannelFilters& filters, const ChannelConfig& channel,
                                  double step_s, bool fixed_size_aie) {
  try {
    const IncrementModel<double> model = channel.make_model(step_s);
    filters.aie = std::make_unique<ChannelAie>(model, channel.noise, channel.aie, fixed_size_aie);
    filters.kf = std::make_unique<KalmanFilter<double>>(model, channel.noise);
    filters.augkf =
        std::make_unique<AugmentedKalmanFilter<double>>(model, channel.noise, channel.augkf);
    filters.nominal_input = channel.kf.nominal_input;
    filters.config = channel;
  } catch (const std::invalid_argument& error) {
    throw InputError(std::string("configuration, channel '") + channel_name(channel.channel) +
                     "': " + error.what());
  }
}

void ReplayPipeline::run_channel(ChannelFilters& f, double y, double command,
                                 StepEstimates::Channel& out) {
  out.increment[kMeasured] = y;
  out.status[kAie] = f.aie->step(y);
  double u = f.nominal_input;
  if (f.config.kf.input == KfInput::kCommand) {
    if (std::isfinite(command)) f.held_command = command;
    u = f.config.kf.command_input(f.held_command);
  }
  out.status[kKf] = f.kf->step(y, u);
  out.status[kAugkf] = f.augkf->step(y);
  out.increment[kAie] = f.aie->output();
  out.increment[kKf] = f.kf->output();
  out.increment[kAugkf] = f.augkf->output();
  out.input = {kNaN, f.aie->input(), u, f.augkf->input()};  // the KF's: the input it was given
  out.innovation = {kNaN, f.aie->innovation(), f.kf->innovation(), f.augkf->innovation()};
  for (int filter = kFirstFilter; filter < kEstimatorCount; ++filter) {
    for (std::size_t b = 0; b < kStatusBitNames.size(); ++b)
      if (out.status[filter].has(kStatusBitNames[b].first)) ++f.status_counts[filter][b];
    if (std::isfinite(y)) f.innovation[filter].add(out.innovation[filter]);
  }
}

const StepEstimates& ReplayPipeline::step(const GridStep& g) {
  StepEstimates& e = estimates_;
  if (surge_if_sog_ && surge_choice_.see(g)) {  // "auto": the log has chosen at this step
    surge_measurement_ = truth_.surge_measurement = surge_choice_.measurement();
    if (surge_measurement_ == SurgeMeasurement::kSog) std::swap(surge_, *surge_if_sog_);
    surge_if_sog_.reset();
  }
  run_channel(surge_, surge_increment_m(g, surge_measurement_), g.throttle_pct, e.surge);
  if (surge_if_sog_) {  // not chosen yet: no increment at this step for either
    StepEstimates::Channel unused;
    run_channel(*surge_if_sog_, kNaN, g.throttle_pct, unused);
  }
  run_channel(heading_, g.dtheta_meas_rad, g.rudder_pct, e.heading);

  // Tracks (docs/algorithm.md §5): start at the measured position and heading of step 0 (the
  // newest sample before it when step 0 has none), then integrate the chord of each arc at the
  // mid heading.
  e.north_m[kMeasured] = g.north_meas_m;
  e.east_m[kMeasured] = g.east_meas_m;
  e.heading_deg[kMeasured] =
      std::isfinite(g.heading_meas_rad) ? degrees_0_360(g.heading_meas_rad) : kNaN;
  if (g.k == 0) {
    const double north0 = std::isfinite(g.north_meas_m) ? g.north_meas_m : g.held_north_m;
    const double east0 = std::isfinite(g.east_meas_m) ? g.east_meas_m : g.held_east_m;
    const double heading0 =
        std::isfinite(g.heading_meas_rad) ? g.heading_meas_rad : g.held_heading_rad;
    for (int est = kAie; est < kEstimatorCount; ++est) track_[est] = {north0, east0, heading0};
    if (geodetic_) plane_.emplace(g.origin_lat_deg, g.origin_lon_deg);
  } else {
    for (int est = kAie; est < kEstimatorCount; ++est)
      track_[est] = advance_track(track_[est], e.surge.increment[est], e.heading.increment[est]);
  }
  for (int est = kAie; est < kEstimatorCount; ++est) {
    e.north_m[est] = track_[est].north_m;
    e.east_m[est] = track_[est].east_m;
    e.heading_deg[est] = degrees_0_360(track_[est].heading_rad);
  }
  if (geodetic_) {
    for (int est = 0; est < kEstimatorCount; ++est) {
      if (std::isfinite(e.north_m[est]) && std::isfinite(e.east_m[est])) {
        plane_->reverse(e.north_m[est], e.east_m[est], e.lat_deg[est], e.lon_deg[est]);
      } else {
        e.lat_deg[est] = kNaN;
        e.lon_deg[est] = kNaN;
      }
    }
  }
  e.truth.north_m = g.true_north_m;
  e.truth.east_m = g.true_east_m;
  e.truth.heading_deg =
      std::isfinite(g.true_heading_rad) ? degrees_0_360(g.true_heading_rad) : kNaN;
  e.truth.speed_mps = g.true_speed_mps;
  e.truth.lat_deg = kNaN;
  e.truth.lon_deg = kNaN;
  if (geodetic_ && std::isfinite(g.true_north_m) && std::isfinite(g.true_east_m))
    plane_->reverse(g.true_north_m, g.true_east_m, e.truth.lat_deg, e.truth.lon_deg);
  evaluate(g);
  previous_ = g;
  ++steps_;
  return e;
}

void ReplayPipeline::evaluate(const GridStep& g) {
  const StepEstimates& e = estimates_;
  ++truth_.steps;
  // No true increment at the first step, nor at the first after a gap (log/resampler.hpp).
  const bool after_previous = g.k != 0 && g.k == previous_.k + 1;
  const double true_dS =
      !after_previous ? kNaN
                      : signed_plane_distance(g.true_north_m - previous_.true_north_m,
                                              g.true_east_m - previous_.true_east_m,
                                              previous_.true_heading_rad, g.true_heading_rad);
  const double true_dtheta =
      !after_previous ? kNaN : wrap_pi(g.true_heading_rad - previous_.true_heading_rad);
  const double true_heading_deg = g.true_heading_rad * kDegreesPerRadian;
  for (int est = 0; est < kEstimatorCount; ++est) {
    truth_.dS_m[est].add(e.surge.increment[est] - true_dS);
    truth_.dtheta_rad[est].add(e.heading.increment[est] - true_dtheta);
    truth_.heading_deg[est].add(
        wrap_pi((e.heading_deg[est] - true_heading_deg) / kDegreesPerRadian) * kDegreesPerRadian);
    truth_.position_m[est].add(
        plane_distance(e.north_m[est] - g.true_north_m, e.east_m[est] - g.true_east_m));
  }
  truth_.surge_aie.add(e.surge.input[kAie], g.true_thrust_n);
  truth_.surge_augkf.add(e.surge.input[kAugkf], g.true_thrust_n);
  truth_.heading_aie.add(e.heading.input[kAie], g.true_yaw_torque_nm);
  truth_.heading_augkf.add(e.heading.input[kAugkf], g.true_yaw_torque_nm);
}

}  // namespace jaia_aie
