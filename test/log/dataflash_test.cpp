// The DataFlash reader (log/dataflash_*) on logs written here (test/support/dataflash_writer.hpp):
// fields decoded as the file's FMT declares them, the GPS clock, the channel roles from PARM or
// the configuration, and damaged files counted and skipped. pymavlink's reading of the same
// kind of file is compared in python/tests/test_dataflash.py.
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/errors.hpp"
#include "dataflash_writer.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

using Types = DataFlashTypes;
using Row = std::array<double, log::kFieldCount>;

constexpr double kLat0 = 42.0, kLon0 = -71.0;
constexpr int kWeek = 2350;
constexpr double kMs0 = 302400000.0, kBootUs0 = 20e6;
// UTC = GPS epoch (1980-01-06, 315964800 s after 1970) + week and time of week − 18 leap s.
constexpr long long kUtcUsAtBoot0 =
    (315964800LL + kWeek * 604800LL - 18) * 1000000LL + static_cast<long long>(kMs0) * 1000;

/// Servo 1 ground steering, servo 3 throttle (trim 1500, 1100..1900); `seconds` of a boat going
/// north at 1 m/s: ATT and RCOU at 10 Hz, GPS at 5 Hz stamped 40 ms before the ATT ahead of it.
DataFlashWriter boat(double seconds, bool roles = true, const std::string& att = "QccccCCCCB") {
  DataFlashWriter w;
  define_boat_types(w, att);
  if (roles) {
    w.write(Types::kParm, {kBootUs0 - 1000, 26, 0}, {"SERVO1_FUNCTION"});
    w.write(Types::kParm, {kBootUs0 - 1000, 70, 0}, {"SERVO3_FUNCTION"});
  }
  for (int k = 0; k < static_cast<int>(seconds * 10); ++k) {
    const double t_us = kBootUs0 + k * 1e5;
    w.write(Types::kAtt, {t_us, 0, 0, 0, 0, 0, 123.25, 0, 0, 1});
    w.write(Types::kRcou, {t_us + 2000, 1300, 1500, 1700});
    if (k % 2 == 1) {
      const double gps_us = t_us - 40000;
      const auto [lat, lon] = geodetic(kLat0, kLon0, 1e-6 * (gps_us - kBootUs0), 0.0);
      w.write(Types::kGps, {gps_us, 0, 3, kMs0 + (gps_us - kBootUs0) / 1000, kWeek, 10, 0.8, lat,
                            lon, 5, 1.0, 0.5, 0, 0, 1});
    }
  }
  return w;
}

struct Read {
  LogSummary summary;
  std::vector<Row> rows;
  std::size_t steps = 0;
};

Read read(const ScratchDir& dir, const std::string& data, const Config& config = default_config()) {
  Read out;
  LogReadOptions options;
  options.warnings = false;
  options.allow_no_grid = true;
  options.on_row = [&out](const Row& row) { out.rows.push_back(row); };
  out.summary = read_log_grid(
      dir.write("log.bin", data), config, [&out](const GridStep&) { ++out.steps; }, options);
  return out;
}

std::vector<Row> with(const std::vector<Row>& rows, int field) {
  std::vector<Row> out;
  for (const Row& row : rows)
    if (std::isfinite(row[static_cast<std::size_t>(field)])) out.push_back(row);
  return out;
}

TEST(DataFlash, DecodesTheDeclaredFieldsOnTheGpsClock) {
  ScratchDir dir;
  const Read r = read(dir, boat(10).data());
  EXPECT_EQ(r.summary.format, "dataflash");
  EXPECT_EQ(r.summary.fixes, 50);
  EXPECT_EQ(r.summary.headings, 100);
  EXPECT_GT(r.steps, 10u);
  EXPECT_TRUE(r.summary.format_counts.empty());
  const std::vector<Row> fixes = with(r.rows, log::kLat);
  ASSERT_EQ(fixes.size(), 50u);
  // First fix: boot time 20.06 s, GPS time of week kMs0 + 60 ms; exact integer microseconds.
  EXPECT_EQ(static_cast<long long>(fixes[0][log::kTimeUs]), kUtcUsAtBoot0 + 60000);
  const auto [lat, lon] = geodetic(kLat0, kLon0, 0.06, 0.0);
  EXPECT_EQ(fixes[0][log::kLat], std::round(lat * 1e7) / 1e7);  // L: int32 degrees × 1e7
  EXPECT_EQ(fixes[0][log::kLon], std::round(lon * 1e7) / 1e7);
  EXPECT_EQ(fixes[0][log::kHdop], 0.8);  // C: uint16 × 100
  EXPECT_EQ(fixes[0][log::kGpsMode], 3.0);
  EXPECT_EQ(fixes[0][log::kSog], 1.0);
  EXPECT_EQ(with(r.rows, log::kHeading)[0][log::kHeading], 123.25);  // C: centidegrees
  // Steering 1300 µs: 200 below the trim of a 400 µs span, −50 %; throttle 1700: +50 %.
  const std::vector<Row> commands = with(r.rows, log::kThrottle);
  ASSERT_EQ(commands.size(), 100u);
  EXPECT_EQ(commands[0][log::kThrottle], 50.0);
  EXPECT_EQ(commands[0][log::kRudder], -50.0);
  for (std::size_t i = 1; i < r.rows.size(); ++i)  // GPS stamped before the ATT ahead of it
    ASSERT_LE(r.rows[i - 1][log::kTimeUs], r.rows[i][log::kTimeUs]) << i;
}

