#pragma once
// The navigation filter: an event-driven EKF on position, heading, speed through the water, yaw
// rate, water current and the sensors' biases (docs/navigation.md, "Dynamics", "Measurements"),
// speed and yaw rate driven by the AIE's inputs through the identified channel models. Each
// sample is fused at its own time (predict_to, then fuse_*: K by an L D Lᵀ solve, the Joseph
// form, a χ² gate per sensor, a reset after a persistent run of rejections). Real-time: fixed
// sizes; no allocation, exception or I/O after construction.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/fixed_symmetric.hpp"
#include "jaia_aie/kalman_filter.hpp"  // detail::asymmetry_tolerance
#include "jaia_aie/navigation_model.hpp"
#include "jaia_aie/navigation_sensors.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "jaia_aie/status.hpp"
#include "jaia_aie/validation.hpp"

namespace jaia_aie {

template <class Scalar = double>
class NavigationFilter {
 public:
  /// Always all states; the biases switched off in the settings stay inert (navigation_settings).
  static constexpr int kStates = kNavMaxStates;
  using Vector = Eigen::Matrix<Scalar, kStates, 1>;
  using Matrix = Eigen::Matrix<Scalar, kStates, kStates>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
  using Record = NavigationRecord<Scalar, kStates>;
  using RecordView = NavigationRecordView<Scalar, kStates>;
  using Settings = NavigationSettings<Scalar>;

  static Validation validate(const Settings& s) noexcept { return validate_navigation_settings(s); }

  static std::optional<NavigationFilter> create(const Settings& s,
                                                Validation* validation = nullptr) noexcept {
    if (!detail::accept(validate(s), validation)) return std::nullopt;
    return NavigationFilter(s, Unchecked{});
  }

  /// Throws std::invalid_argument naming the offending setting.
  explicit NavigationFilter(const Settings& s) : NavigationFilter(checked(s), Unchecked{}) {}

  /// Back to x0, P0, no time and no inputs.
  void reset() noexcept {
    x_ = settings_.x0;
    if (!settings_.gps_bias) x_(kNavGpsBiasNorth) = x_(kNavGpsBiasEast) = Scalar(0);
    if (!settings_.compass_bias) x_(kNavCompassBias) = Scalar(0);
    P_ = settings_.P0_diagonal.asDiagonal();
    x_predicted_ = x_, P_predicted_ = P_;
    bias_sensitivity_.setZero();
    transition_.setIdentity();
    change_ = {};
    time_ = 0.0, started_ = false;
    input_speed_ = input_yaw_ = Scalar(0);
    compass_nis_ = {};
    yaw_noise_ = compass_nis_.scheduled_noise(settings_);  // no command yet
    commanded_ = false;
    throttle_ = {};
    sensors_ = {};
    compass_stuck_ = {};
    divergences_ = 0;
  }

  /// Inputs u_s, u_h held over the following predictions (ignored by a channel of source
  /// kNone). A non-finite input is not taken (the previous one stays) and is reported.
  Status set_inputs(const Scalar& speed_input, const Scalar& yaw_input) noexcept {
    using std::isfinite;
    Status status;
    if (isfinite(speed_input) && isfinite(yaw_input)) {
      input_speed_ = speed_input;
      input_yaw_ = yaw_input;
    } else {
      status.set(kNonFiniteInput);
    }
    return status;
  }

  /// The rudder command held over the following predictions, for settings().yaw_noise_schedule
  /// (without it the command changes nothing); a non-finite one is reported, not taken.
  Status set_yaw_command(const Scalar& command) noexcept {
    if (!std::isfinite(command)) return {kNonFiniteInput};
    yaw_noise_ = detail::scheduled_yaw_noise(settings_, command);
    commanded_ = true;
    return {};
  }

  /// The throttle command from now on, for settings().speed_noise_schedule (without it the
  /// command changes nothing); a non-finite one is reported, not taken.
  Status set_speed_command(const Scalar& command) noexcept {
    if (!std::isfinite(command)) return {kNonFiniteInput};
    throttle_.set(command, time_, settings_.speed_noise_schedule.window);
    return {};
  }

