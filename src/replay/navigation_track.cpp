#include "replay/navigation_track.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common/errors.hpp"
#include "common/json_text.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/nan.hpp"
#include "replay/navigation_samples.hpp"  // NavigationTrack::every_sample_
#include "replay/pipeline.hpp"

namespace jaia_aie {

namespace {

using grid::kNaN;
/// 95 % quantiles of χ² with 2 degrees of freedom and of the standard normal (two-sided).
constexpr double kChiSquare95TwoDof = 5.991;
constexpr double kNormal95 = 1.959964;
/// Without the compass-bias state, the part of the compass's whole error that is bias (the
/// constant and the drift: √(2.1² − 1²) = 1.85°, config.hpp's split) does not average out: it is
/// carried in the reported covariance as a consider state, never estimated (docs/navigation.md,
/// "The heading's interval"). With the state the bias is the state's, and this is 0.
double unestimated_bias_variance(const NavigationConfig& n) {
  if (n.compass_bias) return 0.0;
  const double sd =
      std::sqrt(kCompassWholeSdDeg * kCompassWholeSdDeg - kCompassWhiteSdDeg * kCompassWhiteSdDeg) *
      kRadiansPerDegree;
  return sd * sd;
}

NavigationFilter<double> make_filter(const ResolvedSettings& settings) {
  Validation validation;
  auto filter = NavigationFilter<double>::create(settings.navigation, &validation);
  if (!filter) throw InputError("configuration: " + std::string(validation.error));
  return *filter;
}

}  // namespace

NavigationTrack::NavigationTrack(const Config& config, bool geodetic, std::size_t chunk)
    : NavigationTrack(resolve_settings(config), geodetic, chunk) {}

NavigationTrack::NavigationTrack(const ResolvedSettings& settings, bool geodetic, std::size_t chunk)
    : config_(settings.navigation_config),
      geodetic_(geodetic),
      filter_(make_filter(settings)),
      samples_(chunk),
      smoother_(chunk),
      grid_(chunk),
      smoothed_(chunk),
      chunk_(chunk) {}

void NavigationTrack::add_sample(const LogSample& sample) {
  heading_offset_.add(sample);
  if (navigation_needs(filter_.settings(), sample)) samples_.push_back(sample);
}

// To time t; the record of the time left behind (with its grid step, if any) is kept.
void NavigationTrack::advance(double t) {
  if (started_ && t > filter_.time()) add_record();
  started_ = true;
  const Status status = filter_.predict_to(t);
  since_grid_.bits |= status.bits;
  since_time_.bits |= status.bits;
  if (status.has(kNavigationDiverged) && divergence_times_.size() < kDivergenceTimesKept)
    divergence_times_.push_back(t);
}

void NavigationTrack::add_record() {
  if (every_sample_) {
    const Record record = filter_.record();
    smoother_.add(record, pending_k_);
    every_sample_->add(record, since_time_, pending_k_, bias_sensitivity());
  } else {
    smoother_.add(filter_.record_view(), pending_k_);  // read in place: no copy
  }
  since_time_ = Status{};
  pending_k_ = -1;
}

void NavigationTrack::note(NavigationSensor sensor, const NavigationSensorCounts& before,
                           double scale) {
  const NavigationSensorCounts& counts = filter_.counts(sensor);
  if (counts.fused == before.fused && counts.rejected == before.rejected)
    return;  // skipped: no innovation formed
  SensorStatistics& statistics = statistics_[sensor];
  const auto& innovation = filter_.innovation(sensor);
  const auto& S = filter_.innovation_covariance(sensor);
  const bool two_axes = sensor == kSensorGps || sensor == kSensorVelocity;
  statistics.innovation.add(innovation(0) * scale);
  if (two_axes) statistics.innovation.add(innovation(1) * scale);
  const bool first = before.fused == 0 && before.rejected == 0;
  if (!first || (sensor != kSensorGps && sensor != kSensorHeading)) {
    const double det = two_axes ? S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0) : S(0, 0);
    constexpr double kLogTwoPi = 1.8378770664093453;
    statistics.log_likelihood -=
        0.5 * (filter_.nis(sensor) + std::log(det) + (two_axes ? 2.0 : 1.0) * kLogTwoPi);
    ++statistics.log_likelihood_terms;
  }
  if (sensor == kSensorVelocity) {
    const double psi = filter_.state()(kNavHeading), c = std::cos(psi), s = std::sin(psi);
    const Eigen::Vector2d along(c, s), across(-s, c);
    statistics.along.add(along.dot(innovation));
    statistics.across.add(across.dot(innovation));
    statistics.predicted_along.add(std::sqrt(along.dot(S * along)));
    statistics.predicted_across.add(std::sqrt(across.dot(S * across)));
  }
  // The consistency check (mean NIS) is over the innovations the gate let through; a rejected
  // one (an outlier's NIS under a centimetre σ is ~10⁶) and a reset's are counted apart.
  if (counts.rejected == before.rejected && counts.resets == before.resets) {
    statistics.nis_sum += filter_.nis(sensor);
    ++statistics.nis_count;
  }
  if (every_sample_) every_sample_->note_update(filter_, sensor, scale);
}

