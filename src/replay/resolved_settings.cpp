#include "replay/resolved_settings.hpp"

#include "replay/navigation_feed.hpp"

namespace jaia_aie {

ResolvedSettings resolve_settings(const Config& config, SurgeMeasurement surge_measurement) {
  // The surge noise default (V2) depends on the measurement the filters take.
  const Config measured = with_surge_measurement(config, surge_measurement);
  ResolvedSettings s;
  s.step_s = config.step_s;
  s.surge_measurement = surge_measurement;
  s.surge = measured.surge;
  s.heading = config.heading;
  s.navigation_config = config.navigation;
  s.navigation = navigation_settings(config);
  return s;
}

ResolvedSettings resolve_settings(const Config& config) {
  ResolvedSettings s = resolve_settings(config, config.surge.measurement);
  if (config.surge.measurement_from_log) {
    s.surge_measurement_from_log = true;
    s.surge_if_sog = with_surge_measurement(config, SurgeMeasurement::kSog).surge;
  }
  return s;
}

}  // namespace jaia_aie