  /// Predicts to time t [s]. The first call only sets the time; an equal time (a duplicated
  /// timestamp) does nothing; an earlier or non-finite time changes nothing and is reported.
  /// The interval is integrated in ceil(dt / max_substep_s) sub-steps, at most max_substeps.
  Status predict_to(double t) noexcept {
    Status status;
    if (!std::isfinite(t) || (started_ && t < time_)) {
      status.set(kTimeWentBackwards);
      return status;
    }
    if (!started_ || t == time_) {
      started_ = true;
      time_ = t;
      return status;
    }
    const double dt = t - time_;
    const int substeps = detail::navigation_substeps(settings_, dt);
    const Scalar h = Scalar(dt / substeps);
    transition_.setIdentity();
    for (int i = 0; i < substeps; ++i)  // q_U at the sub-step's middle (ThrottleDeparture)
      detail::navigation_substep(settings_, input_speed_, input_yaw_,
                                 throttle_.noise(settings_, time_ + (i + 0.5) * (dt / substeps)),
                                 yaw_noise_, h, x_, P_, transition_);
    if (!settings_.compass_bias) bias_sensitivity_ = transition_ * bias_sensitivity_;
    detail::symmetrise(P_);
    x_predicted_ = x_;
    P_predicted_ = P_;
    change_.rank = 0;
    time_ = t;
    recover_if_diverged(status);
    if (!x_.allFinite()) status.set(kNonFiniteState);
    if (!(P_.diagonal().array() > Scalar(0)).all()) status.set(kCovarianceNotPositiveDefinite);
    return status;
  }

  /// GPS fix in the local plane [m] with the per-axis variances of its white part [m²]; with
  /// gps_bias and with_gps_bias (false: an RTK fix, white) the fix is position + b_gps.
  Status fuse_gps(const Scalar& north, const Scalar& east, const Scalar& variance_north,
                  const Scalar& variance_east, bool with_gps_bias = true) noexcept {
    using std::isfinite;
    Status status;
    if (!precheck(kSensorGps, isfinite(north) && isfinite(east),
                  detail::finite_positive(variance_north) && detail::finite_positive(variance_east),
                  status))
      return status;
    Eigen::Matrix<Scalar, 2, kStates> H;
    Vector2 predicted;
    gps_model(H, predicted, with_gps_bias);
    const Vector2 innovation(north - predicted(0), east - predicted(1));
    const Matrix2 R = Vector2(variance_north, variance_east).asDiagonal();
    return update<2>(kSensorGps, innovation, H, R, kGpsRejected, kGpsReset);
  }

  /// The fix predicted now (position, + b_gps with gps_bias) and its covariance H P Hᵀ without
  /// the fix's own noise: what a fix withheld from the filter is scored against (tune).
  void predicted_fix(Vector2& mean, Matrix2& covariance, bool with_gps_bias = true) const noexcept {
    Eigen::Matrix<Scalar, 2, kStates> H;
    gps_model(H, mean, with_gps_bias);
    covariance.noalias() = H * P_ * H.transpose();
  }

  /// Compass heading [rad, clockwise from north] (plus the bias state when present).
  Status fuse_heading(const Scalar& heading, const Scalar& variance) noexcept {
    using std::isfinite;
    Status status;
    if (!precheck(kSensorHeading, isfinite(heading), detail::finite_positive(variance), status))
      return status;
    if (compass_stuck_.frozen(heading, time_, settings_.compass_stuck_seconds)) {
      ++sensors_[kSensorHeading].counts.rejected;
      status.set(kHeadingRejected);
      return status;
    }
    Eigen::Matrix<Scalar, 1, kStates> H = Eigen::Matrix<Scalar, 1, kStates>::Zero();
    H(0, kNavHeading) = Scalar(1);
    Scalar predicted = x_(kNavHeading);
    if (settings_.compass_bias) {
      H(0, kNavCompassBias) = Scalar(1);
      predicted += x_(kNavCompassBias);
    }
    status = update_scalar(kSensorHeading, wrap_pi(heading - predicted), H, variance,
                           kHeadingRejected, kHeadingReset);
    if (!commanded_)  // a gated reading's NIS counts too
      yaw_noise_ = compass_nis_.scheduled_noise(settings_, sensors_[kSensorHeading].nis, time_);
    return status;
  }

