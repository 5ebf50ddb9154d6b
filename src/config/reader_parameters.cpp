// The log readers' blocks ("hdf5", "ulog", "dataflash"): each key declared once
// (config_parameters.hpp), its default the block's struct's (config.hpp), its row of
// docs/configuration.md generated from here (`jaia-aie model --config-table readers`). The
// cross-key rules (a magnetic heading needs its declination; a skid-steer pair) follow parsing.
#include "config/config_parameters.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
namespace rule = number_rule;
using config_parameters::Custom;
using config_parameters::integer_rule;
using config_parameters::nested;
using config_parameters::Parameters;
using config_parameters::parameters_json;
using config_parameters::parse_parameters;

namespace {

const NumberRule kCustom{};  // a custom value: no number to check

NumberRule declination_rule() {
  return rule::range(-180.0, 180.0).described(" (degrees, east positive)");
}

/// One of `names` (a string), as the enumerators `values` in the same order.
template <class Enum, std::size_t N>
Enum parse_choice(const JsonValue& value, const char* const (&names)[N], const Enum (&values)[N],
                  const char* expected) {
  const std::string text = value.text(expected);
  for (std::size_t i = 0; i < N; ++i)
    if (text == names[i]) return values[i];
  value.fail_expected(expected);
}

template <class Enum, std::size_t N>
const char* choice_name(Enum e, const char* const (&names)[N], const Enum (&values)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (e == values[i]) return names[i];
  return names[0];
}

constexpr const char* kHdf5HeadingNames[] = {"node_status", "imu"};
constexpr Hdf5Heading kHdf5Headings[] = {Hdf5Heading::kNodeStatus, Hdf5Heading::kImu};
constexpr const char* kDataFlashHeadingNames[] = {"att", "ahr2", "mag"};
constexpr DataFlashHeading kDataFlashHeadings[] = {DataFlashHeading::kAtt, DataFlashHeading::kAhr2,
                                                   DataFlashHeading::kMag};

void parse_hdf5_paths(const JsonValue& value, Hdf5Config& hdf5) {
  const JsonObject paths = value.object();
  paths.allow_only(canonical_columns());
  for (const auto& item : paths.json().items()) {
    const JsonValue path = paths.member(item.key());
    if (item.key() == "time_us" || item.key() == "time_s")
      path.fail_expected(
          "no time mapping: each table's time is its own _utime_ dataset (docs/hdf5.md)");
    if (!item.value().is_string() || item.value().get<std::string>().find('/') == std::string::npos)
      path.fail_expected("a dataset path \"/<group>/<type>/<field>\" (a string)");
    hdf5.paths[item.key()] = item.value().get<std::string>();
  }
}

json hdf5_paths_json(const Hdf5Config& hdf5) {
  json paths = json::object();
  for (const auto& [canonical, path] : hdf5.paths) paths[canonical] = path;
  return paths;
}

const Custom<Hdf5Config> kHdf5Paths = {
    parse_hdf5_paths, hdf5_paths_json, nullptr,
    "canonical name → `\"/<group>/<type>/<field>\"`; not `time_us`, `time_s`"};
const Custom<Hdf5Config> kHdf5Heading = {
    [](const JsonValue& v, Hdf5Config& h) {
      h.heading = parse_choice(v, kHdf5HeadingNames, kHdf5Headings, "\"node_status\" or \"imu\"");
    },
    [](const Hdf5Config& h) {
      return json(choice_name(h.heading, kHdf5HeadingNames, kHdf5Headings));
    },
    nullptr, "`\"node_status\"`, `\"imu\"`"};
const Custom<DataFlashConfig> kDataFlashHeading = {
    [](const JsonValue& v, DataFlashConfig& d) {
      d.heading = parse_choice(v, kDataFlashHeadingNames, kDataFlashHeadings,
                               "\"att\", \"ahr2\" or \"mag\"");
    },
    [](const DataFlashConfig& d) {
      return json(choice_name(d.heading, kDataFlashHeadingNames, kDataFlashHeadings));
    },
    nullptr, "`\"att\"`, `\"ahr2\"`, `\"mag\"`"};

// A declination given as null leaves the one an earlier file set (as before the declarations).
const char* const kDeclinationValid =
    "from -180 to 180 (degrees, east positive); `null` leaves it as it was";
const Custom<Hdf5Config> kHdf5Declination = {
    [](const JsonValue& v, Hdf5Config& h) {
      if (!v.json().is_null()) h.magnetic_declination_deg = v.number(declination_rule());
    },
    [](const Hdf5Config& h) {
      return h.magnetic_declination_deg ? json(*h.magnetic_declination_deg) : json(nullptr);
    },
    nullptr, kDeclinationValid};
const Custom<DataFlashConfig> kDataFlashDeclination = {
    [](const JsonValue& v, DataFlashConfig& d) {
      if (!v.json().is_null()) d.magnetic_declination_deg = v.number(declination_rule());
    },
    [](const DataFlashConfig& d) {
      return d.magnetic_declination_deg ? json(*d.magnetic_declination_deg) : json(nullptr);
    },
    nullptr, kDeclinationValid};

}  // namespace

