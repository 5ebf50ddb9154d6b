// The log reader (src/log/) on hand-made logs: the time columns, missing cells, JDV and mapped
// column names, and the errors (FILE:LINE:COLUMN and what was expected).
#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "log/log_reader.hpp"
#include "log_reader_testing.hpp"

namespace jaia_aie::test {
namespace {

TEST(Grid, TimeInMicrosecondsAndSecondsGiveTheSameGrid) {
  const std::string seconds_log = interleaved_log(5.0);
  // The same rows with time_us = 1.7e15 µs + t.
  std::string us_log = "time_us" + seconds_log.substr(seconds_log.find(','));
  std::string converted;
  std::size_t start = 0;
  bool header = true;
  while (start < us_log.size()) {
    const std::size_t end = us_log.find('\n', start);
    std::string line = us_log.substr(start, end - start);
    if (!header) {
      const std::size_t comma = line.find(',');
      const double t = std::stod(line.substr(0, comma));
      line = std::to_string(1700000000000000LL + std::llround(t * 1e6)) + line.substr(comma);
    }
    header = false;
    converted += line + "\n";
    start = end + 1;
  }
  ScratchDir dir;
  LogSummary s_summary, us_summary;
  const auto a = read_grid(dir.write("s.csv", seconds_log), default_config(), &s_summary);
  const auto b = read_grid(dir.write("us.csv", converted), default_config(), &us_summary);
  EXPECT_EQ(us_summary.time_column, "time_us");
  EXPECT_NEAR(us_summary.first_grid_time_s, 1.7e9, 1e-6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].t_s, b[i].t_s, 1e-12);
    EXPECT_NEAR(a[i].north_meas_m, b[i].north_meas_m, kPositionTolerance);
    EXPECT_NEAR(a[i].heading_meas_rad, b[i].heading_meas_rad, kAngleTolerance);
  }
}

TEST(Grid, MissingCellsOfEveryKindAreNoSample) {
  // Rows at 0.5 s; the fix at 1.0 and the heading at 1.5 are missing in four spellings; the
  // values there come from interpolating the neighbours.
  const auto p = [](double north) {
    const auto [lat, lon] = geodetic(kLat0, kLon0, north, 0.0);
    return fixed(lat) + "," + fixed(lon);
  };
  const std::string log =
      "time_s,lat_deg,lon_deg,heading_deg,sog_mps\n"
      "0," +
      p(0.0) +
      ",10,1\n"
      "0.5," +
      p(0.5) +
      ",20,\n"
      "1.0,,nan,30,NaN\n"
      "1.5,NaN,null,null,null\n"
      "2.0,null,," +
      "50,nan\n"
      "2.5," +
      p(2.5) +
      ",NULL,1\n"
      "3.0," +
      p(3.0) + ",70,1\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  const auto steps = read_grid(dir.write("missing.csv", log), config);
  ASSERT_EQ(steps.size(), 7u);
  for (const GridStep& g : steps) {
    EXPECT_NEAR(g.north_meas_m, g.t_s, kPositionTolerance) << g.k;  // bracket 0.5..2.5 = 2 s
    EXPECT_NEAR(g.heading_meas_rad, (10.0 + 20.0 * g.t_s) * kDeg, kAngleTolerance) << g.k;
  }
  EXPECT_TRUE(std::isnan(steps[1].sog_mps));  // bracket 0..2.5 exceeds max_gap_s = 2
}