void NavigationTrack::fuse(const LogSample& sample) {
  const std::optional<NavigationSensor> sensor = sensor_of(sample);
  if (!sensor) {  // a command, no measurement: count what each schedule holds
    const Status status = fuse_sample(filter_, config_, *plane_, sample);
    since_grid_.bits |= status.bits;
    since_time_.bits |= status.bits;
    const CommandSample& command = std::get<CommandSample>(sample);
    const NavigationSettings<double>& s = filter_.settings();
    if (s.yaw_noise_schedule.enabled && std::isfinite(command.rudder_pct)) ++yaw_commands_;
    if (s.speed_noise_schedule.enabled && std::isfinite(command.throttle_pct)) ++speed_commands_;
    return;
  }
  const NavigationSensorCounts before = filter_.counts(*sensor);
  const Status status = fuse_sample(filter_, config_, *plane_, sample);
  since_grid_.bits |= status.bits;
  since_time_.bits |= status.bits;
  const bool angle = *sensor == kSensorHeading || *sensor == kSensorCog;
  note(*sensor, before, angle ? kDegreesPerRadian : 1.0);
}

void NavigationTrack::fuse_velocity(const SogSample& sog, const CogSample& cog) {
  const NavigationSensorCounts before = filter_.counts(kSensorVelocity);
  const Status status = fuse_velocity_pair(filter_, config_, sog, cog);
  since_grid_.bits |= status.bits;
  since_time_.bits |= status.bits;
  note(kSensorVelocity, before, 1.0);
}

BiasSensitivity NavigationTrack::bias_sensitivity() const {
  const Filter::Vector& j = filter_.compass_bias_sensitivity();
  return {j(kNavNorth), j(kNavEast), j(kNavHeading), j(kNavSpeed)};
}

NavigationPoint NavigationTrack::point(const Filter::Vector& x, const Filter::Matrix& P,
                                       const BiasSensitivity& j) const {
  NavigationPoint p = covariance_point(x, P);
  const double v = unestimated_bias_variance(config_);
  if (v == 0.0) return p;
  const auto widen = [](double& sd, double scale, double share) {
    sd = std::sqrt(sd * sd + share * share * scale);
  };
  widen(p.sd_north_m, v, j[0]);
  widen(p.sd_east_m, v, j[1]);
  p.cov_north_east_m2 += v * j[0] * j[1];
  widen(p.sd_heading_deg, v, j[2] * kDegreesPerRadian);
  widen(p.sd_speed_mps, v, j[3]);
  return p;
}

NavigationPoint NavigationTrack::covariance_point(const Filter::Vector& x,
                                                  const Filter::Matrix& P) const {
  NavigationPoint p;
  p.north_m = x(kNavNorth);
  p.east_m = x(kNavEast);
  p.heading_rad = wrap_pi(x(kNavHeading));
  p.heading_deg = wrap_360(x(kNavHeading) * kDegreesPerRadian);
  p.speed_mps = x(kNavSpeed);
  const double c = std::cos(x(kNavHeading)), s = std::sin(x(kNavHeading));
  const double vn = x(kNavSpeed) * c + x(kNavCurrentNorth);
  const double ve = x(kNavSpeed) * s + x(kNavCurrentEast);
  p.course_deg = wrap_360(std::atan2(ve, vn) * kDegreesPerRadian);
  p.sd_north_m = std::sqrt(P(kNavNorth, kNavNorth));
  p.sd_east_m = std::sqrt(P(kNavEast, kNavEast));
  p.cov_north_east_m2 = P(kNavNorth, kNavEast);
  p.sd_heading_deg = std::sqrt(P(kNavHeading, kNavHeading)) * kDegreesPerRadian;
  p.sd_speed_mps = std::sqrt(P(kNavSpeed, kNavSpeed));
  p.lat_deg = p.lon_deg = kNaN;
  if (geodetic_ && plane_ && std::isfinite(p.north_m) && std::isfinite(p.east_m))
    plane_->reverse(p.north_m, p.east_m, p.lat_deg, p.lon_deg);
  return p;
}

const NavigationPoint& NavigationTrack::step(const GridStep& g) {
  if (!plane_) plane_.emplace(g.origin_lat_deg, g.origin_lon_deg);
  next_sample_ =
      NavigationFeed(config_, filter_.settings()).feed_to(g.t_s, samples_, next_sample_, *this);
  if (next_sample_ == samples_.size()) {
    samples_.clear();
    next_sample_ = 0;
  }
  pending_k_ = g.k;
  const BiasSensitivity sensitivity = bias_sensitivity();
  current_ = point(filter_.state(), filter_.covariance(), sensitivity);
  current_.status = since_grid_;
  since_grid_ = Status{};
  const GridEntry entry{current_,           g.true_north_m,   g.true_east_m,
                        g.true_heading_rad, g.true_speed_mps, sensitivity};
  grid_.push_back(entry);
  const bool first = g.k == 0;
  evaluate(evaluation_.nav, current_, entry,
           first ? kNaN
                 : signed_plane_distance(current_.north_m - previous_forward_.nav.north_m,
                                         current_.east_m - previous_forward_.nav.east_m,
                                         previous_forward_.nav.heading_rad, current_.heading_rad),
           first ? kNaN : wrap_pi(current_.heading_rad - previous_forward_.nav.heading_rad),
           first ? nullptr : &previous_forward_);
  previous_forward_ = entry;
  return current_;
}

