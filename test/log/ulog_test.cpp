// The PX4 ULog reader (log/ulog_source.hpp) on the fixtures python/tests/ulog_writer.py wrote
// (test/log/data/ulog_{new,old}.ulg): every value against the writer's formulas, repeated here
// from its truth(); and bad files made by editing those bytes or written by hand.
#include "log/ulog_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/ulog_roles.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

// ulog_writer.py: UTC_OFFSET_US + BOOT0_US, and its truth(t).
constexpr double kUtcOfFirstSampleUs = 1.7e15;
constexpr int kFixes = 148, kHeadings = 296;  // 30 s at 5 and 10 Hz less a 0.4 s dropout

struct Truth {
  double lat, lon, heading, throttle, rudder;
};
Truth ulog_truth(double t) {
  const double north = 1.5 * std::cos(30.0 * kDeg) * t, east = 1.5 * std::sin(30.0 * kDeg) * t;
  return {41.5 + north / 111320.0, -71.3 + east / (111320.0 * std::cos(41.5 * kDeg)),
          std::fmod(30.0 + 20.0 * std::sin(2 * M_PI * t / 20.0) + 360.0, 360.0),
          0.6 + 0.2 * std::sin(2 * M_PI * t / 15.0), 0.5 * std::sin(2 * M_PI * t / 20.0 + 1.0)};
}

std::string ulog_fixture(const std::string& name) {
  const char* dir = std::getenv("JAIA_AIE_SOURCE_DIR");
  return std::string(dir != nullptr ? dir : JAIA_AIE_SOURCE_DIR_FALLBACK) + "/test/log/data/" +
         name;
}

std::string ulog_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// The rows of a ULog file, with each column's index by name.
struct ULogRows {
  std::vector<std::string> names, notes;
  std::vector<std::vector<double>> rows;
  log::ulog::Stats stats;
  std::vector<log::ulog::Subscription> topics;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < names.size(); ++c)
      if (names[c] == name) return static_cast<int>(c);
    return -1;
  }
};

ULogRows read_ulog(const std::string& path, const Config& config = default_config()) {
  log::LogInput input(path);
  auto source = log::open_ulog_source(input, config);
  ULogRows out{source->column_names(), source->notes(), {}, source->stats(), source->topics()};
  std::vector<double> cells;
  while (source->next(cells)) out.rows.push_back(cells);
  return out;
}