  /// Doppler speed over ground [m/s]: |U (cos ψ, sin ψ) + c|; not fused below min_sog_speed.
  Status fuse_speed_over_ground(const Scalar& sog, const Scalar& variance) noexcept {
    using std::isfinite;
    Status status;
    const detail::GroundVelocity<Scalar> g = ground_velocity_model();
    const Scalar speed = g.v.norm();
    if (!precheck(kSensorSog, isfinite(sog) && velocity_significant(settings_.min_sog_speed),
                  detail::finite_positive(variance), status))
      return status;
    Eigen::Matrix<Scalar, 1, kStates> H;
    detail::sog_jacobian(g, speed, H);
    return update_scalar(kSensorSog, sog - speed, H, variance, kSogRejected, kSogReset);
  }

  /// Course over ground [rad, clockwise from north]: atan2 of the ground velocity; not fused
  /// below min_course_speed (course is undefined at rest and noisy when slow).
  Status fuse_course_over_ground(const Scalar& cog, const Scalar& variance) noexcept {
    using std::atan2;
    using std::isfinite;
    Status status;
    const detail::GroundVelocity<Scalar> g = ground_velocity_model();
    const Scalar speed2 = g.v.squaredNorm();
    if (!precheck(kSensorCog, isfinite(cog) && velocity_significant(settings_.min_course_speed),
                  detail::finite_positive(variance), status))
      return status;
    Eigen::Matrix<Scalar, 1, kStates> H;
    detail::cog_jacobian(g, speed2, H);
    return update_scalar(kSensorCog, wrap_pi(cog - atan2(g.v(1), g.v(0))), H, variance,
                         kCogRejected, kCogReset);
  }

  /// The ground velocity [m/s, north and east] of one epoch's SOG and COG, SOG (cos COG,
  /// sin COG), with each axis's variance: a Doppler receiver's velocity error is about the same
  /// per axis at any speed, so unlike COG alone it informs at a drift too, and the heading only
  /// through U (its weight goes to 0 with U), and crab_variance σ_β² [rad²] adds σ_β² U² across
  /// it. Fused at any speed; a persistent disagreement resets U and the current, not ψ.
  Status fuse_ground_velocity(const Scalar& north, const Scalar& east, const Scalar& variance,
                              const Scalar& crab_variance = Scalar(0)) noexcept {
    using std::isfinite;
    Status status;
    if (!precheck(kSensorVelocity, isfinite(north) && isfinite(east),
                  detail::finite_positive(variance), status))
      return status;
    const detail::GroundVelocity<Scalar> g = ground_velocity_model();
    Eigen::Matrix<Scalar, 2, kStates> H;
    detail::velocity_jacobian(g, H);
    const Vector2 innovation(north - g.v(0), east - g.v(1));
    const Matrix2 R = detail::velocity_noise(variance, crab_variance, g.heading);
    return update<2>(kSensorVelocity, innovation, H, R, kVelocityRejected, kVelocityReset);
  }

  /// The forward pass's record at the current time: take one after the updates at each time
  /// the filter advanced to, before the next predict_to (rts_smoother.hpp).
  Record record() const noexcept { return record_view().copy(); }

  /// record()'s fields in place, without its copy (rts_smoother.hpp).
  RecordView record_view() const noexcept {
    return {time_,
            x_predicted_,
            P_predicted_,
            x_,
            P_,
            transition_,
            change_.factor,
            change_.direction,
            change_.innovation.data(),
            change_.update_start.data(),
            change_.rank};
  }

  double time() const noexcept { return time_; }
  const Vector& state() const noexcept { return x_; }
  const Matrix& covariance() const noexcept { return P_; }
  /// The prediction to the current time, before its updates, and the transition Jacobian.
  const Vector& predicted_state() const noexcept { return x_predicted_; }
  const Matrix& predicted_covariance() const noexcept { return P_predicted_; }
  const Matrix& transition() const noexcept { return transition_; }
  /// U (cos ψ, sin ψ) + c [m/s], north and east.
  Vector2 ground_velocity() const noexcept { return ground_velocity_model().v; }
  /// The last innovation of a sensor (the second entry is 0 except for GPS), its covariance
  /// S = H P Hᵀ + R, and its NIS νᵀ S⁻¹ ν (also for a rejected measurement).
  const Vector2& innovation(NavigationSensor sensor) const noexcept {
    return sensors_[sensor].innovation;
  }
  const Matrix2& innovation_covariance(NavigationSensor sensor) const noexcept {
    return sensors_[sensor].innovation_covariance;
  }
  Scalar nis(NavigationSensor sensor) const noexcept { return sensors_[sensor].nis; }
  const NavigationSensorCounts& counts(NavigationSensor sensor) const noexcept {
    return sensors_[sensor].counts;
  }
  const Settings& settings() const noexcept { return settings_; }
  /// q_r [rad²/s³] over the next prediction (YawNoiseSchedule: by the command or the compass).
  Scalar yaw_noise() const noexcept { return yaw_noise_; }
  /// Without the compass-bias state, J = ∂x̂/∂bψ of a constant bias not estimated: the error's
  /// covariance is P + σ_b² J Jᵀ (docs/navigation.md, "The heading's interval"). 0 with it.
  const Vector& compass_bias_sensitivity() const noexcept { return bias_sensitivity_; }
  /// How many times the yaw rate went beyond settings().max_yaw_rate (kNavigationDiverged).
  long long divergences() const noexcept { return divergences_; }

