#pragma once
// Local geodesy for replay (one home with the firmware: jaia_aie/tangent_plane.hpp does the
// arithmetic, so replay and a vehicle convert every fix to the same bits): the tangent plane in
// which positions are metres north and east of an origin, and distances in that plane.
#include "jaia_aie/tangent_plane.hpp"

namespace jaia_aie {

/// The plane tangent to the WGS-84 ellipsoid at (origin_lat_deg, origin_lon_deg), height 0.
class LocalPlane {
 public:
  LocalPlane(double origin_lat_deg, double origin_lon_deg)
      : plane_(origin_lat_deg, origin_lon_deg) {}

  /// Latitude/longitude (degrees) to metres north and east of the origin.
  void forward(double lat_deg, double lon_deg, double& north_m, double& east_m) const {
    plane_.forward(lat_deg, lon_deg, north_m, east_m);
  }
  /// Metres north and east of the origin to latitude/longitude (degrees); NaN where no point of
  /// the ellipsoid projects there (thousands of kilometres away) or the input is not finite.
  void reverse(double north_m, double east_m, double& lat_deg, double& lon_deg) const;

  const TangentPlane& plane() const { return plane_; }

 private:
  TangentPlane plane_;
};

}  // namespace jaia_aie
