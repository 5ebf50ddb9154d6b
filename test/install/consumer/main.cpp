// A firmware-style consumer of the installed header library, built with the system's default
// compiler (GCC on Debian, while the project's own builds use clang) and its warnings as errors:
// every public header compiles for it, and the estimators and the navigation filter run.
#include <jaia_aie/adaptive_input_estimator.hpp>
#include <jaia_aie/angles.hpp>
#include <jaia_aie/augmented_kalman_filter.hpp>
#include <jaia_aie/increment_builder.hpp>
#include <jaia_aie/kalman_filter.hpp>
#include <jaia_aie/model.hpp>
#include <jaia_aie/navigation_filter.hpp>
#include <jaia_aie/navigation_settings.hpp>
#include <jaia_aie/presets.hpp>
#include <jaia_aie/rts_smoother.hpp>
#include <jaia_aie/status.hpp>
#include <jaia_aie/tangent_plane.hpp>
#include <jaia_aie/validation.hpp>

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

  // One fix a second on a straight line north at 2 m/s, through the tangent plane.
  const jaia_aie::TangentPlane plane(42.36, -71.06);
  jaia_aie::NavigationFilter<double> nav(
      jaia_aie::default_navigation_settings<double>(jaia_aie::InputSource::kNone));
  for (int k = 1; k <= 60; ++k) {
    double lat = 0.0, lon = 0.0, north = 0.0, east = 0.0;
    ok = ok && plane.reverse(2.0 * k, 0.0, lat, lon);
    plane.forward(lat, lon, north, east);
    ok = ok && nav.predict_to(k).ok();
    ok = ok && nav.fuse_gps(north, east, 1.0, 1.0).ok();
    ok = ok && nav.fuse_heading(0.01 * std::sin(0.7 * k), 1e-4).ok();  // not frozen
  }
  ok = ok && std::fabs(nav.state()(jaia_aie::kNavNorth) - 120.0) < 5.0;
  std::printf(ok ? "consumer ok\n" : "consumer FAILED\n");
  return ok ? 0 : 1;
}
