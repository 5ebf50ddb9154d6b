#pragma once
// Seeded simulated runs for the navigation tests: a truth model with the filter's own structure
// (so a consistent filter is possible), sensors at their own irregular times, and faults.
//
// Truth: U' = −a_s U + γ_s b_s u_s + w_U, r' = −a_h r + γ_h b_h u_h + w_r, current a random
// walk, position from U (cos ψ, sin ψ) + current, integrated in 0.01 s steps. Inputs change
// every second (an input event); GPS and SOG/COG at ~1 Hz on the same timestamps (so duplicated
// timestamps are routine), compass at ~10 Hz, every time jittered by up to ±0.04 s.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/random.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/navigation_settings.hpp"
#include "sim/scenario.hpp"  // GpsParameters: the simulator's GPS error

namespace jaia_aie::nav_testing {

enum EventKind { kInputEvent, kGpsEvent, kHeadingEvent, kSogEvent, kCogEvent, kVelocityEvent };

struct Event {
  double time;
  EventKind kind;
  double a = 0.0, b = 0.0;  ///< the value(s): (u_s, u_h), (N, E), ψ, SOG, COG or (vN, vE)
  double variance_a = 0.0, variance_b = 0.0;
};

struct Truth {
  double north, east, heading, speed, yaw_rate, current_north, current_east;
};

/// The fixes' error per axis: white plus a first-order Gauss–Markov part (bias_sd 0: none).
struct GpsError {
  double white_sd = 1.5, bias_sd = 0.0, bias_time_constant = 120.0;
};

/// The simulator's default GPS error (a u-blox NEO-M8, sim/scenario.hpp): the white part is
/// √2.23 m, the correlated 1.5 m with τ 120 s.
inline GpsError simulator_gps_error() {
  const sim::GpsParameters defaults;
  return {std::sqrt(defaults.noise_variance_m2), defaults.bias_std_m,
          defaults.bias_time_constant_s};
}

struct Faults {
  double gps_outage_start = -1.0, gps_outage_end = -1.0;
  double gps_jump_start = -1.0, gps_jump_end = -1.0, gps_jump_north_m = 30.0;
  double compass_stuck_start = -1.0, compass_stuck_end = -1.0;
  bool sog_cog = true;
  bool velocity_vector = false;  ///< SOG and COG as one ground-velocity event (kVelocityEvent)
  double still_until = 0.0;      ///< no thrust and no turn before this time
  /// Not faults: a real boat's crab (a constant sway through the water, m/s to starboard, while
  /// under way) and a constant compass bias [rad].
  double sway_mps = 0.0, compass_bias_rad = 0.0;
  GpsError gps;  ///< not a fault: the sensor's error model
};

struct Scenario {
  std::vector<Event> events;  ///< sorted by time (stable: equal times keep their order)
  std::vector<Truth> truth;   ///< the truth at each event
};

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
constexpr double kCompassSigma = kRadiansPerDegree, kSogSigma = 0.05;

/// `q_speed`, `q_yaw`, `q_current`: the truth's process-noise intensities.
inline Scenario simulate(std::uint64_t seed, double duration_s, const Faults& faults,
                         double q_speed, double q_yaw, double q_current) {
  RandomStream timing(seed, 1), noise(seed, 2), process(seed, 3), manoeuvre(seed, 4),
      correlated(seed, 5);
  GaussMarkov bias_north(faults.gps.bias_sd, faults.gps.bias_time_constant),
      bias_east(faults.gps.bias_sd, faults.gps.bias_time_constant);
  const bool gps_bias = faults.gps.bias_sd > 0.0;
  if (gps_bias) {
    bias_north.start(correlated);
    bias_east.start(correlated);
  }
  double last_fix_time = 0.0;
  const NavigationSettings<double> model = default_navigation_settings<double>(InputSource::kAie);
  Scenario out;
  auto jitter = [&] { return timing.uniform(-0.04, 0.04); };
  for (int k = 0; k < duration_s; ++k) {
    out.events.push_back({k + 0.5, kInputEvent});
    const double fix_time = k + 1.0 + jitter();
    out.events.push_back({fix_time, kGpsEvent});
    if (faults.sog_cog && faults.velocity_vector) {
      out.events.push_back({fix_time, kVelocityEvent});
    } else if (faults.sog_cog) {
      out.events.push_back({fix_time, kSogEvent});
      out.events.push_back({fix_time, kCogEvent});
    }
    for (int j = 0; j < 10; ++j)
      out.events.push_back({k + 0.1 * j + 0.05 + jitter(), kHeadingEvent});
  }
  std::stable_sort(out.events.begin(), out.events.end(),
                   [](const Event& l, const Event& r) { return l.time < r.time; });
  // Near south, so the heading crosses ±π at once; the steady turn later crosses north (0).
  Truth x{0.0, 0.0, kPi<double> - 0.05, 0.0, 0.0, 0.2, -0.1};
  double u_speed = 0.0, u_yaw = 0.0, t = 0.0, stuck_heading = 0.0;
  for (Event& e : out.events) {
    const double sway = e.time < faults.still_until ? 0.0 : faults.sway_mps;
    while (t < e.time) {
      const double h = std::min(0.01, e.time - t);
      const double mid = x.heading + 0.5 * h * x.yaw_rate;
      x.north += h * (x.speed * std::cos(mid) - sway * std::sin(mid) + x.current_north);
      x.east += h * (x.speed * std::sin(mid) + sway * std::cos(mid) + x.current_east);
      x.heading = wrap_pi(x.heading + h * x.yaw_rate);
      const double as = model.speed.a, ah = model.yaw.a;
      x.speed += h * (-as * x.speed + model.speed.gain * model.speed.b * u_speed) +
                 std::sqrt(q_speed * h) * process.normal();
      x.yaw_rate += h * (-ah * x.yaw_rate + model.yaw.gain * model.yaw.b * u_yaw) +
                    std::sqrt(q_yaw * h) * process.normal();
      x.current_north += std::sqrt(q_current * h) * process.normal();
      x.current_east += std::sqrt(q_current * h) * process.normal();
      t += h;
    }
    const double vn = x.speed * std::cos(x.heading) - sway * std::sin(x.heading) + x.current_north;
    const double ve = x.speed * std::sin(x.heading) + sway * std::cos(x.heading) + x.current_east;
    switch (e.kind) {
      case kInputEvent: {
        const bool still = e.time < faults.still_until;
        // ~1.5 m/s and a turn rate of 0.05 ± 0.04 rad/s: a full circle every ~2 min.
        u_speed = still ? 0.0 : 0.70 + 0.1 * manoeuvre.normal();
        u_yaw = still ? 0.0 : 0.45 + 0.35 * std::sin(e.time / 40.0) + 0.1 * manoeuvre.normal();
        e.a = u_speed;
        e.b = u_yaw;
        break;
      }
      case kGpsEvent: {
        if (gps_bias) {  // stepped exactly between fixes, as the simulator does
          bias_north.step(correlated, e.time - last_fix_time);
          bias_east.step(correlated, e.time - last_fix_time);
          last_fix_time = e.time;
        }
        const double sd = faults.gps.white_sd;
        const bool out_of_service =
            e.time >= faults.gps_outage_start && e.time < faults.gps_outage_end;
        const bool jumped = e.time >= faults.gps_jump_start && e.time < faults.gps_jump_end;
        e.a = out_of_service ? kMissing
                             : x.north + sd * noise.normal() + bias_north.value() +
                                   (jumped ? faults.gps_jump_north_m : 0.0);
        e.b = out_of_service ? kMissing : x.east + sd * noise.normal() + bias_east.value();
        e.variance_a = e.variance_b = sd * sd;
        break;
      }
      case kHeadingEvent: {
        const bool stuck =
            e.time >= faults.compass_stuck_start && e.time < faults.compass_stuck_end;
        if (!stuck)
          stuck_heading =
              wrap_pi(x.heading + faults.compass_bias_rad + kCompassSigma * noise.normal());
        e.a = stuck_heading;
        e.variance_a = kCompassSigma * kCompassSigma;
        break;
      }
      case kSogEvent: {
        const bool out_of_service =
            e.time >= faults.gps_outage_start && e.time < faults.gps_outage_end;
        const double vn_m = vn + kSogSigma * noise.normal(), ve_m = ve + kSogSigma * noise.normal();
        e.a = out_of_service ? kMissing : std::hypot(vn_m, ve_m);
        e.variance_a = kSogSigma * kSogSigma;
        break;
      }
      case kCogEvent: {
        const bool out_of_service =
            e.time >= faults.gps_outage_start && e.time < faults.gps_outage_end;
        const double vn_m = vn + kSogSigma * noise.normal(), ve_m = ve + kSogSigma * noise.normal();
        const double speed = std::max(std::hypot(vn, ve), 0.05);
        e.a = out_of_service ? kMissing : std::atan2(ve_m, vn_m);
        e.variance_a = (kSogSigma / speed) * (kSogSigma / speed);
        break;
      }
      case kVelocityEvent: {
        const bool out_of_service =
            e.time >= faults.gps_outage_start && e.time < faults.gps_outage_end;
        e.a = out_of_service ? kMissing : vn + kSogSigma * noise.normal();
        e.b = out_of_service ? kMissing : ve + kSogSigma * noise.normal();
        e.variance_a = kSogSigma * kSogSigma;
        break;
      }
    }
    out.truth.push_back(x);
  }
  return out;
}

/// Feeds one event to a filter (the header filter or the dense reference share these names).
template <class Filter>
void feed(Filter& f, const Event& e) {
  switch (e.kind) {
    case kInputEvent:
      f.set_inputs(e.a, e.b);
      break;
    case kGpsEvent:
      f.fuse_gps(e.a, e.b, e.variance_a, e.variance_b);
      break;
    case kHeadingEvent:
      f.fuse_heading(e.a, e.variance_a);
      break;
    case kSogEvent:
      f.fuse_speed_over_ground(e.a, e.variance_a);
      break;
    case kCogEvent:
      f.fuse_course_over_ground(e.a, e.variance_a);
      break;
    case kVelocityEvent:
      f.fuse_ground_velocity(e.a, e.b, e.variance_a);
      break;
  }
}

/// True when the next event is at a later time (or there is none): take a record now.
inline bool last_at_its_time(const Scenario& s, std::size_t i) {
  return i + 1 == s.events.size() || s.events[i + 1].time > s.events[i].time;
}

}  // namespace jaia_aie::nav_testing

