// PX4's output roles from its parameters (values from PX4-Autopilot's output_functions.yaml and
// control_allocator's CA_AIRFRAME; docs/formats.md, "PX4 ULog", says which).
#include "log/ulog_roles.hpp"

namespace jaia_aie::log {

namespace {

/// PX4's output functions (PWM_MAIN_FUNCn, PWM_AUX_FUNCn): Motor n = 100 + n, Servo n = 200 + n;
/// CA_AIRFRAME's rover geometries. In the differential geometry motor 1 adds yaw (clockwise)
/// with its thrust and motor 2 takes it away: left and right.
constexpr int kPx4Motor1 = 101, kPx4Motor2 = 102, kPx4Servo1 = 201;
constexpr int kPx4RoverAckermann = 5, kPx4RoverDifferential = 6;
constexpr int kPx4MainOutputs = 16;

/// A parameter's value as an integer; -1 for one that is absent or no integer a parameter holds
/// (a float NaN or 1e30 would make the cast undefined).
int integer_parameter(const std::map<std::string, double>& p, const std::string& name) {
  const auto found = p.find(name);
  if (found == p.end() || !(found->second >= 0 && found->second <= 1e6)) return -1;
  return static_cast<int>(found->second);
}

}  // namespace

ULogRoles ulog_output_roles(const std::map<std::string, double>& p, const ULogConfig& config,
                            bool outputs) {
  ULogRoles r;
  r.throttle = config.throttle_channel;
  r.rudder = config.rudder_channel.value_or(outputs ? 1 : 0);
  if (config.throttle_channel != 0 || config.rudder_channel) {
    r.why = "the configuration (ulog.throttle_channel, ulog.rudder_channel)";
    return r;
  }
  const int airframe = integer_parameter(p, "CA_AIRFRAME");
  const std::string frame = "CA_AIRFRAME " + std::to_string(airframe);
  if (!outputs) {  // control allocation: the geometry says which motor and servo is which
    r.skid = airframe == kPx4RoverDifferential;
    r.why = r.skid                           ? frame + " (rover, differential)"
            : airframe == kPx4RoverAckermann ? frame + " (rover, Ackermann)"
                                             : "the defaults (no rover CA_AIRFRAME in the log)";
    return r;
  }
  int motor1 = -1, motor2 = -1, servo1 = -1;
  for (int n = 1; n <= kPx4MainOutputs; ++n) {
    const int function = integer_parameter(p, "PWM_MAIN_FUNC" + std::to_string(n));
    if (function == kPx4Motor1 && motor1 < 0) motor1 = n - 1;
    if (function == kPx4Motor2 && motor2 < 0) motor2 = n - 1;
    if (function == kPx4Servo1 && servo1 < 0) servo1 = n - 1;
  }
  if (airframe == kPx4RoverDifferential && motor1 >= 0 && motor2 >= 0) {
    r.skid = true;
    r.left = motor1;
    r.right = motor2;
    r.why = frame + " (rover, differential) and PWM_MAIN_FUNC" + std::to_string(motor1 + 1) + ", " +
            std::to_string(motor2 + 1) + " (motor 1, 2)";
    return r;
  }
  if (motor1 >= 0) r.throttle = motor1;
  if (servo1 >= 0) r.rudder = servo1;
  r.why = motor1 >= 0 || servo1 >= 0 ? "PWM_MAIN_FUNCn (motor 1: throttle, servo 1: rudder)"
                                     : "the defaults (no PWM_MAIN_FUNCn in the log)";
  return r;
}

std::map<std::string, double> ulog_role_parameters(const std::map<std::string, double>& p) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : p)
    if (name == "CA_AIRFRAME" || name.rfind("PWM_MAIN_FUNC", 0) == 0 ||
        name.rfind("PWM_AUX_FUNC", 0) == 0)
      out.emplace(name, value);
  return out;
}

}  // namespace jaia_aie::log
