// Built with -fno-exceptions -fno-rtti (a compile error here is a test failure): the filters are
// made through create(), bad settings come back as a Validation naming the setting, and the
// steps run. No GoogleTest: it needs exceptions enabled in its own headers' users.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/presets.hpp"

#if defined(__cpp_exceptions)
#error "this test must be compiled with -fno-exceptions"
#endif

#include "firmware_check.hpp"

void firmware_path_checks();  // firmware_path_test.cpp

using firmware_test::check;
using firmware_test::failures;

namespace {

/// True when `v` is invalid and its text starts with `prefix`.
bool rejects(const jaia_aie::Validation& v, const char* prefix) {
  return !v.ok() && std::strncmp(v.error, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

int main() {
  using namespace jaia_aie;
  const ChannelPreset<double> surge = surge_preset<double>();

  Validation why;
  const auto model = IncrementModel<double>::create(surge.a, surge.b, surge.gain, 0.546, &why);
  check(model.has_value() && why.ok(), "a valid model is created");
  check(!IncrementModel<double>::create(-1.0, 1.0, 1.0, 0.546, &why), "a < 0 is refused");
  check(rejects(why, "model: 'a'"), "the refusal names 'a'");
  check(!IncrementModel<double>::create(0.5, 1.0, 1.0, std::numeric_limits<double>::quiet_NaN()),
        "a NaN step is refused");
  if (!model) return 1;

  auto kf = KalmanFilter<double>::create(*model, surge.noise, &why);
  auto aie = SurgePaperAie::create(*model, surge.noise, surge.aie, &why);
  auto runtime_aie = RuntimeAie::create(*model, surge.noise, surge.aie, &why);
  auto augkf = AugmentedKalmanFilter<double>::create(*model, surge.noise, surge.augkf, &why);
  check(kf && aie && runtime_aie && augkf, "every filter is created from the surge preset");

  NoiseSettings<double> bad_noise = surge.noise;
  bad_noise.V2 = -1.0;
  check(!KalmanFilter<double>::create(*model, bad_noise, &why), "V2 < 0 is refused");
  check(rejects(why, "noise: 'V2'"), "the refusal names V2");
  AieSettings<double> bad_aie = surge.aie;
  bad_aie.lambda = 1.5;
  check(!RuntimeAie::create(*model, surge.noise, bad_aie, &why), "lambda > 1 is refused");
  check(rejects(why, "aie: 'lambda'"), "the refusal names lambda");
  check(!HeadingPaperAie::create(*model, surge.noise, surge.aie, &why),
        "orders other than the compiled ones are refused");
  check(rejects(why, "aie: 'ne' and 'nf'"), "the refusal names the orders");
  AugmentedKfSettings<double> bad_augkf = surge.augkf;
  bad_augkf.q_u = std::numeric_limits<double>::quiet_NaN();
  check(!AugmentedKalmanFilter<double>::create(*model, surge.noise, bad_augkf, &why),
        "q_u = NaN is refused");
  check(rejects(why, "augkf: 'q_u'"), "the refusal names q_u");
  if (!(kf && aie && runtime_aie && augkf)) return 1;

  // A constant speed of 1.2 m/s: increments of 1.2 T, every fourth one missing.
  for (int k = 0; k < 400; ++k) {
    const double y = k % 4 == 3 ? std::numeric_limits<double>::quiet_NaN() : 1.2 * 0.546;
    const Status s1 = kf->step(y, 1.0), s2 = aie->step(y), s3 = runtime_aie->step(y);
    const Status s4 = augkf->step(y);
    check(s1.ok() && s2.ok() && s3.ok() && s4.ok(), "no fault on a clean signal");
  }
  // Same arithmetic, but Eigen may order the fixed-size dot products differently: round-off.
  check(std::fabs(aie->output() - runtime_aie->output()) <= 1e-12 * std::fabs(aie->output()),
        "fixed and run-time orders agree");
  check(std::fabs(augkf->output() - 1.2 * 0.546) < 0.05, "the augmented KF tracks the increment");
  firmware_path_checks();
  if (failures == 0) std::printf("firmware_no_exceptions: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