 private:
  /// The GPS fix's measurement model: its Jacobian and the predicted fix.
  void gps_model(Eigen::Matrix<Scalar, 2, kStates>& H, Vector2& predicted,
                 bool bias) const noexcept {
    detail::gps_measurement_model(x_, settings_.gps_bias && bias, H, predicted);
  }
  struct Unchecked {};
  static const Settings& checked(const Settings& s) {
    detail::throw_if_invalid(validate(s));
    return s;
  }
  NavigationFilter(const Settings& s, Unchecked) : settings_(s) { reset(); }

  detail::GroundVelocity<Scalar> ground_velocity_model() const noexcept {
    using std::cos;
    using std::sin;
    return detail::ground_velocity(x_, cos(x_(kNavHeading)), sin(x_(kNavHeading)));
  }

  /// SOG and COG are linearised about the predicted ground velocity: fused only when its speed
  /// is at least `minimum` and `velocity_significance` standard deviations of the predicted
  /// velocity (√trace G P Gᵀ), so that it cannot point the wrong way (a linearisation about
  /// −U would push U further from the truth).
  bool velocity_significant(const Scalar& minimum) const noexcept {
    const detail::GroundVelocity<Scalar> g = ground_velocity_model();
    const Scalar speed2 = g.v.squaredNorm(), k = settings_.velocity_significance;
    return !(speed2 < minimum * minimum) &&
           !(speed2 < k * k * detail::ground_velocity_variance(P_, g));
  }

  /// A missing (or too slow) sample is skipped with kNoMeasurement; a bad variance reported.
  bool precheck(NavigationSensor sensor, bool usable, bool variance_ok, Status& status) noexcept {
    if (!usable) {
      status.set(kNoMeasurement);
      ++sensors_[sensor].counts.skipped;
      return false;
    }
    if (!variance_ok) {
      status.set(kInvalidMeasurementVariance);
      return false;
    }
    return true;
  }

  Status update_scalar(NavigationSensor sensor, const Scalar& innovation,
                       const Eigen::Matrix<Scalar, 1, kStates>& H, const Scalar& variance,
                       StatusBit rejected, StatusBit reset) noexcept {
    return update<1>(sensor, Eigen::Matrix<Scalar, 1, 1>(innovation), H,
                     Eigen::Matrix<Scalar, 1, 1>(variance), rejected, reset);
  }

  const MeasurementGate<Scalar>& gate(NavigationSensor sensor) const noexcept {
    return detail::navigation_gate(settings_, sensor);
  }

