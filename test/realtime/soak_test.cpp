// 10⁷ steps of the paper's surge and heading estimators on a long synthetic run: no non-finite
// value and no fault, and over the last 10⁴ steps the double filter still agrees with the same
// filter run in long double (64-bit mantissa) on the same measurements. The covariance grows
// without bound along the unobservable shift of p and p_prev (aie-algorithm.md §1); a filter
// that computed C P Cᵀ from those growing entries would have lost ~7 digits by now.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/presets.hpp"

namespace {

using namespace jaia_aie;

#ifdef JAIA_AIE_SOAK_STEPS
constexpr long long kSteps = JAIA_AIE_SOAK_STEPS;
#else
constexpr long long kSteps = 10'000'000;
#endif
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
  return mean * (1.0 + 0.4 * std::sin(2.0 * M_PI * t / 3000.0)) + noise * std::sqrt(6.0) * u;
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
  for (long long k = 0; k < kSteps; ++k) {
    const double y = measurement(k, mean, noise);
    const Status s = fast.step(y);
    faults |= s.bits & ~static_cast<std::uint32_t>(kNoMeasurement);
    if (!std::isfinite(fast.output()) || !std::isfinite(fast.input())) ++non_finite;
    reference.step(static_cast<long double>(y));
    if (k >= kSteps - kCompared) {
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

}  // namespace
