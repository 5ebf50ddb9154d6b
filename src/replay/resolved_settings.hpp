#pragma once
// Config → every filter's settings, computed once with every default filled in: the increment
// filters' channels (the surge V2 of the measurement they take) and the navigation filter's
// settings. Replay, evaluate, tune and the Python package build their filters from this alone.
#include "config/config.hpp"
#include "jaia_aie/navigation_settings.hpp"

namespace jaia_aie {

struct ResolvedSettings {
  double step_s = 0.0;
  SurgeMeasurement surge_measurement = SurgeMeasurement::kGpsDifference;
  /// The increment filters' channels; surge.noise.V2 is that of `surge_measurement` unless the
  /// configuration gave it.
  ChannelConfig surge, heading;
  /// surge.measurement "auto": `surge` is the "gps_along_heading" channel, `surge_if_sog` the
  /// "sog" one, and the log chooses (SurgeMeasurementChoice, log/grid_step.hpp).
  bool surge_measurement_from_log = false;
  ChannelConfig surge_if_sog;
  NavigationConfig navigation_config;     ///< the sensors' σs, gates' use, sample handling
  NavigationSettings<double> navigation;  ///< navigation_settings(config)

  const ChannelConfig& channel(Channel c) const { return c == Channel::kSurge ? surge : heading; }
};

/// The settings of filters that take `surge_measurement` for the surge increments.
ResolvedSettings resolve_settings(const Config& config, SurgeMeasurement surge_measurement);
/// The settings of filters that take the configuration's surge measurement ("auto" included).
ResolvedSettings resolve_settings(const Config& config);

}  // namespace jaia_aie