// Float fields (q, control, output, vel_m_s) carry 2^-24 relative error: a yaw from a float
// quaternion is within ~1e-7 rad (6e-6 deg), a percentage of a float within 1e-5 %; the old
// layout's int32 1e-7-degree positions are rounded to 5e-8 deg. Doubles are exact but for
// the writer's arithmetic (1e-12 deg).
void expect_fixture_values(const ULogRows& log, double position_tolerance_deg) {
  const int lat = log.column("lat_deg"), lon = log.column("lon_deg"),
            heading = log.column("heading_deg"), throttle = log.column("throttle_pct"),
            rudder = log.column("rudder_pct"), sog = log.column("sog_mps"),
            mode = log.column("gps_mode");
  ASSERT_EQ(log.names.front(), "time_us");
  ASSERT_TRUE(lat > 0 && lon > 0 && heading > 0 && throttle > 0 && rudder > 0 && sog > 0);
  int fixes = 0, headings = 0, commands = 0;
  double previous = -1;
  for (const auto& row : log.rows) {
    ASSERT_GT(row[0], previous);  // one row per time, in order
    previous = row[0];
    const double t = (row[0] - kUtcOfFirstSampleUs) * 1e-6;
    const Truth truth = ulog_truth(t);
    if (std::isfinite(row[static_cast<std::size_t>(lat)])) {
      ++fixes;  // instance 0 only: instance 1 is 0.001 deg away
      EXPECT_NEAR(row[static_cast<std::size_t>(lat)], truth.lat, position_tolerance_deg) << t;
      EXPECT_NEAR(row[static_cast<std::size_t>(lon)], truth.lon, position_tolerance_deg) << t;
      EXPECT_NEAR(row[static_cast<std::size_t>(sog)], 1.5, 1e-6);
      EXPECT_EQ(row[static_cast<std::size_t>(mode)], 3.0);  // fix_type 3
      EXPECT_NEAR(row[static_cast<std::size_t>(log.column("cog_deg"))], 30.0, 1e-5);
    }
    if (std::isfinite(row[static_cast<std::size_t>(heading)])) {
      ++headings;
      EXPECT_NEAR(row[static_cast<std::size_t>(heading)], truth.heading, 1e-4) << t;
    }
    if (std::isfinite(row[static_cast<std::size_t>(throttle)])) {
      ++commands;
      EXPECT_NEAR(row[static_cast<std::size_t>(throttle)], 100 * truth.throttle, 1e-4) << t;
      EXPECT_NEAR(row[static_cast<std::size_t>(rudder)], 100 * truth.rudder, 1e-4) << t;
    }
    const double t_us = std::round(row[0] - kUtcOfFirstSampleUs);  // whole µs
    EXPECT_FALSE(t_us >= 12.0e6 && t_us < 12.4e6) << "a sample inside the dropout at " << t;
  }
  EXPECT_EQ(fixes, kFixes);
  EXPECT_EQ(headings, kHeadings);
  EXPECT_EQ(commands, kFixes);
  EXPECT_EQ(log.stats.dropouts, 1);
  EXPECT_EQ(log.stats.dropout_ms, 400);
  EXPECT_FALSE(log.stats.truncated);
  EXPECT_EQ(log.stats.bad_data_messages, 0);
  EXPECT_EQ(log.stats.info.at("sys_name"), "PX4");
  ASSERT_EQ(log.stats.warnings.size(), 1u);
  EXPECT_EQ(log.stats.warnings[0].text, "a test warning");
}

TEST(ULog, NewLayoutGivesTheWritersFixesHeadingsAndCommands) {
  const ULogRows log = read_ulog(ulog_fixture("ulog_new.ulg"));
  expect_fixture_values(log, 1e-12);
  int gps_instances = 0;
  for (const auto& topic : log.topics)
    if (topic.topic == "sensor_gps") {
      ++gps_instances;
      EXPECT_EQ(topic.messages, kFixes);
    }
  EXPECT_EQ(gps_instances, 2);
}

TEST(ULog, OldLayoutsIntegerPositionsAndPwmOutputsGiveTheSame) {
  expect_fixture_values(read_ulog(ulog_fixture("ulog_old.ulg")), 5.1e-8);
}

TEST(ULog, TheConfiguredInstanceIsTheOneRead) {
  Config config = default_config();
  config.ulog.instance = 1;
  const ULogRows log = read_ulog(ulog_fixture("ulog_new.ulg"), config);
  const int lat = log.column("lat_deg");
  ASSERT_GT(lat, 0);
  EXPECT_EQ(log.column("heading_deg"), -1);  // vehicle_attitude has instance 0 only
  int fixes = 0;
  for (const auto& row : log.rows)
    if (std::isfinite(row[static_cast<std::size_t>(lat)])) {
      ++fixes;
      const double t = (row[0] - kUtcOfFirstSampleUs) * 1e-6;
      EXPECT_NEAR(row[static_cast<std::size_t>(lat)], ulog_truth(t).lat + 0.001, 1e-12);
    }
  EXPECT_EQ(fixes, kFixes);
}

TEST(ULog, TheLogReaderReplaysIt) {
  std::int64_t steps = 0;
  LogReadOptions quiet;
  quiet.warnings = false;
  const LogSummary summary = read_log_grid(
      ulog_fixture("ulog_new.ulg"), default_config(), [&steps](const GridStep&) { ++steps; },
      quiet);
  EXPECT_EQ(summary.format, "ulog");
  EXPECT_EQ(summary.fixes, kFixes);
  EXPECT_EQ(summary.headings, kHeadings);
  EXPECT_TRUE(summary.has_sog && summary.has_commands);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "sensor_gps[0].latitude_deg (deg)");
  // 29.8 s of samples at T = 0.546 s.
  EXPECT_GE(steps, 53);
  EXPECT_NEAR(summary.first_grid_time_s, 1.7e9, 1.0);
}

