#pragma once
// The local tangent plane (one home, for replay and firmware alike): WGS-84 latitude/longitude at
// height 0 (the sea surface) to metres north and east of an origin, and back. Real-time: no
// allocation, no exceptions, no I/O, no GeographicLib (a test checks it against GeographicLib).
//
// Forward is geodetic → ECEF → ENU (the up component dropped), written in the frame turned by the
// origin's longitude and arranged so that no two Earth-sized numbers are subtracted: north and
// east keep full relative precision at any distance (GeographicLib's difference of two ECEF
// vectors rounds at ~1e-9 m). Reverse is its exact inverse on the ellipsoid: the point at height
// 0 whose ENU projection is (north, east), found in closed form where the local vertical through
// (north, east, 0) meets the ellipsoid (a quadratic, solved without cancellation).
#include <cmath>

#include "jaia_aie/angles.hpp"

namespace jaia_aie {

/// Distance in the tangent plane. Distances there are metres to kilometres: no over- or
/// underflow, so the plain formula is exact enough and several times faster than std::hypot.
inline double plane_distance(double north_m, double east_m) noexcept {
  return std::sqrt(north_m * north_m + east_m * east_m);
}

/// The length of a step of a track, negative when the step points against the heading halfway
/// along it (a boat going astern), as the signed surge increments are: the truth's ΔS and the
/// navigation filter's own. A heading that is NaN (not known) leaves the distance positive.
inline double signed_plane_distance(double north_m, double east_m, double from_heading_rad,
                                    double to_heading_rad) noexcept {
  const double heading = mid_angle_rad(from_heading_rad, to_heading_rad);
  const double along = north_m * std::cos(heading) + east_m * std::sin(heading);
  const double distance = plane_distance(north_m, east_m);
  return along < 0.0 ? -distance : distance;
}

/// The plane tangent to the WGS-84 ellipsoid at an origin (height 0).
class TangentPlane {
 public:
  static constexpr double kSemiMajorAxisM = 6378137.0;
  static constexpr double kFlattening = 1.0 / 298.257223563;
  static constexpr double kEccentricitySquared = kFlattening * (2.0 - kFlattening);

  /// The origin at (0, 0); set a real one with the other constructor.
  TangentPlane() noexcept : TangentPlane(0.0, 0.0) {}
  TangentPlane(double origin_lat_deg, double origin_lon_deg) noexcept
      : lat0_deg_(origin_lat_deg), lon0_deg_(origin_lon_deg) {
    const double phi0 = origin_lat_deg * kRadiansPerDegree;
    sin_lat0_ = std::sin(phi0);
    cos_lat0_ = std::cos(phi0);
    n0_ = prime_vertical_radius(sin_lat0_);
  }

  double origin_lat_deg() const noexcept { return lat0_deg_; }
  double origin_lon_deg() const noexcept { return lon0_deg_; }

  /// Latitude/longitude (degrees, height 0) to metres north and east of the origin.
  void forward(double lat_deg, double lon_deg, double& north_m, double& east_m) const noexcept {
    const double phi = lat_deg * kRadiansPerDegree;
    const double sin_phi = std::sin(phi);
    const double cos_phi = std::cos(phi);
    const double n = prime_vertical_radius(sin_phi);
    const double dlon = (lon_deg - lon0_deg_) * kRadiansPerDegree;
    const double half_sin = std::sin(0.5 * dlon);
    east_m = n * cos_phi * std::sin(dlon);
    // -sinφ0 ΔX' + cosφ0 ΔZ with cos Δλ = 1 - 2 sin²(Δλ/2) and sin φ cos φ0 - cos φ sin φ0 =
    // sin(φ - φ0): the only remaining difference of large numbers is scaled by e².
    north_m = n * std::sin((lat_deg - lat0_deg_) * kRadiansPerDegree) +
              kEccentricitySquared * cos_lat0_ * (n0_ * sin_lat0_ - n * sin_phi) +
              2.0 * n * cos_phi * sin_lat0_ * half_sin * half_sin;
  }

  /// Metres north and east of the origin to latitude/longitude (degrees, height 0; longitude in
  /// [-180, 180]). False (outputs untouched) when no point of the ellipsoid projects there or the
  /// input is not finite.
  bool reverse(double north_m, double east_m, double& lat_deg, double& lon_deg) const noexcept {
    // In the frame turned by the origin's longitude, the point is P0 + D with
    // D = east·E + north·N + u·U; it lies on the ellipsoid when
    // 2 N0 u + Dx² + Dy² + Dz²/(1 - e²) = 0 (P0 on the ellipsoid cancels the constant term).
    const double s = sin_lat0_, c = cos_lat0_;
    const double one_minus_e2 = 1.0 - kEccentricitySquared;
    const double a = c * c + s * s / one_minus_e2;
    const double b = 2.0 * n0_ + 2.0 * north_m * s * c * kEccentricitySquared / one_minus_e2;
    const double q = east_m * east_m + north_m * north_m * (s * s + c * c / one_minus_e2);
    const double discriminant = b * b - 4.0 * a * q;
    if (!(discriminant >= 0.0) || !std::isfinite(discriminant)) return false;
    const double u = -2.0 * q / (b + std::sqrt(discriminant));  // the root near the origin
    const double x = n0_ * c + (u * c - north_m * s);
    const double z = n0_ * one_minus_e2 * s + (u * s + north_m * c);
    // On the ellipsoid, tan φ = Z / ((1 - e²) p).
    lat_deg = std::atan2(z, one_minus_e2 * std::sqrt(x * x + east_m * east_m)) * kDegreesPerRadian;
    // Longitude is the turn from the prime meridian, in (-180, 180].
    lon_deg = angle_difference_deg(lon0_deg_ + std::atan2(east_m, x) * kDegreesPerRadian, 0.0);
    return true;
  }

 private:
  static double prime_vertical_radius(double sin_lat) noexcept {
    return kSemiMajorAxisM / std::sqrt(1.0 - kEccentricitySquared * sin_lat * sin_lat);
  }

  double lat0_deg_, lon0_deg_;
  double sin_lat0_ = 0.0, cos_lat0_ = 1.0, n0_ = kSemiMajorAxisM;
};

}  // namespace jaia_aie
