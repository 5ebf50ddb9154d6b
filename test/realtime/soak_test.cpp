// 10⁷ steps of the paper's surge and heading estimators on a long synthetic run: no non-finite
// value and no fault, and over the last 10⁴ steps the double filter still agrees with the same
// filter run in long double (64-bit mantissa) on the same measurements. The covariance grows
// without bound along the unobservable shift of p and p_prev (docs/algorithm.md §1); a filter
// that computed C P Cᵀ from those growing entries would have lost ~7 digits by now.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/presets.hpp"

namespace {

using namespace jaia_aie;

constexpr long long kSoakSteps = 10'000'000;
constexpr long long kCompared = 10'000;

/// splitmix64: a counter-based generator, so both runs see the same noise without storing it.
double uniform(std::uint64_t k) {
  std::uint64_t z = k + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

/// A vehicle whose speed (or turn rate) varies slowly, noisy measurements, 1 % missing.
double measurement(long long k, double mean, double noise) {
  if (uniform(3 * static_cast<std::uint64_t>(k) + 2) < 0.01)
    return std::numeric_limits<double>::quiet_NaN();
  const double t = static_cast<double>(k);
  // Sum of two uniforms minus one: zero mean, a triangular noise with variance 1/6.
  const double u = uniform(3 * static_cast<std::uint64_t>(k)) +
                   uniform(3 * static_cast<std::uint64_t>(k) + 1) - 1.0;
  return mean * (1.0 + 0.4 * std::sin(2.0 * kPi<double> * t / 3000.0)) + noise * std::sqrt(6.0) * u;
}

template <int Ne, int Nf>
void soak(ChannelPreset<double> (*preset_double)(), ChannelPreset<long double> (*preset_long)(),
          double mean, double noise) {
  const ChannelPreset<double> c = preset_double();
  const ChannelPreset<long double> cl = preset_long();
  AdaptiveInputEstimator<double, Ne, Nf> fast(c.model(), c.noise, c.aie);
  AdaptiveInputEstimator<long double, Ne, Nf> reference(cl.model(), cl.noise, cl.aie);

  std::uint32_t faults = 0;
  long long non_finite = 0;
  double worst_output = 0.0, worst_input = 0.0, output_scale = 0.0, input_scale = 0.0;
  for (long long k = 0; k < kSoakSteps; ++k) {
    const double y = measurement(k, mean, noise);
    const Status s = fast.step(y);
    faults |= s.bits & ~static_cast<std::uint32_t>(kNoMeasurement);
    if (!std::isfinite(fast.output()) || !std::isfinite(fast.input())) ++non_finite;
    reference.step(static_cast<long double>(y));
    if (k >= kSoakSteps - kCompared) {
      worst_output =
          std::max(worst_output, std::abs(fast.output() - static_cast<double>(reference.output())));
      worst_input =
          std::max(worst_input, std::abs(fast.input() - static_cast<double>(reference.input())));
      output_scale = std::max(output_scale, std::abs(fast.output()));
      input_scale = std::max(input_scale, std::abs(fast.input()));
    }
  }
  EXPECT_EQ(non_finite, 0);
  EXPECT_EQ(faults, 0u);
  // Double round-off is ~1e-16 per operation and the closed loop forgets, so errors do not
  // accumulate: measured ~1e-12 of the signal's size after 10⁷ steps. 1e-10 leaves a 100-fold
  // margin for other compilers while still catching a loss of digits like the ~1e-9 that the
  // cancellation of §1 costs after 10⁷ steps (P11, P33 ~ 10⁷ V1).
  EXPECT_LE(worst_output, 1e-10 * output_scale) << "output scale " << output_scale;
  EXPECT_LE(worst_input, 1e-10 * input_scale) << "input scale " << input_scale;
  std::printf("worst |Δŷ| = %.3e (scale %.3e), worst |Δû| = %.3e (scale %.3e)\n", worst_output,
              output_scale, worst_input, input_scale);
}

TEST(Soak, SurgePaperTenMillionSteps) {
  soak<4, 8>(surge_preset<double>, surge_preset<long double>, 1.0, 1.5);
}

TEST(Soak, HeadingPaperTenMillionSteps) {
  soak<3, 4>(heading_preset<double>, heading_preset<long double>, 0.02, 0.025);
}

// The navigation filter over a tenth as many events (10⁶ by default: 28 h at 10 Hz) of a
// vehicle circling at 1.5 m/s (radius 75 m): a fix, SOG and COG every second, the compass
// otherwise, triangular noise, 1 % of the samples missing. No non-finite value, no fault but
// the gate's occasional rejection, a bounded covariance, and over the last 10⁴ events the
// double filter agrees with the long double one: the EKF forgets, so round-off cannot pile up.
template <class Scalar>
struct NavigationSoak {
  NavigationFilter<Scalar> filter{default_navigation_settings<Scalar>(InputSource::kAie)};
  std::uint32_t faults = 0;

  void event(long long k) {
    const double t = 0.1 * static_cast<double>(k);
    const double psi = wrap_pi(0.02 * t);
    faults |= filter.predict_to(t).bits;
    auto noise = [k](std::uint64_t channel, double sigma) {
      const auto base = 7 * static_cast<std::uint64_t>(k) + 2 * channel;
      return sigma * std::sqrt(6.0) * (uniform(base) + uniform(base + 1) - 1.0);
    };
    const bool missing = uniform(7 * static_cast<std::uint64_t>(k) + 6) < 0.01;
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    if (k % 10 == 0) {
      // Steady state of the channel models: u = x a / (γ b), for U = 1.5 m/s, r = 0.02 rad/s.
      const NavigationSettings<Scalar>& s = filter.settings();
      faults |= filter
                    .set_inputs(Scalar(1.5) * s.speed.a / (s.speed.gain * s.speed.b),
                                Scalar(0.02) * s.yaw.a / (s.yaw.gain * s.yaw.b))
                    .bits;
      const Scalar north = Scalar(75.0 * std::sin(psi) + noise(0, 1.5));
      const Scalar east = Scalar(-75.0 * std::cos(psi) + noise(1, 1.5));
      faults |= filter.fuse_gps(missing ? nan : north, east, Scalar(2.25), Scalar(2.25)).bits;
      faults |= filter.fuse_speed_over_ground(Scalar(1.5 + noise(2, 0.05)), Scalar(0.0025)).bits;
      faults |= filter.fuse_course_over_ground(Scalar(psi + noise(2, 0.03)), Scalar(9e-4)).bits;
    } else {
      const Scalar heading = Scalar(wrap_pi(psi + noise(0, 0.0175)));
      faults |= filter.fuse_heading(missing ? nan : heading, Scalar(3e-4)).bits;
    }
  }
};

TEST(Soak, NavigationFilterTenthAsManyEvents) {
  const long long events = kSoakSteps / 10;
  NavigationSoak<double> fast;
  NavigationSoak<long double> reference;
  const std::uint32_t allowed =
      kNoMeasurement | kGpsRejected | kHeadingRejected | kSogRejected | kCogRejected;
  long long non_finite = 0;
  double worst_position = 0.0, worst_heading = 0.0, worst_sd = 0.0;
  for (long long k = 0; k < events; ++k) {
    fast.event(k);
    reference.event(k);
    if (!fast.filter.state().allFinite()) ++non_finite;
    if (k >= events - kCompared) {
      const auto& x = fast.filter.state();
      const auto& xl = reference.filter.state();
      worst_position =
          std::max({worst_position, std::abs(x(kNavNorth) - static_cast<double>(xl(kNavNorth))),
                    std::abs(x(kNavEast) - static_cast<double>(xl(kNavEast)))});
      worst_heading = std::max(
          worst_heading, std::abs(wrap_pi(x(kNavHeading) - static_cast<double>(xl(kNavHeading)))));
      worst_sd = std::max(worst_sd, std::sqrt(fast.filter.covariance()(kNavNorth, kNavNorth)));
    }
  }
  EXPECT_EQ(non_finite, 0);
  EXPECT_EQ(fast.faults & ~allowed, 0u) << fast.faults;
  // A fix every second with σ = 1.5 m keeps the position's σ well under a metre.
  EXPECT_LT(worst_sd, 1.0);
  // Round-off of ~1e-16 per operation, forgotten at the rate the fixes correct (seconds):
  // ~1e-13 m measured on a 75 m circle; 1e-9 m leaves a wide margin for other compilers.
  EXPECT_LE(worst_position, 1e-9);
  EXPECT_LE(worst_heading, 1e-11);
  std::printf("navigation: worst |Δposition| = %.3e m, |Δheading| = %.3e rad, sd %.3f m\n",
              worst_position, worst_heading, worst_sd);
}

}  // namespace