TEST(DataFlash, TakesTheFieldTypesFromTheFileNotAFixedLayout) {
  ScratchDir dir;
  const Read r = read(dir, boat(2, true, "QffffffffB").data());  // ATT in float degrees
  EXPECT_EQ(with(r.rows, log::kHeading).at(0)[log::kHeading], 123.25);
}

TEST(DataFlash, HeadingFromAhr2OrTheCompassWhenConfigured) {
  ScratchDir dir;
  DataFlashWriter w = boat(2);
  w.define(141, "AHR2", "QccCfLLffff", "TimeUS,Roll,Pitch,Yaw,Alt,Lat,Lng,Q1,Q2,Q3,Q4");
  w.define(142, "MAG", "QBhhhhhhhhhBI",
           "TimeUS,I,MagX,MagY,MagZ,OfsX,OfsY,OfsZ,MOX,MOY,MOZ,Health,S");
  w.write(141, {kBootUs0 + 2.0e6, 0, 0, 200.5});
  w.write(142, {kBootUs0 + 2.0e6, 0, 100, -100});  // atan2(100, 100): 45° magnetic
  w.write(142, {kBootUs0 + 2.0e6, 1, 100, 100});   // the second compass: ignored
  Config config = default_config();
  config.dataflash.heading = DataFlashHeading::kAhr2;
  std::vector<Row> headings = with(read(dir, w.data(), config).rows, log::kHeading);
  ASSERT_EQ(headings.size(), 1u);  // ATT is not read then
  EXPECT_EQ(headings[0][log::kHeading], 200.5);
  config.dataflash.heading = DataFlashHeading::kMag;
  config.dataflash.magnetic_declination_deg = 5.0;
  headings = with(read(dir, w.data(), config).rows, log::kHeading);
  ASSERT_EQ(headings.size(), 1u);
  EXPECT_NEAR(headings[0][log::kHeading], 50.0, 1e-12);  // a few ulps of atan2 in degrees
}

TEST(DataFlash, ChannelRolesFromTheConfigurationWhenTheLogHasNone) {
  ScratchDir dir;
  EXPECT_TRUE(with(read(dir, boat(2, false).data()).rows, log::kThrottle).empty());
  Config config = default_config();
  config.dataflash.channels.throttle = 3;
  config.dataflash.channels.steering = 1;
  const Read r = read(dir, boat(2, false).data(), config);
  ASSERT_FALSE(with(r.rows, log::kThrottle).empty());
  EXPECT_EQ(with(r.rows, log::kThrottle)[0][log::kRudder], -50.0);
  EXPECT_EQ(r.summary.columns_used.at("throttle_pct"), "RCOU.C3");
}

TEST(DataFlash, DamagedBytesAreSkippedToTheNextMessage) {
  ScratchDir dir;
  const std::size_t clean_rows = read(dir, boat(4).data()).rows.size();
  DataFlashWriter w = boat(2);
  w.bytes(std::string("junk\0\xA3", 6));  // a lone A3 is not a sync
  DataFlashWriter rest = boat(4);         // the same messages again after the junk
  w.bytes(rest.data().substr(boat(2).data().size()));
  const Read r = read(dir, w.data());
  EXPECT_EQ(r.rows.size(), clean_rows);
  EXPECT_EQ(r.summary.format_counts.at("lost_sync"), 1);
  EXPECT_EQ(r.summary.format_counts.at("bytes_skipped"), 6);
  ASSERT_EQ(r.summary.warnings.size(), 1u);
  EXPECT_NE(r.summary.warnings[0].find("skipped to the next A3 95 (6 bytes)"), std::string::npos);
}

