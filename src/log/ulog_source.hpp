#pragma once
// The PX4 ULog row source (docs/formats.md, "PX4 ULog"): GPS fixes from vehicle_gps_position
// (else sensor_gps), the heading from vehicle_attitude's quaternion (else
// vehicle_local_position.heading), the commands from actuator_motors/actuator_servos (else
// actuator_outputs' PWM), all of config.ulog.instance, merged into rows in time order.
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/log_format.hpp"
#include "log/row_source.hpp"
#include "log/ulog_messages.hpp"

namespace jaia_aie::log {

class ULogSource : public RowSource {
 public:
  ~ULogSource() override = default;
  /// What the file held: its messages, and every topic instance with its counts and times.
  virtual const ulog::Stats& stats() const = 0;
  virtual const std::vector<ulog::Subscription>& topics() const = 0;
  /// Boot time + this = µs since the Unix epoch (from the GPS's time_utc_usec); 0 if unknown.
  virtual std::int64_t utc_offset_us() const = 0;
  /// Where the commands' roles come from (log/ulog_roles.hpp); "" without commands.
  virtual const std::string& output_roles() const = 0;
};

/// Reads the whole ULog stream of `input` (its topics' rows are kept; nothing else is). Throws
/// InputError "FILE: byte N: what" for what it cannot read.
std::unique_ptr<ULogSource> open_ulog_source(LogInput& input, const Config& config);

}  // namespace jaia_aie::log
