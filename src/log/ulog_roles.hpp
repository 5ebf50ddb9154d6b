#pragma once
// Which PX4 actuator output is the throttle, the rudder or a skid-steer pair (docs/formats.md,
// "PX4 ULog"), from the log's own parameters: CA_AIRFRAME (the control allocation's geometry)
// for actuator_motors/actuator_servos, PWM_MAIN_FUNCn for actuator_outputs' PWM.
#include <map>
#include <string>

#include "config/config.hpp"

namespace jaia_aie::log {

/// Elements of actuator_motors/actuator_servos.control[] or of actuator_outputs.output[].
struct ULogRoles {
  bool skid = false;  ///< throttle = mean of left and right, rudder = half their difference
  int throttle = 0, rudder = 0, left = 0, right = 1;
  std::string why;  ///< the parameters (or the configuration) the roles come from
};

/// The roles of actuator_motors/actuator_servos (`outputs` false) or of actuator_outputs
/// (`outputs` true), from `parameters` (name -> value) unless `config` names a channel
/// (ulog.throttle_channel other than 0, or ulog.rudder_channel).
ULogRoles ulog_output_roles(const std::map<std::string, double>& parameters,
                            const ULogConfig& config, bool outputs);

/// The parameters the roles are read from, as the log holds them (for `jaia-aie info`).
std::map<std::string, double> ulog_role_parameters(const std::map<std::string, double>& parameters);

}  // namespace jaia_aie::log