TEST(DataFlash, UndeclaredTypesAndBadFormatsAreCounted) {
  ScratchDir dir;
  DataFlashWriter w = boat(2);
  const std::size_t clean_rows = read(dir, w.data()).rows.size();
  w.bytes(
      std::string("\xA3\x95\x07"
                  "0123456789",
                  13));                    // type 7: never declared
  w.define(140, "BAD", "QH", "TimeUS,X");  // length 13 is declared correctly...
  std::string data = w.data();
  data[data.size() - 89 + 4] = 20;  // ...then made to disagree with its "QH" (3 + 10 bytes)
  data += std::string("\xA3\x95\x8C", 3) + std::string(10, '\0');  // a message of type 140
  const Read r = read(dir, data);
  EXPECT_EQ(r.rows.size(), clean_rows);
  EXPECT_EQ(r.summary.format_counts.at("bad_format"), 1);
  EXPECT_EQ(r.summary.format_counts.at("unknown_type"), 2);
}

TEST(DataFlash, ATruncatedLastMessageIsCounted) {
  ScratchDir dir;
  const std::string data = boat(2).data();
  const Read whole = read(dir, data);
  const Read cut = read(dir, data.substr(0, data.size() - 5));
  EXPECT_EQ(cut.rows.size() + 1, whole.rows.size());
  EXPECT_EQ(cut.summary.format_counts.at("truncated_bytes"), 51 - 5);  // a GPS message is 51 bytes
}

TEST(DataFlash, AMessageFarBehindTheOthersIsDropped) {
  ScratchDir dir;
  DataFlashWriter w = boat(3);
  w.write(Types::kAtt, {kBootUs0 + 0.5e6, 0, 0, 0, 0, 0, 10.0, 0, 0, 1});   // 2.4 s late
  w.write(Types::kAtt, {kBootUs0 + 2.95e6, 0, 0, 0, 0, 0, 11.0, 0, 0, 1});  // within the window
  const Read r = read(dir, w.data());
  EXPECT_EQ(r.summary.format_counts.at("out_of_order"), 1);
  EXPECT_EQ(r.summary.headings, 31);
}

TEST(DataFlash, WithoutAGpsTimeTheBootClockIsKeptAndSaid) {
  ScratchDir dir;
  DataFlashWriter w;
  define_boat_types(w);
  for (int k = 0; k < 5; ++k) w.write(Types::kAtt, {kBootUs0 + k * 1e5, 0, 0, 0, 0, 0, 1, 0, 0, 1});
  const Read r = read(dir, w.data());
  EXPECT_EQ(static_cast<long long>(r.rows.at(0)[log::kTimeUs]), 20000000);
  EXPECT_EQ(r.steps, 0u);
  EXPECT_NE(r.summary.warnings.at(0).find("boot clock"), std::string::npos);
  LogReadOptions strict;
  strict.warnings = false;
  EXPECT_THROW(read_log_grid(
                   dir.file("log.bin"), default_config(), [](const GridStep&) {}, strict),
               InputError);
}

TEST(DataFlash, FromStandardInputTheGpsClockIsFoundOnTheWay) {
  ScratchDir dir;
  const Read from_file = read(dir, boat(4).data());
  ASSERT_NE(std::freopen(dir.file("log.bin").c_str(), "rb", stdin), nullptr);
  std::vector<Row> rows;  // standard input is read once: no look-ahead, rows wait for the clock
  LogReadOptions options;
  options.warnings = false;
  options.on_row = [&rows](const Row& row) { rows.push_back(row); };
  read_log_grid(
      "-", default_config(), [](const GridStep&) {}, options);
  ASSERT_EQ(rows.size(), from_file.rows.size());
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const int field : {log::kTimeUs, log::kLat, log::kHeading, log::kThrottle})
      ASSERT_TRUE(same(rows[i][static_cast<std::size_t>(field)],
                       from_file.rows[i][static_cast<std::size_t>(field)]))
          << i << " " << field;
}

TEST(DataFlash, ConfigurationBlockIsCheckedAndReadsBack) {
  auto error_of = [](const char* text) {
    try {
      parse_config(nlohmann::json::parse(text), "config.json");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"dataflash": {"heading": "mag"}})")
                .find("key 'dataflash.magnetic_declination_deg': the MAG heading is magnetic"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dataflash": {"heading": "compass"}})").find("key 'dataflash.heading'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dataflash": {"channels": {"throttle": 15}}})")
                .find("key 'dataflash.channels.throttle'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dataflash": {"channels": {"throttle_left": 1}}})")
                .find("skid steer needs both"),
            std::string::npos);
  const Config config = parse_config(
      nlohmann::json::parse(R"({"dataflash": {"heading": "ahr2", "channels": {"steering": 2}}})"),
      "config.json");
  EXPECT_EQ(config.dataflash.heading, DataFlashHeading::kAhr2);
  EXPECT_EQ(config.dataflash.channels.steering, 2);
  EXPECT_EQ(to_json(parse_config(to_json(config), "effective.json")), to_json(config));
}

}  // namespace
}  // namespace jaia_aie::test
