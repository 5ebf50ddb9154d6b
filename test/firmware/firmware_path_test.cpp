// The firmware path without exceptions: the tangent plane, the increment builder on a known
// track (ΔS and Δθ across 0/360 against their closed forms), and docs/library.md's firmware loop
// (library_md_firmware_loop.hpp, taken from the document by CMake) run on the same track.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware_check.hpp"
#include "jaia_aie/increment_builder.hpp"
#include "jaia_aie/status.hpp"
#include "jaia_aie/tangent_plane.hpp"
#include "library_md_firmware_loop.hpp"

using firmware_test::check;

namespace {

// The vehicle: due north at 1.5 m/s from (42, -71), its heading turning at 1°/s from 358°.
constexpr double kSpeed = 1.5, kTurnDegPerS = 1.0, kStartHeadingDeg = 358.0;
double north_at(double t) { return kSpeed * t; }
double heading_at(double t) { return kStartHeadingDeg + kTurnDegPerS * t; }  // not wrapped

void tangent_plane() {
  const jaia_aie::TangentPlane plane(42.0, -71.0);
  double lat = 0.0, lon = 0.0, north = 0.0, east = 0.0;
  check(plane.reverse(1234.5, -678.9, lat, lon), "reverse succeeds near the origin");
  plane.forward(lat, lon, north, east);
  // Both directions are closed form in double: a few ulps of 1 km.
  check(std::fabs(north - 1234.5) < 1e-9 && std::fabs(east + 678.9) < 1e-9, "round trip");
  check(!plane.reverse(3.0e7, 0.0, lat, lon), "no point of the ellipsoid 30000 km away");
}

void increment_builder() {
  using jaia_aie::IncrementBuilder;
  jaia_aie::Validation why;
  check(!IncrementBuilder<64>::create({0.0, 2.0, jaia_aie::SurgeSource::kSog}, &why),
        "step_s = 0 is refused");
  check(why.error != nullptr && std::strstr(why.error, "'step_s'") != nullptr, "named");
  auto builder = IncrementBuilder<64>::create({0.546, 2.0, jaia_aie::SurgeSource::kSog}, &why);
  check(builder.has_value(), "valid settings are accepted");
  if (!builder) return;
  builder->set_origin(42.0, -71.0);
  jaia_aie::GridIncrements step;
  int steps = 0, crossed = 0;
  for (int i = 0; i <= 300; ++i) {  // 30 s: compass at 10 Hz, fix and speed at 5 Hz
    const double t = 0.1 * i;
    if (i % 2 == 0) {
      check(builder->push_fix_in_plane(t, north_at(t), 0.0), "fix accepted");
      check(builder->push_sog(t, kSpeed), "sog accepted");
    }
    check(builder->push_heading(t, heading_at(t)), "heading accepted");
    while (builder->pop(step)) {
      check(step.k == steps, "consecutive steps");
      if (step.k == 0) {
        check(std::isnan(step.dS_m) && std::isnan(step.dtheta_rad), "no increment at k = 0");
      } else {
        // Linear signals are interpolated exactly up to round-off (~1e-15 of tens of metres).
        check(std::fabs(step.dS_m - kSpeed * 0.546) < 1e-12, "dS = T × sog");
        check(std::fabs(step.dS_gps_difference_m - kSpeed * 0.546) < 1e-12, "dS from fixes");
        check(
            std::fabs(step.dtheta_rad - kTurnDegPerS * 0.546 * jaia_aie::kRadiansPerDegree) < 1e-12,
            "dtheta across 0/360");
        if (step.heading_rad < 1.0) ++crossed;
      }
      ++steps;
    }
  }
  check(steps == 55, "30 s / 0.546 s: steps 0..54, each out once a later sample came");
  check(crossed > 0, "the heading crossed 0/360");
  check(!builder->push_heading(1.0, 10.0), "a time before the last sample is refused");
  builder->finish();
  check(!builder->pop(step), "nothing after the last sample");
}

/// The documented loop over 60 s of the track; `source`: its navigation filter with another
/// input source instead (the default's numbers against a driven filter's, docs/library.md).
/// `along_track`: the compass reads the course (0°) instead of turning: the speed through the
/// water is then the ground speed, though the filter shares it with a current it cannot tell
/// apart without a turn.
void documented_loop(std::optional<jaia_aie::InputSource> source = std::nullopt,
                     bool along_track = false) {
  jaia_aie::Validation why;
  static std::optional<vehicle::Estimators> e;  // static storage, as the document advises
  e = vehicle::make_estimators(&why);
  check(e.has_value(), "the documented estimators are made");
  if (!e) return;
  if (source) {
    auto settings = jaia_aie::default_navigation_settings<double>(*source);
    auto driven = jaia_aie::NavigationFilter<double>::create(settings, &why);
    check(driven.has_value(), "the driven filter is made");
    if (!driven) return;
    e->navigation = *driven;
  }
  const jaia_aie::TangentPlane plane(42.0, -71.0);
  std::uint32_t bits = 0;
  for (int i = 0; i <= 600; ++i) {  // 60 s
    const double t = 0.1 * i;
    if (i % 2 == 0) {
      double lat = 0.0, lon = 0.0;
      plane.reverse(north_at(t), 0.0, lat, lon);
      bits |= vehicle::on_fix(*e, t, lat, lon);
      bits |= vehicle::on_sog(*e, t, kSpeed);
    }
    // Along the track a 0.05° wobble: an unchanging compass is a stuck one (a fault).
    const double heading_deg = along_track ? 0.05 * std::sin(t) : heading_at(t);
    bits |= vehicle::on_heading(*e, t, jaia_aie::wrap_360(heading_deg));
    bits |= vehicle::on_rudder(*e, t, 20.0 * std::sin(0.1 * t));
    bits |= vehicle::on_throttle(*e, t, 40.0);  // the steady throttle of a steady speed
  }
  // Exact measurements: nothing is rejected or faulty (no_measurement at k = 0 is informational).
  check((bits & ~static_cast<std::uint32_t>(jaia_aie::kNoMeasurement)) == 0, "no fault");
  // The first fix is the origin, so the plane of the loop is this one: the filter, fed exact
  // fixes every 0.2 s with 1.5 m σ, ends within its noise of the truth.
  const auto& x = e->navigation.state();
  std::printf(
      "docs/library.md's loop, %s filter, %s, after 60 s at %.2f m/s: speed %.3f m/s, "
      "ground speed %.3f m/s, %.3f m north of the truth\n",
      source ? "AIE-driven (kAie)" : "default", along_track ? "heading 0°" : "turning", kSpeed,
      x(jaia_aie::kNavSpeed), e->navigation.ground_velocity().norm(),
      x(jaia_aie::kNavNorth) - north_at(60.0));
  check(std::isfinite(e->surge_aie.output()) && std::isfinite(e->heading_aie.input()),
        "the AIEs ran");
  if (source) return;  // the driven filter's numbers are printed for the document, not checked
  check(std::fabs(x(jaia_aie::kNavNorth) - north_at(60.0)) < 1.0, "navigation north");
  check(std::fabs(x(jaia_aie::kNavEast)) < 1.0, "navigation east");
  // Exact fixes every 0.2 s with 1.5 m σ and an exact SOG taken with σ 0.05 m/s: the ground
  // speed within 2σ of the truth.
  check(std::fabs(e->navigation.ground_velocity().norm() - kSpeed) < 0.1, "ground speed");
  // Along the track the speed through the water and the current explain the same ground
  // velocity; only their random walks' priors share it out (current σ 0.5 m/s at the start), so
  // within 60 s the speed holds most of it: 0.3 m/s of 1.5 m/s may be in the current.
  if (along_track) check(std::fabs(x(jaia_aie::kNavSpeed) - kSpeed) < 0.3, "navigation speed");
}

}  // namespace

void firmware_path_checks() {
  tangent_plane();
  increment_builder();
  documented_loop();
  documented_loop(std::nullopt, true);
  documented_loop(jaia_aie::InputSource::kAie, true);
}