TEST(Grid, JdvExportColumnNamesAreRecognised) {
  const auto [lat1, lon1] = geodetic(kLat0, kLon0, 1.0, 0.0);
  const auto [lat2, lon2] = geodetic(kLat0, kLon0, 2.0, 0.0);
  const std::string header =
      "Time,_utime_,jaiabot::bot_status/BotStatus/location/lat,"
      "jaiabot::bot_status/BotStatus/location/lon,"
      "frontseat::node_status/NodeStatus/global_fix/lat,"
      "frontseat::node_status/NodeStatus/global_fix/lon,"
      "jaiabot::imu/IMUData/euler_angles/heading,frontseat::node_status/NodeStatus/pose/heading,"
      "frontseat::node_status/NodeStatus/speed/over_ground,"
      "jaiabot::low_control/LowControl/control_surfaces/motor,"
      "jaiabot::low_control/LowControl/control_surfaces/rudder,jaiabot::bot_status/BotStatus/"
      "mission_state\n";
  const std::string log = header + "2024-06-01 12:00:00,1717243200000000,1,1," + fixed(kLat0) +
                          "," + fixed(kLon0) + ",300,20,1.0,30,-5,IN_MISSION__UNDERWAY\n" +
                          "2024-06-01 12:00:01,1717243201000000,null,null," + fixed(lat1) + "," +
                          fixed(lon1) + ",310,30,1.0,null,null,IN_MISSION__UNDERWAY\n" +
                          "2024-06-01 12:00:02,1717243202000000,null,null," + fixed(lat2) + "," +
                          fixed(lon2) + ",320,40,1.0,40,5,IN_MISSION__UNDERWAY\n";
  Config config = default_config();
  config.step_s = 0.5;
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("jdv.csv", log), config, &summary);
  EXPECT_EQ(summary.format, "jdv");
  EXPECT_EQ(summary.time_column, "time_us");
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "frontseat::node_status/NodeStatus/global_fix/lat");
  EXPECT_EQ(summary.columns_used.at("heading_deg"),
            "frontseat::node_status/NodeStatus/pose/heading");  // true, not the IMU's magnetic
  EXPECT_EQ(summary.columns_used.at("sog_mps"),
            "frontseat::node_status/NodeStatus/speed/over_ground");
  EXPECT_EQ(summary.columns_used.at("throttle_pct"),
            "jaiabot::low_control/LowControl/control_surfaces/motor");
  EXPECT_EQ(summary.columns_ignored.size(), 5u);  // Time, BotStatus lat/lon, IMU, mission_state
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_NE(summary.warnings.back().find("sample-and-hold"), std::string::npos);
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_NEAR(steps[2].north_meas_m, 1.0, kPositionTolerance);
  EXPECT_NEAR(steps[3].heading_meas_rad, 35.0 * kDeg, kAngleTolerance);
  EXPECT_DOUBLE_EQ(steps[3].throttle_pct, 30.0);  // sample-and-hold over the null
  EXPECT_DOUBLE_EQ(steps[4].throttle_pct, 40.0);
  EXPECT_DOUBLE_EQ(steps[3].rudder_pct, -5.0);
}

TEST(Grid, JdvBotStatusLocationIsUsedWhenItIsTheOnlyFix) {
  const std::string log =
      "Time,_utime_,jaiabot::bot_status/BotStatus/location/lat,"
      "jaiabot::bot_status/BotStatus/location/lon,jaiabot::bot_status/BotStatus/attitude/heading\n"
      "a,1000000,42,-71,10\nb,2000000,42,-71,20\n";
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("jdv.csv", log), default_config(), &summary);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "jaiabot::bot_status/BotStatus/location/lat");
  EXPECT_EQ(summary.columns_used.at("heading_deg"),
            "jaiabot::bot_status/BotStatus/attitude/heading");
  EXPECT_EQ(steps.size(), 2u);
}

TEST(Grid, UserColumnMappingIsApplied) {
  const std::string log = "t,Latitude,Longitude,Hdg,lat_deg\n0,42,-71,10,0\n1,42.00001,-71,20,0\n";
  Config config = default_config();
  config.step_s = 1.0;
  config.columns = {
      {"time_s", "t"}, {"lat_deg", "Latitude"}, {"lon_deg", "Longitude"}, {"heading_deg", "Hdg"}};
  ScratchDir dir;
  LogSummary summary;
  const auto steps = read_grid(dir.write("mapped.csv", log), config, &summary);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), "Latitude");  // the mapping beats the native name
  ASSERT_EQ(summary.columns_ignored.size(), 1u);
  EXPECT_EQ(summary.columns_ignored[0], "lat_deg");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(steps[1].north_meas_m, 1.1107, 1e-3);  // 1e-5 degree of latitude at 42° N

  config.columns["heading_deg"] = "Heading";
  try {
    read_grid(dir.write("mapped.csv", log), config);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("mapped.csv:1: config.columns maps 'heading_deg' to "
                        "column 'Heading'"),
              std::string::npos)
        << error.what();
  }
}