  template <int M>
  Status update(NavigationSensor sensor, const Eigen::Matrix<Scalar, M, 1>& innovation,
                const Eigen::Matrix<Scalar, M, kStates>& H, const Eigen::Matrix<Scalar, M, M>& R,
                StatusBit rejected_bit, StatusBit reset_bit) noexcept {
    using MatrixM = Eigen::Matrix<Scalar, M, M>;
    Status status;
    detail::NavigationSensorState<Scalar>& state = sensors_[sensor];
    Eigen::Matrix<Scalar, kStates, M> PHt = P_.lazyProduct(H.transpose());
    MatrixM S = H * PHt + R;
    state.innovation.setZero();
    state.innovation.template head<M>() = innovation;
    state.innovation_covariance.setZero();
    state.innovation_covariance.template topLeftCorner<M, M>() = S;
    detail::FixedLdlt<Scalar, M> factor = detail::fixed_ldlt<Scalar, M>(S);
    if (!factor.positive_definite) {
      status.set(kCovarianceNotPositiveDefinite);
      return status;
    }
    state.nis = detail::ldlt_quadratic_form(factor, innovation);
    bool reinitialised = false;
    if (!state.initialised && (sensor == kSensorGps || sensor == kSensorHeading)) {
      // x0 is a guess: the first fix (heading) re-initialises position (heading) ungated.
      reinitialised = true;
    } else if (!(state.nis <= gate(sensor).threshold)) {
      if (state.rejection_run == 0) state.run_start = time_;
      ++state.rejection_run;
      const MeasurementGate<Scalar>& g = gate(sensor);
      if (g.reset_rejections == 0 || state.rejection_run < g.reset_rejections ||
          time_ - state.run_start < static_cast<double>(g.reset_seconds)) {
        ++state.counts.rejected;
        status.set(rejected_bit);
        return status;
      }
      status.set(reset_bit);
      ++state.counts.resets;
      reinitialised = true;
    }
    if (reinitialised) {
      reinitialise(detail::navigation_reset_mask(sensor, settings_.gps_bias));
      PHt = P_.lazyProduct(H.transpose());
      S = H * PHt + R;
      factor = detail::fixed_ldlt<Scalar, M>(S);
      if (!factor.positive_definite) {
        status.set(kCovarianceNotPositiveDefinite);
        return status;
      }
    }
    state.initialised = true;
    state.rejection_run = 0;
    ++state.counts.fused;
    const Eigen::Matrix<Scalar, kStates, M> K =
        detail::ldlt_solve_transposed<Scalar, M, kStates>(factor, PHt.transpose());
    x_.noalias() += K * innovation;
    x_(kNavHeading) = wrap_pi(x_(kNavHeading));
    if (!settings_.compass_bias)
      detail::update_bias_sensitivity(K, H, sensor == kSensorHeading, bias_sensitivity_);
    detail::joseph_update(K, PHt, S, P_);
    change_.append(K, H, innovation, factor);
    check_and_symmetrise(status);
    return status;
  }

  /// A yaw rate the vehicle cannot reach is a diverged filter: r and ψ start again (r = 0,
  /// P0, no correlation) like a reset after the prediction, and the next compass reading sets
  /// the heading ungated.
  void recover_if_diverged(Status& status) noexcept {
    using std::abs;
    if (!(settings_.max_yaw_rate > Scalar(0)) || abs(x_(kNavYawRate)) <= settings_.max_yaw_rate)
      return;
    status.set(kNavigationDiverged);
    ++divergences_;
    x_(kNavYawRate) = Scalar(0);
    reinitialise(detail::kNavDivergedStates);
    detail::restart_diverged_prediction(settings_.P0_diagonal, P_predicted_, transition_);
    sensors_[kSensorHeading].initialised = false;
  }

  void reinitialise(std::uint32_t mask) noexcept {
    detail::reinitialise_states(mask, settings_.P0_diagonal, P_);
    detail::forget_bias_sensitivity(mask, bias_sensitivity_);
    change_.rank = -1;  // not a low-rank change of the prediction any more
  }

  void check_and_symmetrise(Status& status) noexcept {
    const Scalar asymmetry = detail::symmetrise(P_);
    if (!(asymmetry <= detail::asymmetry_tolerance<Scalar>() * P_.diagonal().cwiseAbs().sum()))
      status.set(kCovarianceAsymmetric);
    if (!x_.allFinite()) status.set(kNonFiniteState);
    if (!detail::positive_definite(P_)) status.set(kCovarianceNotPositiveDefinite);
  }

  Settings settings_;
  Vector x_, x_predicted_, bias_sensitivity_;  ///< the last: compass_bias_sensitivity()
  Matrix P_, P_predicted_, transition_;
  detail::NavigationChange<Scalar, kStates> change_{};
  double time_ = 0.0;
  bool started_ = false;
  Scalar input_speed_{}, input_yaw_{};
  Scalar yaw_noise_{};  ///< q_r under the held command (set_yaw_command) or the compass's NIS
  bool commanded_ = false;
  detail::ThrottleDeparture<Scalar> throttle_{};  ///< set_speed_command's, for q_U
  detail::RunningNis<Scalar> compass_nis_{};
  std::array<detail::NavigationSensorState<Scalar>, kNavigationSensors> sensors_{};
  detail::FrozenSensorCheck<Scalar> compass_stuck_{};
  long long divergences_ = 0;
};

}  // namespace jaia_aie
