#include "common/geodesy.hpp"

#include <limits>

namespace jaia_aie {

void LocalPlane::reverse(double north_m, double east_m, double& lat_deg, double& lon_deg) const {
  if (!plane_.reverse(north_m, east_m, lat_deg, lon_deg))
    lat_deg = lon_deg = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace jaia_aie
