#pragma once
// Angles, in one place for the filters, the log reader, the simulator and the tests.
// Headings are clockwise from north; the library works in radians, files in degrees.
#include <cmath>

namespace jaia_aie {

template <class Scalar = double>
inline constexpr Scalar kPi = Scalar(3.141592653589793238462643383279502884L);

inline constexpr double kDegreesPerRadian = 180.0 / kPi<double>;
inline constexpr double kRadiansPerDegree = kPi<double> / 180.0;

/// The angle in (-π, π].
template <class Scalar>
Scalar wrap_pi(const Scalar& angle_rad) noexcept {
  using std::remainder;
  // Most angles are already in range, and remainder() is exact there (it returns its argument):
  // the early return gives the same bits without the library call.
  if (-kPi<Scalar> < angle_rad && angle_rad <= kPi<Scalar>) return angle_rad;
  const Scalar two_pi = Scalar(2) * kPi<Scalar>;
  Scalar w = remainder(angle_rad, two_pi);
  if (w <= -kPi<Scalar>) w += two_pi;
  if (w > kPi<Scalar>) w -= two_pi;
  return w;
}

/// Degrees in [0, 360).
inline double wrap_360(double degrees) noexcept {
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  return wrapped >= 360.0 ? 0.0 : wrapped;  // fmod of -tiny + 360 can round to 360
}

/// Degrees in [-180, 180).
inline double wrap_180(double degrees) noexcept { return wrap_360(degrees + 180.0) - 180.0; }

/// The turn from `from_rad` to `to_rad`, in (-π, π].
template <class Scalar>
Scalar angle_difference_rad(const Scalar& to_rad, const Scalar& from_rad) noexcept {
  return wrap_pi(Scalar(to_rad - from_rad));
}

/// The heading halfway along the shorter turn from `from_rad` to `to_rad` (not wrapped).
inline double mid_angle_rad(double from_rad, double to_rad) noexcept {
  return from_rad + 0.5 * angle_difference_rad(to_rad, from_rad);
}

/// The turn from `from_deg` to `to_deg` in degrees, in (-180, 180]. remainder() is exact, so a
/// difference already in range keeps its bits (as a hand-written ±360 would).
inline double angle_difference_deg(double to_deg, double from_deg) noexcept {
  const double turn = std::remainder(to_deg - from_deg, 360.0);
  return turn == -180.0 ? 180.0 : turn;
}

}  // namespace jaia_aie