namespace jaia_aie::nav_testing {

/// A forward pass with one record per distinct time and its RTS smoothing, beside the truth.
struct Run {
  static constexpr int kStates = NavigationFilter<double>::kStates;
  std::vector<NavigationFilter<double>::Record> records;
  std::vector<SmoothedEstimate<double, kStates>> smoothed;
  std::vector<std::size_t> event;  ///< the last event of each record's time
  std::uint32_t forward_bits = 0, smoother_bits = 0;
  std::array<NavigationSensorCounts, kNavigationSensors> counts;
};

inline Run run_filter(const Scenario& s, const NavigationSettings<double>& settings) {
  NavigationFilter<double> filter(settings);
  Run run;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const Event& e = s.events[i];
    run.forward_bits |= filter.predict_to(e.time).bits;
    switch (e.kind) {
      case kInputEvent:
        run.forward_bits |= filter.set_inputs(e.a, e.b).bits;
        break;
      case kGpsEvent:
        run.forward_bits |= filter.fuse_gps(e.a, e.b, e.variance_a, e.variance_b).bits;
        break;
      case kHeadingEvent:
        run.forward_bits |= filter.fuse_heading(e.a, e.variance_a).bits;
        break;
      case kSogEvent:
        run.forward_bits |= filter.fuse_speed_over_ground(e.a, e.variance_a).bits;
        break;
      case kCogEvent:
        run.forward_bits |= filter.fuse_course_over_ground(e.a, e.variance_a).bits;
        break;
      case kVelocityEvent:
        run.forward_bits |= filter.fuse_ground_velocity(e.a, e.b, e.variance_a).bits;
        break;
    }
    if (last_at_its_time(s, i)) {
      run.records.push_back(filter.record());
      run.event.push_back(i);
    }
  }
  run.smoothed.resize(run.records.size());
  run.smoother_bits = rts_smooth(run.records.data(), run.records.size(), run.smoothed.data()).bits;
  for (int k = 0; k < kNavigationSensors; ++k)
    run.counts[k] = filter.counts(static_cast<NavigationSensor>(k));
  return run;
}

/// Squared Mahalanobis distance of the position error under a covariance's position block.
template <class Derived>
double position_distance2(const Truth& truth, const Eigen::MatrixBase<Derived>& state,
                          const Eigen::Matrix2d& covariance) {
  const Eigen::Vector2d error(state(kNavNorth) - truth.north, state(kNavEast) - truth.east);
  return error.dot(covariance.ldlt().solve(error));
}

}  // namespace jaia_aie::nav_testing