TEST(ULog, PwmNeutralSpanAndChannelsComeFromTheConfig) {
  // ulog_old's actuator_outputs: output[0] = 1500 + 500 throttle, output[1] = 1500 + 500 rudder.
  Config config =
      parse_config(nlohmann::json::parse(R"({"ulog": {"throttle_channel": 1, "rudder_channel": 0,
                                         "pwm_neutral_us": 1400, "pwm_span_us": 1000}})"),
                   "config.json");
  const ULogRows log = read_ulog(ulog_fixture("ulog_old.ulg"), config);
  const int throttle = log.column("throttle_pct"), rudder = log.column("rudder_pct");
  ASSERT_TRUE(throttle > 0 && rudder > 0);
  int commands = 0;
  for (const auto& row : log.rows) {
    if (!std::isfinite(row[static_cast<std::size_t>(throttle)])) continue;
    ++commands;
    const Truth truth = ulog_truth((row[0] - kUtcOfFirstSampleUs) * 1e-6);
    // Float PWM near 2000 us: 1.2e-4 us of round-off, 1.2e-5 % over a 1000 us span.
    EXPECT_NEAR(row[static_cast<std::size_t>(throttle)], 10.0 + 50.0 * truth.rudder, 1e-4);
    EXPECT_NEAR(row[static_cast<std::size_t>(rudder)], 10.0 + 50.0 * truth.throttle, 1e-4);
  }
  EXPECT_EQ(commands, kFixes);
  const auto error_of = [](const char* text) {
    try {
      parse_config(nlohmann::json::parse(text), "config.json");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"ulog": {"instance": 256}})").find("key 'ulog.instance'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"ulog": {"pwm_span_us": 0}})").find("key 'ulog.pwm_span_us'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"ulog": {"channel": 1}})").find("key 'ulog.channel': unknown key"),
            std::string::npos);
  // The effective configuration reads back.
  EXPECT_EQ(parse_config(to_json(config), "effective.json").ulog.pwm_span_us, 1000.0);
}

// ---- Bad files ----

std::string ulog_message(char type, const std::string& payload) {
  const auto size = static_cast<std::uint16_t>(payload.size());
  return std::string{static_cast<char>(size & 0xff), static_cast<char>(size >> 8), type} + payload;
}
const std::string kULogHeader("ULog\x01\x12\x35\x01\0\0\0\0\0\0\0\0", 16);

