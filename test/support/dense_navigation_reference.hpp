#pragma once
// A literal, dynamic-size transcription of the navigation EKF and its RTS smoother
// (docs/navigation.md), written from the specification with no structural shortcut: the
// transition is a full Jacobian matrix, every product is formed in full, K = P Hᵀ S⁻¹ by a
// solve, the Joseph form (I − K H) P (I − K H)ᵀ + K R Kᵀ literally. Same conventions as the
// header filter: ν = y − h(x), angle innovations wrapped to (−π, π], heading kept wrapped,
// gates and resets by the documented rules. The independent reference of the navigation tests.
// It carries only the states the settings switch on (7 to 10: the GPS bias and the compass bias
// are optional), in the header filter's order; states() lists their indices there.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "jaia_aie/angles.hpp"
#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie::reference {

class DenseNavigationFilter {
 public:
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  enum Sensor { kGps, kHeading, kSog, kCog, kVelocity };

  explicit DenseNavigationFilter(const NavigationSettings<double>& s) : s_(s) {
    for (int i = 0; i < kNavGpsBiasNorth; ++i) states_.push_back(i);
    if (s.gps_bias) {
      gps_bias_north_ = static_cast<int>(states_.size());
      states_.push_back(kNavGpsBiasNorth);
      states_.push_back(kNavGpsBiasEast);
    }
    if (s.compass_bias) {
      compass_bias_ = static_cast<int>(states_.size());
      states_.push_back(kNavCompassBias);
    }
    n_ = static_cast<int>(states_.size());
    x = Vec(n_);
    P = Mat::Zero(n_, n_);
    for (int i = 0; i < n_; ++i) {
      x(i) = s.x0(states_[static_cast<std::size_t>(i)]);
      P(i, i) = s.P0_diagonal(states_[static_cast<std::size_t>(i)]);
    }
    predicted_x = x;
    predicted_P = P;
    Phi = Mat::Identity(n_, n_);
  }

  int size() const { return n_; }
  /// The header filter's index of each state of this one.
  const std::vector<int>& states() const { return states_; }
  /// This filter's index of the GPS bias north (east is the next) and of the compass bias, or
  /// -1 when they are off.
  int gps_bias_index() const { return gps_bias_north_; }
  int compass_bias_index() const { return compass_bias_; }

  void set_inputs(double us, double uh) {
    u_speed_ = us;
    u_yaw_ = uh;
  }

  /// The rudder command of the yaw-rate noise schedule, written out from its definition
  /// (navigation_settings.hpp, YawNoiseSchedule): full noise at |c| >= full_command, the quiet
  /// noise at 0, quadratic between; before the first command, by the compass's innovations
  /// (fuse_heading) when compass_window > 0, else yaw.process_noise.
  void set_yaw_command(double c) {
    yaw_command_ = c;
    have_yaw_command_ = true;
  }

  /// Returns false for a time before the current one (nothing changes).
  bool predict_to(double t) {
    if (started_ && t < time) return false;
    if (!started_ || t == time) {
      started_ = true;
      time = t;
      return true;
    }
    const double dt = t - time;
    int steps = static_cast<int>(std::ceil(dt / s_.max_substep_s));
    if (steps < 1) steps = 1;
    if (dt / s_.max_substep_s >= s_.max_substeps) steps = s_.max_substeps;
    const double h = dt / steps;
    Phi = Mat::Identity(n_, n_);
    for (int i = 0; i < steps; ++i) {
      const Mat F = jacobian(x, h);
      const Mat Q = process_noise(x, h);
      x = propagate(x, h);
      P = F * P * F.transpose() + Q;
      Phi = F * Phi;
    }
    P = 0.5 * (P + P.transpose());
    predicted_x = x;
    predicted_P = P;
    time = t;
    // Divergence: |r| beyond max_yaw_rate restarts ψ and r (r = 0, P0, no correlation) after
    // the prediction; the next compass reading is fused ungated.
    if (s_.max_yaw_rate > 0.0 && std::abs(x(kNavYawRate)) > s_.max_yaw_rate) {
      x(kNavYawRate) = 0.0;
      restart(P, {kNavHeading, kNavYawRate});
      // For the smoother they start again in the prediction too, independent of the previous
      // estimate: the runaway is not carried back in time.
      restart(predicted_P, {kNavHeading, kNavYawRate});
      for (int i : {int{kNavHeading}, int{kNavYawRate}}) Phi.row(i).setZero();
      initialised_[kHeading] = false;
      ++divergences;
    }
    return true;
  }

