// A firmware-style consumer of the installed header library: both channels' estimators.
#include <jaia_aie/adaptive_input_estimator.hpp>
#include <jaia_aie/presets.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto surge = jaia_aie::surge_preset<double>();
  const auto heading = jaia_aie::heading_preset<double>();
  jaia_aie::SurgePaperAie surge_aie(surge.model(), surge.noise, surge.aie);
  jaia_aie::HeadingPaperAie heading_aie(heading.model(), heading.noise, heading.aie);
  bool ok = true;
  for (int k = 0; k < 1000; ++k) {
    ok = ok && surge_aie.step(1.0 + 0.1 * std::sin(0.1 * k)).ok();
    ok = ok && heading_aie.step(0.01 * std::cos(0.05 * k)).ok();
  }
  ok = ok && std::isfinite(surge_aie.output()) && std::isfinite(heading_aie.input());
  std::printf(ok ? "consumer ok\n" : "consumer FAILED\n");
  return ok ? 0 : 1;
}