void expect_ulog_error(const std::string& bytes, const std::string& expected) {
  ScratchDir dir;
  const std::string path = dir.write("bad.ulg", bytes);
  try {
    read_ulog(path);
    ADD_FAILURE() << "no error, expected: " << expected;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

TEST(ULog, AnIncompatibleFlagBitIsRefusedWithItsOffset) {
  std::string bytes = ulog_bytes(ulog_fixture("ulog_new.ulg"));
  bytes[16 + 3 + 8] = 0x02;  // incompat_flags[0] bit 1: unknown
  expect_ulog_error(bytes, "bad.ulg: byte 27: incompatible flag bits 02 00");
  bytes[16 + 3 + 8] = 0;
  bytes[16 + 3 + 15] = 0x80;
  expect_ulog_error(bytes, "incompatible flag bits 00 00 00 00 00 00 00 80");
}

TEST(ULog, DeclaredSizesBeyondAMessageAreRefusedBeforeAnythingIsAllocated) {
  expect_ulog_error(kULogHeader.substr(0, 12), "byte 0: a ULog file is at least 16 bytes");
  // 60000 * 60000 bytes of a nested array: refused by size, not by allocating it.
  expect_ulog_error(kULogHeader + ulog_message('F', "big_s:uint8_t[60000] x;") +
                        ulog_message('F', "topic:uint64_t timestamp;big_s[60000] y;") +
                        ulog_message('A', std::string("\0\0\0topic", 8)),
                    "larger than a message can be");
  expect_ulog_error(kULogHeader + ulog_message('F', "loop_s:uint64_t timestamp;loop_s x;") +
                        ulog_message('A', std::string("\0\0\0loop_s", 9)),
                    "nests more than 16 levels");
  expect_ulog_error(kULogHeader + ulog_message('F', "no colon"), "byte 16: format message");
  expect_ulog_error(kULogHeader + ulog_message('A', std::string("\0\0\0absent", 9)),
                    "subscription to 'absent', which has no format message");
}

TEST(ULog, ATruncatedFileIsReadUpToItsLastCompleteMessage) {
  const std::string bytes = ulog_bytes(ulog_fixture("ulog_new.ulg"));
  ScratchDir dir;
  const ULogRows log = read_ulog(dir.write("cut.ulg", bytes.substr(0, bytes.size() - 20)));
  EXPECT_TRUE(log.stats.truncated);
  EXPECT_NE(log.notes.back().find("truncated"), std::string::npos);
  EXPECT_GE(log.rows.size(), 290u);
}

TEST(ULog, ACorruptMessageHeaderIsSkippedToTheNextSync) {
  std::string bytes = ulog_bytes(ulog_fixture("ulog_new.ulg"));
  const std::size_t sync = bytes.find("\x2F\x73\x13\x20\x25\x0C\xBB\x12");
  ASSERT_NE(sync, std::string::npos);
  // Zero 60 bytes some messages before the sync (after the dropout): a type-0 header.
  std::fill(bytes.begin() + static_cast<long>(sync) - 400,
            bytes.begin() + static_cast<long>(sync) - 340, '\0');
  ScratchDir dir;
  const ULogRows log = read_ulog(dir.write("corrupt.ulg", bytes));
  EXPECT_GT(log.stats.corrupt_bytes, 0);
  bool noted = false;
  for (const auto& note : log.notes) noted |= note.find("corrupt data") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_GT(log.rows.size(), 250u);  // the rest of the file is read
}

}  // namespace
}  // namespace jaia_aie::test