  /// Each fuse returns: 0 fused, 1 rejected, 2 reset, 3 skipped (missing or too slow).
  int fuse_gps(double north, double east, double var_n, double var_e) {
    if (!std::isfinite(north) || !std::isfinite(east)) return 3;
    Mat H = Mat::Zero(2, n_);
    H(0, kNavNorth) = 1.0;
    H(1, kNavEast) = 1.0;
    Vec predicted(2);
    predicted << x(kNavNorth), x(kNavEast);
    std::vector<int> reset = {kNavNorth, kNavEast};
    if (gps_bias_north_ >= 0) {  // fix = position + b_gps + white
      H(0, gps_bias_north_) = 1.0;
      H(1, gps_bias_north_ + 1) = 1.0;
      predicted(0) += x(gps_bias_north_);
      predicted(1) += x(gps_bias_north_ + 1);
      reset.push_back(gps_bias_north_);
      reset.push_back(gps_bias_north_ + 1);
    }
    Vec nu(2);
    nu << north - predicted(0), east - predicted(1);
    Mat R = Mat::Zero(2, 2);
    R(0, 0) = var_n;
    R(1, 1) = var_e;
    return update(kGps, nu, H, R, s_.gps, reset);
  }

  int fuse_heading(double psi, double var) {
    if (!std::isfinite(psi)) return 3;
    // Frozen compass: the same value for compass_stuck_seconds or more.
    if (psi != frozen_value_) {
      frozen_value_ = psi;
      frozen_since_ = time;
    } else if (s_.compass_stuck_seconds > 0.0 && time - frozen_since_ >= s_.compass_stuck_seconds) {
      return 1;
    }
    Mat H = Mat::Zero(1, n_);
    H(0, kNavHeading) = 1.0;
    double predicted = x(kNavHeading);
    if (compass_bias_ >= 0) {
      H(0, compass_bias_) = 1.0;
      predicted += x(compass_bias_);
    }
    const int outcome = update(kHeading, scalar(wrap_pi(psi - predicted)), H, scalar_matrix(var),
                               s_.heading, {kNavHeading, kNavYawRate});
    // The compass's running mean NIS, from its definition: weight exp(−Δt / window) on the
    // mean so far, each NIS (a gated one too) capped at the gate.
    const YawNoiseSchedule<double>& schedule = s_.yaw_noise_schedule;
    if (!have_yaw_command_ && schedule.compass_window > 0.0) {
      const double keep = compass_nis_started_
                              ? std::exp(-(time - compass_nis_time_) / schedule.compass_window)
                              : 0.0;
      compass_mean_nis_ = keep * compass_mean_nis_ +
                          (1.0 - keep) * std::min(last_nis[kHeading], s_.heading.threshold);
      compass_nis_time_ = time;
      compass_nis_started_ = true;
    }
    return outcome;
  }

  int fuse_speed_over_ground(double sog, double var) {
    const double vn = ground_north(), ve = ground_east();
    const double v = std::sqrt(vn * vn + ve * ve);
    if (!std::isfinite(sog) || v < s_.min_sog_speed || !velocity_significant()) return 3;
    // ∂|v|/∂x = (vn ∂vn/∂x + ve ∂ve/∂x) / |v|.
    const Mat G = ground_velocity_jacobian();
    const Mat H = (vn * G.row(0) + ve * G.row(1)) / v;
    return update(kSog, scalar(sog - v), H, scalar_matrix(var), s_.sog, {kNavSpeed});
  }

  int fuse_course_over_ground(double cog, double var) {
    const double vn = ground_north(), ve = ground_east();
    const double v2 = vn * vn + ve * ve;
    if (!std::isfinite(cog) || std::sqrt(v2) < s_.min_course_speed || !velocity_significant())
      return 3;
    // ∂atan2(ve, vn)/∂x = (vn ∂ve/∂x − ve ∂vn/∂x) / |v|².
    const Mat G = ground_velocity_jacobian();
    const Mat H = (vn * G.row(1) - ve * G.row(0)) / v2;
    return update(kCog, scalar(wrap_pi(cog - std::atan2(ve, vn))), H, scalar_matrix(var), s_.cog,
                  {kNavHeading, kNavCurrentNorth, kNavCurrentEast});
  }