TEST(Grid, UnknownColumnsAreListedOnceAndStdinNameIsReadable) {
  ScratchDir dir;
  LogSummary summary;
  read_grid(dir.write("u.csv", "time_s,foo,lat_deg,lon_deg,heading_deg,bar\n0,1,42,-71,0,2\n"),
            default_config(), &summary);
  ASSERT_EQ(summary.warnings.size(), 1u);
  EXPECT_NE(summary.warnings[0].find("foo, bar"), std::string::npos) << summary.warnings[0];
}

// ---- Errors: FILE:LINE:COLUMN (column = 1-based character where the cell begins; past the
// line's end for a missing cell) and what was expected (common/csv.hpp) ----

void expect_error(const std::string& name, const std::string& log, const std::string& expected,
                  const Config& config = default_config()) {
  ScratchDir dir;
  const std::string path = dir.write(name, log);
  try {
    read_grid(path, config);
    ADD_FAILURE() << "expected InputError for " << name;
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path + expected, 0), 0u)
        << error.what() << "\n  expected to start with " << path + expected;
  }
}

TEST(GridErrors, NameFileLineColumnAndWhatWasExpected) {
  const std::string header = "time_s,lat_deg,lon_deg,heading_deg\n";
  expect_error(
      "number.csv", header + "0,42,-71,0\n1,4x2,-71,0\n",
      ":3:3: column 'lat_deg': expected a finite number (or an empty/nan/null/na cell), got "
      "'4x2'");
  expect_error(
      "inf.csv", header + "0,42,-71,inf\n",
      ":2:10: column 'heading_deg': expected a finite number (or an empty/nan/null/na cell), "
      "got 'inf'");
  expect_error("required.csv", "time_s,lat_deg,heading_deg\n0,42,0\n",
               ":1: missing required column: expected 'lon_deg'");
  expect_error("notime.csv", "lat_deg,lon_deg,heading_deg\n42,-71,0\n",
               ":1: missing required column: expected 'time_s'");
  expect_error("backwards.csv", header + "0,42,-71,0\n1,42,-71,0\n1,42,-71,0\n0.5,42,-71,0\n",
               ":5:1: time goes backwards: 0.5 after 1");
  expect_error("backwards_us.csv",
               "time_us,lat_deg,lon_deg,heading_deg\n2000000,42,-71,0\n1000000,42,-71,0\n",
               ":3:1: time goes backwards: 1000000 after 2000000");
  expect_error("lat.csv", header + "0,42,-71,0\n1,90.5,-71,0\n",
               ":3:3: column 'lat_deg': 90.5 is outside the plausible range -90..90 deg");
  expect_error("lon.csv", header + "0,42,-181,0\n",
               ":2:6: column 'lon_deg': -181 is outside the plausible range -180..180 deg");
  expect_error("nofix.csv", header + "0,,,0\n1,null,nan,0\n", ":3: no usable fix in the log");
  expect_error("noheading.csv", header + "0,42,-71,\n", ":2: no heading in the log");
  expect_error("ragged_long.csv", header + "0,42,-71,0\n1,42,-71,0,5\n",
               ":3:12: expected 4 fields as in the header, found more");
  expect_error("ragged_short.csv", header + "0,42,-71\n",
               ":2:9: expected 4 fields as in the header, found 3");
  expect_error("missing_time.csv", header + "0,42,-71,0\n,42,-71,0\n",
               ":3:1: expected a time in column 'time_s'");
  expect_error("empty.csv", "", ":1: empty log");
  Config sog = default_config();
  sog.surge.measurement = SurgeMeasurement::kSog;
  expect_error("sog.csv", header + "0,42,-71,0\n",
               ":1: surge.measurement is \"sog\" but the log has no speed over ground column", sog);
}

// The elapsed time overflowed std::int64_t (undefined behaviour; UBSan in fuzz_log_reader).
TEST(GridErrors, TimeUsSpanBeyondInt64IsAnInputError) {
  expect_error("us_overflow.csv",
               "time_us,lat_deg,lon_deg,heading_deg\n-9000000000000000000,42,-71,10\n"
               "9000000000000000000,42,-71,10\n",
               // The range check (log/schema.hpp, ±1e18 us) now stops the first row, so no
               // difference of two times can overflow (the fuzz finding's regression input).
               ":2:1: column 'time_us': -9e+18 is outside the plausible range");
}

TEST(GridErrors, MissingFileIsAnInputError) {
  EXPECT_THROW(read_grid("/nonexistent/log.csv", default_config()), InputError);
}

}  // namespace
}  // namespace jaia_aie::test