namespace jaia_aie::test {
namespace {

std::string ulog_attitude(std::uint64_t t_us, double yaw_deg) {
  const float half = static_cast<float>(yaw_deg * kDeg / 2.0);
  const float q[4] = {std::cos(half), 0.0f, 0.0f, std::sin(half)};
  std::string payload(2, '\0');  // msg_id 0
  payload.append(reinterpret_cast<const char*>(&t_us), 8);
  payload.append(reinterpret_cast<const char*>(q), sizeof q);
  return ulog_message('D', payload);
}

TEST(ULog, ATopicsMessagesOutOfOrderAreSortedByTime) {
  // Written by hand: a layout with trailing padding that the data leaves out, and two messages
  // in reverse time order.
  const std::string bytes =
      kULogHeader +
      ulog_message('F', "vehicle_attitude:uint64_t timestamp;float[4] q;uint8_t[4] _padding0;") +
      ulog_message('A', std::string("\0\0\0vehicle_attitude", 19)) + ulog_attitude(2000000, 90.0) +
      ulog_attitude(1000000, 10.0);
  ScratchDir dir;
  const ULogRows log = read_ulog(dir.write("unsorted.ulg", bytes));
  ASSERT_EQ(log.rows.size(), 2u);
  const auto heading = static_cast<std::size_t>(log.column("heading_deg"));
  EXPECT_EQ(log.column("lat_deg"), 1);  // no GPS topic: empty position columns
  EXPECT_EQ(log.rows[0][0], 1e6);       // no GPS time: µs since boot
  EXPECT_NEAR(log.rows[0][heading], 10.0, 1e-5);
  EXPECT_EQ(log.rows[1][0], 2e6);
  EXPECT_NEAR(log.rows[1][heading], 90.0, 1e-5);
  EXPECT_EQ(log.stats.bad_data_messages, 0);
}

TEST(ULog, AppendedDataIsReadFromItsOffsetAsTheFlagBitsSay) {
  // The logger was cut off inside a message (it declares 100 bytes, 10 follow), then data was
  // appended at the offset the flag bits give: the cut message is dropped, the appended read.
  const std::string definitions =
      ulog_message('F', "vehicle_attitude:uint64_t timestamp;float[4] q;") +
      ulog_message('A', std::string("\0\0\0vehicle_attitude", 19)) + ulog_attitude(1000000, 10.0);
  const std::string cut = std::string("\x64\x00", 2) + "D" + std::string(10, '\x55');
  std::string flags(40, '\0');
  flags[8] = 1;  // incompat_flags[0] bit 0: data appended
  const std::uint64_t appended = kULogHeader.size() + 43 + definitions.size() + cut.size();
  std::memcpy(&flags[16], &appended, sizeof appended);
  const std::string bytes =
      kULogHeader + ulog_message('B', flags) + definitions + cut + ulog_attitude(2000000, 90.0);
  ScratchDir dir;
  const ULogRows log = read_ulog(dir.write("appended.ulg", bytes));
  EXPECT_TRUE(log.stats.appended);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[1][0], 2e6);
  EXPECT_NEAR(log.rows[1][static_cast<std::size_t>(log.column("heading_deg"))], 90.0, 1e-5);
  EXPECT_EQ(log.stats.corrupt_bytes + log.stats.bad_data_messages + log.stats.unknown_messages, 0);
  EXPECT_FALSE(log.stats.truncated);
}

// The output roles from the parameters (log/ulog_roles.hpp), as PX4 defines them: the fixtures
// of python/tests check them end to end against pyulog; here each rule and the override.
TEST(ULogRoles, TheLogsParametersGiveTheRolesUnlessTheConfigNamesAChannel) {
  using log::ulog_output_roles;
  ULogConfig defaults;
  const log::ULogRoles none = ulog_output_roles({}, defaults, true);
  EXPECT_FALSE(none.skid);
  EXPECT_EQ(none.throttle, 0);
  EXPECT_EQ(none.rudder, 1);  // actuator_outputs' default rudder
  EXPECT_EQ(ulog_output_roles({}, defaults, false).rudder, 0);

  const log::ULogRoles differential = ulog_output_roles({{"CA_AIRFRAME", 6}}, defaults, false);
  EXPECT_TRUE(differential.skid);
  EXPECT_EQ(differential.left, 0);
  EXPECT_EQ(differential.right, 1);
  EXPECT_FALSE(ulog_output_roles({{"CA_AIRFRAME", 5}}, defaults, false).skid);

  // PWM: motor 1 (101) on MAIN4, servo 1 (201) on MAIN2; with the differential geometry, motor 2
  // (102) on MAIN7 makes MAIN4 and MAIN7 a left/right pair.
  const std::map<std::string, double> pwm = {
      {"PWM_MAIN_FUNC2", 201}, {"PWM_MAIN_FUNC4", 101}, {"PWM_MAIN_FUNC7", 102}};
  const log::ULogRoles ackermann = ulog_output_roles(pwm, defaults, true);
  EXPECT_FALSE(ackermann.skid);
  EXPECT_EQ(ackermann.throttle, 3);
  EXPECT_EQ(ackermann.rudder, 1);
  std::map<std::string, double> skid = pwm;
  skid["CA_AIRFRAME"] = 6;
  const log::ULogRoles pair = ulog_output_roles(skid, defaults, true);
  EXPECT_TRUE(pair.skid);
  EXPECT_EQ(pair.left, 3);
  EXPECT_EQ(pair.right, 6);

  ULogConfig configured;
  configured.rudder_channel = 5;
  const log::ULogRoles overridden = ulog_output_roles(skid, configured, true);
  EXPECT_FALSE(overridden.skid);
  EXPECT_EQ(overridden.throttle, 0);
  EXPECT_EQ(overridden.rudder, 5);
  EXPECT_NE(overridden.why.find("configuration"), std::string::npos);
}

}  // namespace
}  // namespace jaia_aie::test