  /// The ground velocity vector, h(x) = (vN, vE), at any speed; its reset re-initialises U and
  /// the current.
  int fuse_ground_velocity(double north, double east, double var) {
    if (!std::isfinite(north) || !std::isfinite(east)) return 3;
    Vec nu(2);
    nu << north - ground_north(), east - ground_east();
    return update(kVelocity, nu, ground_velocity_jacobian(), Mat::Identity(2, 2) * var, s_.velocity,
                  {kNavSpeed, kNavCurrentNorth, kNavCurrentEast});
  }

  Vec x, predicted_x;
  Mat P, predicted_P, Phi;
  double time = 0.0;
  long long divergences = 0;
  Vec last_innovation[5];
  Mat last_S[5];
  double last_nis[5] = {0, 0, 0, 0, 0};

  // Public for the tests' finite-difference checks of the Jacobians.
  static Vec scalar(double v) { return Vec::Constant(1, v); }
  static Mat scalar_matrix(double v) { return Mat::Constant(1, 1, v); }
  double ground_north() const {
    return x(kNavSpeed) * std::cos(x(kNavHeading)) + x(kNavCurrentNorth);
  }
  double ground_east() const {
    return x(kNavSpeed) * std::sin(x(kNavHeading)) + x(kNavCurrentEast);
  }
  /// |v̂| >= k √trace(G P Gᵀ): the predicted ground velocity is significant.
  bool velocity_significant() const {
    const Mat G = ground_velocity_jacobian();
    const double v2 = ground_north() * ground_north() + ground_east() * ground_east();
    const double k = s_.velocity_significance;
    return v2 >= k * k * (G * P * G.transpose()).trace();
  }
  Mat ground_velocity_jacobian() const {
    Mat G = Mat::Zero(2, n_);
    const double U = x(kNavSpeed), psi = x(kNavHeading);
    G(0, kNavSpeed) = std::cos(psi);
    G(0, kNavHeading) = -U * std::sin(psi);
    G(0, kNavCurrentNorth) = 1.0;
    G(1, kNavSpeed) = std::sin(psi);
    G(1, kNavHeading) = U * std::cos(psi);
    G(1, kNavCurrentEast) = 1.0;
    return G;
  }

  /// For one channel x' = −a x + γ b u over h: e = exp(−a h), g = ∫₀ʰ e^{−a s} ds,
  /// k = ∫₀ʰ g(s) ds; a = 0 or source "none": e = 1, g = h, k = h²/2 (and no input).
  struct Channel {
    double e, g, k, d;
  };
  static Channel channel(const NavigationChannel<double>& c, double u, double h) {
    if (c.source == InputSource::kNone || c.a == 0.0) {
      return {1.0, h, 0.5 * h * h, c.source == InputSource::kNone ? 0.0 : c.gain * c.b * u};
    }
    const double e = std::exp(-c.a * h);
    const double g = (1.0 - e) / c.a;
    return {e, g, (h - g) / c.a, c.gain * c.b * u};
  }

  /// The sub-step: heading integrated exactly from r, position with the mid-step heading.
  Vec propagate(const Vec& x0, double h) const {
    const Channel sp = channel(s_.speed, u_speed_, h), yw = channel(s_.yaw, u_yaw_, h);
    Vec out = x0;
    const double dpsi = yw.g * x0(kNavYawRate) + yw.k * yw.d;
    const double mid = x0(kNavHeading) + dpsi / 2.0;
    out(kNavNorth) = x0(kNavNorth) + h * (x0(kNavSpeed) * std::cos(mid) + x0(kNavCurrentNorth));
    out(kNavEast) = x0(kNavEast) + h * (x0(kNavSpeed) * std::sin(mid) + x0(kNavCurrentEast));
    out(kNavHeading) = wrap_pi(x0(kNavHeading) + dpsi);
    out(kNavSpeed) = sp.e * x0(kNavSpeed) + sp.g * sp.d;
    out(kNavYawRate) = yw.e * x0(kNavYawRate) + yw.g * yw.d;
    if (gps_bias_north_ >= 0) {
      out(gps_bias_north_) = gps_bias_decay(h) * x0(gps_bias_north_);
      out(gps_bias_north_ + 1) = gps_bias_decay(h) * x0(gps_bias_north_ + 1);
    }
    return out;
  }

