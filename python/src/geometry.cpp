// The library's geometry and the grid's sampling rule for Python, over numpy arrays: the tangent
// plane (jaia_aie/tangent_plane.hpp), the angle helpers (jaia_aie/angles.hpp) and one signal
// resampled onto grid times by the step grid's rule (jaia_aie/step_grid.hpp, grid::SignalTrack,
// as replay's resampler applies it). Each calls the C++ code itself, so a script gets the
// pipeline's numbers without a copy of its rules. jaia_aie/_geometry.py broadcasts and converts
// the arguments (ArrayLike) before they get here as 1-D float64 arrays.
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/grid_defaults.hpp"
#include "jaia_aie/nan.hpp"
#include "jaia_aie/step_grid.hpp"
#include "jaia_aie/tangent_plane.hpp"

namespace jaia_aie::python {

namespace {

void require_same_length(const InputArray& a, const InputArray& b, const char* what) {
  if (a.shape(0) != b.shape(0))
    throw std::invalid_argument(std::string(what) + ": the arrays differ in length (" +
                                std::to_string(a.shape(0)) + " and " + std::to_string(b.shape(0)) +
                                ")");
}

/// f(a[i], b[i]) for every i, into a new array.
template <class F>
nb::object elementwise(const InputArray& a, const InputArray& b, const char* what, F&& f) {
  require_same_length(a, b, what);
  Buffer<double> out(a.shape(0));
  for (std::size_t i = 0; i < out.size; ++i) out[i] = f(a.data()[i], b.data()[i]);
  return to_numpy(std::move(out));
}

template <class F>
nb::object elementwise(const InputArray& a, F&& f) {
  Buffer<double> out(a.shape(0));
  for (std::size_t i = 0; i < out.size; ++i) out[i] = f(a.data()[i]);
  return to_numpy(std::move(out));
}

TangentPlane make_plane(double origin_lat_deg, double origin_lon_deg) {
  if (!(std::abs(origin_lat_deg) <= 90.0) || !std::isfinite(origin_lon_deg))
    throw std::invalid_argument(
        "TangentPlane: the origin needs a latitude in [-90, 90] and a finite longitude, got (" +
        std::to_string(origin_lat_deg) + ", " + std::to_string(origin_lon_deg) + ")");
  return TangentPlane(origin_lat_deg, origin_lon_deg);
}

std::pair<nb::object, nb::object> plane_forward(const TangentPlane& plane, const InputArray& lat,
                                                const InputArray& lon) {
  require_same_length(lat, lon, "TangentPlane.forward");
  const std::size_t n = lat.shape(0);
  Buffer<double> north(n), east(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double lat_deg = lat.data()[i];
    if (std::abs(lat_deg) > 90.0)  // NaN passes: no position, NaN out
      throw std::invalid_argument("TangentPlane.forward: lat_deg[" + std::to_string(i) +
                                  "] = " + std::to_string(lat_deg) + " is outside [-90, 90]");
    plane.forward(lat_deg, lon.data()[i], north[i], east[i]);
  }
  return {to_numpy(std::move(north)), to_numpy(std::move(east))};
}

std::pair<nb::object, nb::object> plane_reverse(const TangentPlane& plane, const InputArray& north,
                                                const InputArray& east) {
  require_same_length(north, east, "TangentPlane.reverse");
  const std::size_t n = north.shape(0);
  Buffer<double> lat(n), lon(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!plane.reverse(north.data()[i], east.data()[i], lat[i], lon[i])) lat[i] = lon[i] = kNaN;
  }
  return {to_numpy(std::move(lat)), to_numpy(std::move(lon))};
}

/// The grid steps a SignalTrack resolves into: the given times, one value slot each (NaN until
/// resolved). Only what SignalTrack uses of step_grid.hpp's Steps store (StepGrid, which creates
/// steps, is not involved: the grid times are given).
class GivenGrid {
 public:
  struct Step {
    double t;
    std::array<double, 1> v;
  };
  explicit GivenGrid(const InputArray& times) {
    steps_.reserve(times.shape(0));
    for (std::size_t i = 0; i < times.shape(0); ++i) steps_.push_back({times.data()[i], {kNaN}});
  }
  std::int64_t end() const noexcept { return static_cast<std::int64_t>(steps_.size()); }
  Step& operator[](std::int64_t i) noexcept { return steps_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<Step> steps_;
};

grid::SignalKind parse_kind(const std::string& kind) {
  if (kind == "linear") return grid::SignalKind::kLinear;
  if (kind == "angle_deg") return grid::SignalKind::kAngleDegrees;
  if (kind == "hold") return grid::SignalKind::kHold;
  throw std::invalid_argument("resample: kind: expected 'linear', 'angle_deg' or 'hold', got '" +
                              kind + "'");
}

void require_time_order(const InputArray& times, const char* name) {
  for (std::size_t i = 0; i < times.shape(0); ++i) {
    const double t = times.data()[i];
    if (!std::isfinite(t))
      throw std::invalid_argument(std::string("resample: ") + name + "[" + std::to_string(i) +
                                  "] is not finite");
    if (i > 0 && t < times.data()[i - 1])
      throw std::invalid_argument(std::string("resample: ") + name + "[" + std::to_string(i) +
                                  "] = " + std::to_string(t) + " is before the time before it (" +
                                  std::to_string(times.data()[i - 1]) +
                                  "): times must not decrease");
  }
}

// One signal's samples fed to a SignalTrack as the resampler feeds it row by row: before each new
// sample time the steps before it are resolved, then the sample is added (a second sample at the
// same time replaces the first); at the end every remaining step is resolved. Other signals' rows
// change nothing: a step's value depends only on this signal's samples around it.
nb::object resample(const InputArray& times, const InputArray& values, const InputArray& grid_times,
                    const std::string& kind, double max_gap_s) {
  require_same_length(times, values, "resample: times_s and values");
  require_time_order(times, "times_s");
  require_time_order(grid_times, "grid_times_s");
  if (!(max_gap_s >= 0.0))
    throw std::invalid_argument("resample: max_gap_s must be >= 0 (inf: no limit), got " +
                                std::to_string(max_gap_s));
  grid::SignalTrack track;
  track.kind = parse_kind(kind);
  GivenGrid steps(grid_times);
  const TangentPlane unused_plane;  // for positions only
  for (std::size_t i = 0; i < times.shape(0); ++i) {
    const double t = times.data()[i], value = values.data()[i];
    if (std::isnan(value)) continue;  // no sample (an empty cell)
    if (std::isinf(value))
      throw std::invalid_argument("resample: values[" + std::to_string(i) + "] is infinite");
    if (!track.has_cur || t > track.cur.t) track.resolve(steps, t, false, max_gap_s, unused_plane);
    track.add(t, value, 0.0);
  }
  track.resolve(steps, 0.0, true, max_gap_s, unused_plane);
  Buffer<double> out(grid_times.shape(0));
  for (std::size_t i = 0; i < out.size; ++i) out[i] = steps[static_cast<std::int64_t>(i)].v[0];
  return to_numpy(std::move(out));
}

}  // namespace

void bind_geometry(nb::module_& m) {
  nb::class_<TangentPlane>(m, "TangentPlane",
                           "The plane tangent to the WGS-84 ellipsoid at an origin (height 0), "
                           "as replay's tracks use it (jaia_aie/tangent_plane.hpp).")
      .def(nb::new_(&make_plane), nb::arg("origin_lat_deg"), nb::arg("origin_lon_deg"))
      .def_prop_ro("origin_lat_deg", &TangentPlane::origin_lat_deg)
      .def_prop_ro("origin_lon_deg", &TangentPlane::origin_lon_deg)
      .def("forward", &plane_forward, nb::arg("lat_deg"), nb::arg("lon_deg"),
           "Latitude/longitude [deg] to metres (north, east) of the origin; NaN in, NaN out.")
      .def("reverse", &plane_reverse, nb::arg("north_m"), nb::arg("east_m"),
           "Metres north and east of the origin to (latitude, longitude) [deg] at height 0, "
           "longitude in (-180, 180]; NaN where no point of the ellipsoid projects there.")
      .def("__repr__", [](const TangentPlane& p) {
        return "jaia_aie.TangentPlane(" + std::to_string(p.origin_lat_deg()) + ", " +
               std::to_string(p.origin_lon_deg()) + ")";
      });
  m.def(
      "angle_difference_deg",
      [](const InputArray& to, const InputArray& from) {
        return elementwise(to, from, "angle_difference_deg", angle_difference_deg);
      },
      nb::arg("to_deg"), nb::arg("from_deg"),
      "The turn from from_deg to to_deg, in (-180, 180] (the library's one angle difference).");
  m.def(
      "angle_difference_rad",
      [](const InputArray& to, const InputArray& from) {
        return elementwise(to, from, "angle_difference_rad",
                           [](double a, double b) { return angle_difference_rad(a, b); });
      },
      nb::arg("to_rad"), nb::arg("from_rad"), "The turn from from_rad to to_rad, in (-pi, pi].");
  m.def(
      "wrap_pi",
      [](const InputArray& a) { return elementwise(a, [](double x) { return wrap_pi(x); }); },
      nb::arg("angle_rad"), "The angle in (-pi, pi].");
  m.def(
      "wrap_360", [](const InputArray& a) { return elementwise(a, wrap_360); }, nb::arg("degrees"),
      "Degrees in [0, 360) (headings as estimates.csv writes them).");
  m.def(
      "wrap_180", [](const InputArray& a) { return elementwise(a, wrap_180); }, nb::arg("degrees"),
      "Degrees in [-180, 180).");
  m.def("resample", &resample, nb::arg("times_s"), nb::arg("values"), nb::arg("grid_times_s"),
        nb::arg("kind") = "linear", nb::arg("max_gap_s") = kDefaultMaxGapS,
        "One signal on the grid times by replay's rule (docs/algorithm.md §2): the sample at a "
        "grid time, else the linear interpolation of the two samples that bracket it if they are "
        "at most max_gap_s apart, else NaN ('angle_deg': along the shorter arc, in [0, 360); "
        "'hold': the newest sample at or before it). Times must not decrease; a NaN value is no "
        "sample; a second sample at the same time replaces the first.");
}

}  // namespace jaia_aie::python