NavigationInputs NavigationTrack::inputs(const StepEstimates& e) const {
  return navigation_inputs(config_, e);
}

void NavigationTrack::hold_inputs(const NavigationInputs& inputs) {
  // Before the input estimators have a value (NaN) the previous input stays.
  if (std::isfinite(inputs.surge) && std::isfinite(inputs.yaw))
    since_grid_.bits |= filter_.set_inputs(inputs.surge, inputs.yaw).bits;
}

void NavigationTrack::smooth() {
  if (!started_) return;
  add_record();
  smoother_.smooth(
      [this](std::int64_t k, const Filter::Vector& x, const Filter::Matrix& P, Status status) {
        // The forward J at the same time: where the heading follows the compass both are 1
        // (J_s = J_f + C (J_s⁺ − Φ J_f) keeps a constant J), the case that matters. The smoother
        // goes from the last grid entry to the first; k is the log's grid step, which skips the
        // steps of a gap, so it is no index into grid_.
        const BiasSensitivity j = grid_[grid_.size() - 1 - smoothed_.size()].bias_sensitivity;
        NavigationPoint p = point(x, P, j);
        p.status = status;
        smoothed_.push_back(p);
        if (every_sample_) every_sample_->smooth_back_from(k, x, P, status);
      });
  if (smoothed_.size() != grid_.size())
    throw std::logic_error("navigation: the smoother's records do not match the grid");  // a bug
}

NavigationEstimates NavigationTrack::next_smoothed() {
  const GridEntry g = grid_[next_k_];
  const NavigationPoint s = smoothed_[smoothed_.size() - 1 - next_k_];
  NavigationEstimates out{g.nav, s, kNaN, kNaN};
  const bool first = next_k_ == 0;
  if (!first) {
    out.dS_smooth_m = signed_plane_distance(s.north_m - previous_smoothed_.north_m,
                                            s.east_m - previous_smoothed_.east_m,
                                            previous_smoothed_.heading_rad, s.heading_rad);
    out.dtheta_smooth_rad = wrap_pi(s.heading_rad - previous_smoothed_.heading_rad);
  }
  evaluate(evaluation_.smooth, s, g, out.dS_smooth_m, out.dtheta_smooth_rad,
           first ? nullptr : &previous_grid_);
  previous_smoothed_ = s;
  previous_grid_ = g;
  ++next_k_;
  return out;
}

void NavigationTrack::evaluate(NavigationEvaluation::Errors& errors, const NavigationPoint& p,
                               const GridEntry& g, double dS, double dtheta,
                               const GridEntry* previous) const {
  const double dn = p.north_m - g.true_north_m, de = p.east_m - g.true_east_m;
  errors.position_m.add(plane_distance(dn, de));
  const double heading_error = wrap_pi(p.heading_rad - g.true_heading_rad);
  errors.heading_deg.add(heading_error * kDegreesPerRadian);
  errors.speed_mps.add(p.speed_mps - g.true_speed_mps);
  const double true_dS =
      previous == nullptr ? kNaN
                          : signed_plane_distance(g.true_north_m - previous->true_north_m,
                                                  g.true_east_m - previous->true_east_m,
                                                  previous->true_heading_rad, g.true_heading_rad);
  const double true_dtheta =
      previous == nullptr ? kNaN : wrap_pi(g.true_heading_rad - previous->true_heading_rad);
  errors.dS_m.add(dS - true_dS);
  errors.dtheta_rad.add(dtheta - true_dtheta);
  if (std::isfinite(dn) && std::isfinite(de)) {
    // Inside the 95 % ellipse: eᵀ P⁻¹ e ≤ χ²₂(0.95), P the 2×2 position covariance.
    const double a = p.sd_north_m * p.sd_north_m, b = p.cov_north_east_m2,
                 c = p.sd_east_m * p.sd_east_m;
    const double determinant = a * c - b * b;
    const double nis = (c * dn * dn - 2.0 * b * dn * de + a * de * de) / determinant;
    ++errors.position_checked;
    if (determinant > 0.0 && nis <= kChiSquare95TwoDof) ++errors.inside_position;
  }
  if (std::isfinite(heading_error)) {
    ++errors.heading_checked;
    if (std::fabs(heading_error * kDegreesPerRadian) <= kNormal95 * p.sd_heading_deg)
      ++errors.inside_heading;
  }
  if (std::isfinite(g.true_speed_mps)) {
    ++errors.speed_checked;
    if (std::fabs(p.speed_mps - g.true_speed_mps) <= kNormal95 * p.sd_speed_mps)
      ++errors.inside_speed;
  }
}

}  // namespace jaia_aie