  Mat jacobian(const Vec& x0, double h) const {
    const Channel sp = channel(s_.speed, u_speed_, h), yw = channel(s_.yaw, u_yaw_, h);
    const double U = x0(kNavSpeed);
    const double mid = x0(kNavHeading) + (yw.g * x0(kNavYawRate) + yw.k * yw.d) / 2.0;
    // ∂N/∂ψ and ∂E/∂ψ at the mid-step heading (which r moves by g/2 per unit).
    const double dn = -h * U * std::sin(mid);
    const double de = h * U * std::cos(mid);
    Mat F = Mat::Identity(n_, n_);
    F(kNavNorth, kNavHeading) = dn;
    F(kNavNorth, kNavYawRate) = dn * yw.g / 2.0;
    F(kNavNorth, kNavSpeed) = h * std::cos(mid);
    F(kNavNorth, kNavCurrentNorth) = h;
    F(kNavEast, kNavHeading) = de;
    F(kNavEast, kNavYawRate) = de * yw.g / 2.0;
    F(kNavEast, kNavSpeed) = h * std::sin(mid);
    F(kNavEast, kNavCurrentEast) = h;
    F(kNavHeading, kNavYawRate) = yw.g;
    F(kNavSpeed, kNavSpeed) = sp.e;
    F(kNavYawRate, kNavYawRate) = yw.e;
    if (gps_bias_north_ >= 0) {
      F(gps_bias_north_, gps_bias_north_) = gps_bias_decay(h);
      F(gps_bias_north_ + 1, gps_bias_north_ + 1) = gps_bias_decay(h);
    }
    return F;
  }

  Mat process_noise(const Vec& x0, double h) const {
    Mat Q = Mat::Zero(n_, n_);
    Q(kNavHeading, kNavHeading) = s_.heading_noise * h;
    Q(kNavSpeed, kNavSpeed) = s_.speed.process_noise * h;
    double q_yaw = s_.yaw.process_noise;
    const YawNoiseSchedule<double>& schedule = s_.yaw_noise_schedule;
    if (schedule.enabled && !have_yaw_command_ && schedule.compass_window > 0.0) {
      // From a fraction f of q_r at a mean NIS of 1 or less to q_r at compass_full_nis.
      const double w =
          std::clamp((compass_mean_nis_ - 1.0) / (schedule.compass_full_nis - 1.0), 0.0, 1.0);
      q_yaw *= schedule.compass_quiet_fraction + (1.0 - schedule.compass_quiet_fraction) * w;
    }
    if (s_.yaw_noise_schedule.enabled && have_yaw_command_) {
      const double c = std::abs(yaw_command_), full = s_.yaw_noise_schedule.full_command;
      const double fraction = c >= full ? 1.0 : (c * c) / (full * full);
      q_yaw = (1.0 - fraction) * s_.yaw_noise_schedule.quiet_noise +
              fraction * s_.yaw_noise_schedule.full_noise;
    }
    Q(kNavYawRate, kNavYawRate) = q_yaw * h;
    // Sway: white acceleration q_v across the mid-step heading, n = (−sin, cos), in the currents.
    const Channel yw = channel(s_.yaw, u_yaw_, h);
    const double mid = x0(kNavHeading) + (yw.g * x0(kNavYawRate) + yw.k * yw.d) / 2.0;
    Eigen::Vector2d n(-std::sin(mid), std::cos(mid));
    Q.block<2, 2>(kNavCurrentNorth, kNavCurrentNorth) =
        s_.current_noise * h * Eigen::Matrix2d::Identity() + s_.sway_noise * h * n * n.transpose();
    if (gps_bias_north_ >= 0) {
      // Exact discretisation of b' = −b / τ + w with stationary variance σ².
      const double e = gps_bias_decay(h);
      Q(gps_bias_north_, gps_bias_north_) = Q(gps_bias_north_ + 1, gps_bias_north_ + 1) =
          s_.gps_bias_sd * s_.gps_bias_sd * (1.0 - e * e);
    }
    if (compass_bias_ >= 0) Q(compass_bias_, compass_bias_) = s_.compass_bias_noise * h;
    return Q;
  }
  double gps_bias_decay(double h) const { return std::exp(-h / s_.gps_bias_time_constant); }

  /// The states (this filter's indices) start again: P0's variance, no correlation.
  void restart(Mat& M, const std::vector<int>& states) const {
    for (int i : states) {
      M.row(i).setZero();
      M.col(i).setZero();
      M(i, i) = s_.P0_diagonal(states_[static_cast<std::size_t>(i)]);
    }
  }