const Parameters<Hdf5Config>& hdf5_parameters() {
  static const Parameters<Hdf5Config> parameters = {
      {"paths", kHdf5Paths, kCustom, "",
       "where an `.h5` log keeps a column, overriding the goby_log_tool layout's default; a column "
       "named here is required ([hdf5.md](hdf5.md#overrides-configuration)); `time_us`/`time_s` "
       "cannot be named (each table's time is its `_utime_`)"},
      {"heading", kHdf5Heading, kCustom, "",
       "the `.h5` heading: NodeStatus `pose/heading` (true) or the IMU's `euler_angles/heading` "
       "(magnetic)"},
      {"magnetic_declination_deg", kHdf5Declination, kCustom, "°",
       "added to the IMU's magnetic heading (true = magnetic + declination); required with "
       "`\"imu\"`; the NMEA reader adds it to HDM and to HDG without a variation "
       "([formats.md](formats.md#nmea-0183))"},
  };
  return parameters;
}

const Parameters<ULogConfig>& ulog_parameters() {
  static const Parameters<ULogConfig> parameters = {
      {"instance", &ULogConfig::instance, integer_rule(0, 255), "",  // multi_id is a uint8
       "the `multi_id` of every PX4 ULog topic read (a second GPS is instance 1) "
       "([formats.md](formats.md#px4-ulog))"},
      {"throttle_channel", &ULogConfig::throttle_channel, integer_rule(0, 255), "",
       "the index of the throttle in `actuator_motors.control[]`, or in "
       "`actuator_outputs.output[]` "
       "when the log has no `actuator_motors`; other than 0 (or any `ulog.rudder_channel`), it "
       "overrides the roles the log's `CA_AIRFRAME`/`PWM_MAIN_FUNCn` give "
       "([formats.md](formats.md#px4-ulog))"},
      {"rudder_channel", &ULogConfig::rudder_channel, integer_rule(0, 255), "",
       "the index of the rudder in `actuator_servos.control[]` (`null`: 0) or in "
       "`actuator_outputs.output[]` (`null`: 1)"},
      {"pwm_neutral_us", &ULogConfig::pwm_neutral_us,
       rule::range(0.0, 65535.0).described(" (microseconds)"), "µs",
       "`actuator_outputs` PWM: the value read as 0 %"},
      {"pwm_span_us", &ULogConfig::pwm_span_us,
       rule::range(1.0, 65535.0).described(" (microseconds)"), "µs",
       "`actuator_outputs` PWM: the distance from neutral read as 100 % (beyond: ±100 %, counted "
       "in a warning)"},
  };
  return parameters;
}

const Parameters<DataFlashConfig>& dataflash_parameters() {
  // RCOU carries C1..C14; 0 leaves the role to the log's SERVOn_FUNCTION.
  static const NumberRule channel = integer_rule(0, 14);
  static const Parameters<DataFlashConfig> parameters = {
      {"heading", kDataFlashHeading, kCustom, "",
       "a DataFlash log's heading: `ATT.Yaw` (the autopilot's EKF attitude), `AHR2.Yaw` (its DCM "
       "backup), or the compass `MAG` (instance 0) as `atan2(−MagY, MagX)`, level-vehicle, "
       "magnetic ([formats.md](formats.md#ardupilot-dataflash))"},
      {"magnetic_declination_deg", kDataFlashDeclination, kCustom, "°",
       "added to the `MAG` heading (true = magnetic + declination); required with `\"mag\"`"},
      {"channels.throttle", nested<&DataFlashConfig::channels, &DataFlashChannels::throttle>(),
       channel, "",
       "the `RCOU` channel (`C1`..`C14`) that is the throttle, overriding the log's "
       "`SERVOn_FUNCTION` = 70; 0: from the log"},
      {"channels.steering", nested<&DataFlashConfig::channels, &DataFlashChannels::steering>(),
       channel, "", "the ground-steering channel (`SERVOn_FUNCTION` = 26); 0: from the log"},
      {"channels.throttle_left",
       nested<&DataFlashConfig::channels, &DataFlashChannels::throttle_left>(), channel, "",
       "with `throttle_right` (both or neither) a skid-steer pair (`SERVOn_FUNCTION` = 73, 74): "
       "throttle = their mean, rudder = half their difference; 0: from the log"},
      {"channels.throttle_right",
       nested<&DataFlashConfig::channels, &DataFlashChannels::throttle_right>(), channel, "",
       "see `throttle_left`"},
  };
  return parameters;
}

void parse_hdf5(const JsonObject& node, Hdf5Config& hdf5) {
  parse_parameters(hdf5_parameters(), node, hdf5);
  if (hdf5.heading == Hdf5Heading::kImu && !hdf5.magnetic_declination_deg)
    node.fail("magnetic_declination_deg",
              "the IMU heading is magnetic: give the declination (degrees, east positive) to "
              "turn it into the true heading the filters need");
}

json hdf5_json(const Hdf5Config& hdf5) { return parameters_json(hdf5_parameters(), hdf5); }

void parse_ulog(const JsonObject& node, ULogConfig& ulog) {
  parse_parameters(ulog_parameters(), node, ulog);
}

json ulog_json(const ULogConfig& ulog) { return parameters_json(ulog_parameters(), ulog); }

void parse_dataflash(const JsonObject& node, DataFlashConfig& dataflash) {
  parse_parameters(dataflash_parameters(), node, dataflash);
  if (dataflash.heading == DataFlashHeading::kMag && !dataflash.magnetic_declination_deg)
    node.fail("magnetic_declination_deg",
              "the MAG heading is magnetic: give the declination (degrees, east positive) to "
              "turn it into the true heading the filters need");
  if (node.has("channels") &&
      (dataflash.channels.throttle_left == 0) != (dataflash.channels.throttle_right == 0))
    node.fail("channels", "skid steer needs both throttle_left and throttle_right");
}

json dataflash_json(const DataFlashConfig& dataflash) {
  return parameters_json(dataflash_parameters(), dataflash);
}

}  // namespace jaia_aie::config_sections