  int update(Sensor sensor, const Vec& nu, const Mat& H, const Mat& R,
             const MeasurementGate<double>& gate, std::vector<int> reset_states) {
    Mat S = H * P * H.transpose() + R;
    last_innovation[sensor] = nu;
    last_S[sensor] = S;
    last_nis[sensor] = nu.dot(S.ldlt().solve(nu));
    int outcome = 0;
    bool reinitialise = false;
    if (!initialised_[sensor] && (sensor == kGps || sensor == kHeading)) {
      reinitialise = true;
    } else if (last_nis[sensor] > gate.threshold) {
      if (run_[sensor] == 0) run_start_[sensor] = time;
      ++run_[sensor];
      const bool persistent = gate.reset_rejections > 0 && run_[sensor] >= gate.reset_rejections &&
                              time - run_start_[sensor] >= gate.reset_seconds;
      if (!persistent) return 1;
      reinitialise = true;
      outcome = 2;
    }
    if (reinitialise) {
      restart(P, reset_states);
      S = H * P * H.transpose() + R;
    }
    initialised_[sensor] = true;
    run_[sensor] = 0;
    // K = P Hᵀ S⁻¹, i.e. S Kᵀ = H P.
    const Mat K = S.ldlt().solve(H * P).transpose();
    x = x + K * nu;
    x(kNavHeading) = wrap_pi(x(kNavHeading));
    const Mat A = Mat::Identity(n_, n_) - K * H;
    P = A * P * A.transpose() + K * R * K.transpose();
    P = 0.5 * (P + P.transpose());
    return outcome;
  }

 private:
  NavigationSettings<double> s_;
  std::vector<int> states_;
  int n_ = 0, gps_bias_north_ = -1, compass_bias_ = -1;
  bool started_ = false;
  double u_speed_ = 0.0, u_yaw_ = 0.0;
  double yaw_command_ = 0.0;
  bool have_yaw_command_ = false;
  double compass_mean_nis_ = 0.0, compass_nis_time_ = 0.0;
  bool compass_nis_started_ = false;
  bool initialised_[5] = {false, false, false, false, false};
  int run_[5] = {0, 0, 0, 0, 0};
  double run_start_[5] = {0, 0, 0, 0, 0};
  double frozen_value_ = std::nan(""), frozen_since_ = 0.0;
};

/// One forward-pass record of the dense filter.
struct DenseRecord {
  double time;
  Eigen::VectorXd predicted, filtered;
  Eigen::MatrixXd predicted_P, filtered_P, Phi;
};

inline DenseRecord dense_record(const DenseNavigationFilter& f) {
  return {f.time, f.predicted_x, f.x, f.predicted_P, f.P, f.Phi};
}

/// Textbook RTS: C_k = P_k|k Φ_k+1ᵀ P_k+1|k⁻¹ (by a solve), x_k|n = x_k|k + C_k (x_k+1|n −
/// x_k+1|k) with the heading difference wrapped, P_k|n = P_k|k + C_k (P_k+1|n − P_k+1|k) C_kᵀ.
inline void dense_rts(const std::vector<DenseRecord>& records, std::vector<Eigen::VectorXd>& xs,
                      std::vector<Eigen::MatrixXd>& Ps) {
  const std::size_t n = records.size();
  xs.assign(n, Eigen::VectorXd());
  Ps.assign(n, Eigen::MatrixXd());
  xs[n - 1] = records[n - 1].filtered;
  Ps[n - 1] = records[n - 1].filtered_P;
  for (std::size_t k = n - 1; k-- > 0;) {
    const DenseRecord& now = records[k];
    const DenseRecord& next = records[k + 1];
    const Eigen::MatrixXd C =
        next.predicted_P.ldlt().solve(next.Phi * now.filtered_P).transpose();  // P_p symmetric
    Eigen::VectorXd difference = xs[k + 1] - next.predicted;
    difference(kNavHeading) = wrap_pi(difference(kNavHeading));
    xs[k] = now.filtered + C * difference;
    xs[k](kNavHeading) = wrap_pi(xs[k](kNavHeading));
    Ps[k] = now.filtered_P + C * (Ps[k + 1] - next.predicted_P) * C.transpose();
    Ps[k] = 0.5 * (Ps[k] + Ps[k].transpose());
  }
}

}  // namespace jaia_aie::reference
