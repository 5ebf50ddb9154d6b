// A CSV log in its own units and with its own commands (config "units", "commands",
// "drop_repeated_fixes"), the messages that lead a user to those keys, and the plausibility
// checks (log/plausibility.cpp) on logs that are well-formed but in the wrong unit. Fixtures are
// written here: a boat turning slowly at 2 m/s, 10 Hz rows, a fix on every other row.
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "common/errors.hpp"
#include "log/plausibility.hpp"
#include "log_reader_testing.hpp"

namespace jaia_aie::test {
namespace {

constexpr double kSpeed = 2.0;

/// The boat's state at row i (t = 0.1 i): heading 40 + 3 t degrees, position integrated by the
/// midpoint rule (the same numbers for every layout, which is all the comparisons need).
struct Turning {
  std::vector<double> t, north, east, heading_deg;
  explicit Turning(int rows) {
    double n = 0.0, e = 0.0;
    for (int i = 0; i < rows; ++i) {
      const double ti = 0.1 * i, psi = 40.0 + 3.0 * ti;
      t.push_back(ti);
      north.push_back(n);
      east.push_back(e);
      heading_deg.push_back(psi);
      const double mid = (psi + 1.5 * 0.1) * kDeg;
      n += kSpeed * 0.1 * std::cos(mid);
      e += kSpeed * 0.1 * std::sin(mid);
    }
  }
};

/// The throttle and rudder commands at row i, in %.
double throttle_at(int i) { return 20.0 + 40.0 * std::sin(0.05 * i); }
double rudder_at(int i) { return 30.0 * std::cos(0.07 * i); }

struct Layout {
  std::string header = "time_s,lat_deg,lon_deg,heading_deg,sog_mps";
  std::function<std::string(double)> time = [](double t) { return fixed(t, 3); };
  double heading_scale = 1.0;  // logged heading = degrees × this
  double sog_scale = 1.0;      // logged SOG = m/s × this
  double fixes_until_s = 1e9;  // no fix after this time
  bool hold_fixes = false;     // rows between fixes repeat the last fix (a 10 Hz table of 5 Hz)
  /// Extra cells after the SOG (with their names in `header`).
  std::function<std::string(int)> extra = [](int) { return std::string(); };
};

std::string turning_log(const Layout& layout, int rows = 600) {
  const Turning boat(rows);
  std::string log = layout.header + "\n";
  for (int i = 0; i < rows; ++i) {
    log += layout.time(boat.t[static_cast<std::size_t>(i)]) + ",";
    if (i % 2 == 0 && boat.t[static_cast<std::size_t>(i)] < layout.fixes_until_s) {
      const auto [lat, lon] = geodetic(kLat0, kLon0, boat.north[static_cast<std::size_t>(i)],
                                       boat.east[static_cast<std::size_t>(i)]);
      log += fixed(lat, 12) + "," + fixed(lon, 12);
    } else if (layout.hold_fixes) {
      const auto [lat, lon] = geodetic(kLat0, kLon0, boat.north[static_cast<std::size_t>(i - 1)],
                                       boat.east[static_cast<std::size_t>(i - 1)]);
      log += fixed(lat, 12) + "," + fixed(lon, 12);
    } else {
      log += ",";
    }
    log += "," + fixed(boat.heading_deg[static_cast<std::size_t>(i)] * layout.heading_scale, 12) +
           "," + fixed(kSpeed * layout.sog_scale, 12) + layout.extra(i) + "\n";
  }
  return log;
}

Config config_of(const std::string& text) {
  return parse_config(nlohmann::json::parse(text), "test.json");
}

std::string config_error(const std::string& text) {
  try {
    config_of(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

std::string read_error(const std::string& path, const Config& config = default_config()) {
  try {
    read_grid(path, config);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

bool has_plausibility_warning(const LogSummary& summary) {
  for (const std::string& w : summary.warnings)
    if (w.find(log::kPlausibilityPrefix) != std::string::npos) return true;
  return false;
}

std::string warnings_of(const LogSummary& summary) {
  std::string out;
  for (const std::string& w : summary.warnings) out += w + "\n";
  return out;
}

void expect_same_grid(const std::vector<GridStep>& a, const std::vector<GridStep>& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Times: 3 decimals of ms or s, exact in both after the scale (1e-9 s covers the division).
    EXPECT_NEAR(a[k].t_s, b[k].t_s, 1e-9) << k;
    EXPECT_NEAR(a[k].north_meas_m, b[k].north_meas_m, kPositionTolerance) << k;
    EXPECT_NEAR(a[k].east_meas_m, b[k].east_meas_m, kPositionTolerance) << k;
    // Headings written with 12 decimals in radians: 1e-12 rad, far below 1e-9.
    EXPECT_NEAR(a[k].heading_meas_rad, b[k].heading_meas_rad, 1e-9) << k;
    EXPECT_NEAR(a[k].sog_mps, b[k].sog_mps, 1e-9) << k;
  }
}

TEST(ForeignCsv, UnitsGiveTheCanonicalGrid) {
  ScratchDir dir;
  const auto canonical = read_grid(dir.write("native.csv", turning_log({})), default_config());
  Layout foreign;
  foreign.header = "t_ms,lat_deg,lon_deg,yaw_rad,speed_kn";
  foreign.time = [](double t) { return fixed(t * 1000.0, 3); };
  foreign.heading_scale = kDeg;
  foreign.sog_scale = 3600.0 / 1852.0;
  LogSummary summary;
  const auto converted = read_grid(dir.write("foreign.csv", turning_log(foreign)),
                                   config_of(R"({"columns": {"time_s": "t_ms",
                                       "heading_deg": "yaw_rad", "sog_mps": "speed_kn"},
                                     "units": {"time_s": "ms", "heading_deg": "rad",
                                       "sog_mps": "knots"}})"),
                                   &summary);
  expect_same_grid(canonical, converted);
  EXPECT_FALSE(has_plausibility_warning(summary)) << warnings_of(summary);
}

TEST(ForeignCsv, TimeUsInMillisecondsAndKilometresPerHour) {
  ScratchDir dir;
  const auto canonical = read_grid(dir.write("native.csv", turning_log({})), default_config());
  Layout foreign;
  foreign.header = "time_us,lat_deg,lon_deg,heading_deg,sog_mps";
  foreign.time = [](double t) { return std::to_string(1700000000000LL + std::llround(t * 1e3)); };
  foreign.sog_scale = 3.6;
  const auto converted = read_grid(dir.write("foreign.csv", turning_log(foreign)),
                                   config_of(R"({"units": {"time_us": "ms", "sog_mps": "km/h"}})"));
  expect_same_grid(canonical, converted);
}

// The commands as the native log has them, and as pulse widths.
std::string native_commands(int i) {
  return "," + fixed(throttle_at(i), 6) + "," + fixed(rudder_at(i), 6);
}

void expect_same_commands(const std::vector<GridStep>& a, const std::vector<GridStep>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Percent from µs written with 6 decimals: 1e-6 µs / 400 µs × 100 % ≈ 2.5e-7 %.
    EXPECT_NEAR(a[k].throttle_pct, b[k].throttle_pct, 1e-5) << k;
    EXPECT_NEAR(a[k].rudder_pct, b[k].rudder_pct, 1e-5) << k;
  }
}

TEST(ForeignCsv, PwmCommandsWithNeutralSpanAndReversal) {
  ScratchDir dir;
  Layout native;
  native.header += ",throttle_pct,rudder_pct";
  native.extra = native_commands;
  const auto expected = read_grid(dir.write("native.csv", turning_log(native)), default_config());
  Layout pwm;
  pwm.header += ",ch3,ch1";
  pwm.extra = [](int i) {  // throttle: neutral 1500, span 500; rudder reversed, 1520 ± 400
    return "," + fixed(1500.0 + 5.0 * throttle_at(i), 6) + "," +
           fixed(1520.0 - 4.0 * rudder_at(i), 6);
  };
  LogSummary summary;
  const auto got = read_grid(dir.write("pwm.csv", turning_log(pwm)), config_of(R"({"commands": {
                               "throttle": {"pwm": "ch3", "neutral_us": 1500, "span_us": 500},
                               "rudder": {"pwm": "ch1", "neutral_us": 1520, "reversed": true}}})"),
                             &summary);
  expect_same_commands(expected, got);
  EXPECT_TRUE(summary.has_commands);
  EXPECT_EQ(summary.columns_used.at("throttle_pct"), "ch3 (config.commands)");
  EXPECT_TRUE(summary.columns_ignored.empty());
}

TEST(ForeignCsv, SkidSteerIsTheMeanAndHalfTheDifference) {
  ScratchDir dir;
  Layout native;
  native.header += ",throttle_pct,rudder_pct";
  native.extra = native_commands;
  const auto expected = read_grid(dir.write("native.csv", turning_log(native)), default_config());
  // left = throttle + rudder, right = throttle − rudder; the left thruster reversed.
  Layout skid;
  skid.header += ",port,starboard";
  skid.extra = [](int i) {
    const double left = throttle_at(i) + rudder_at(i), right = throttle_at(i) - rudder_at(i);
    return "," + fixed(1510.0 - 4.0 * left, 6) + "," + fixed(1510.0 + 4.0 * right, 6);
  };
  const std::string path = dir.write("skid.csv", turning_log(skid));
  LogSummary summary;
  const auto got = read_grid(path, config_of(R"({"commands": {"skid_steer": {"left": "port",
                               "right": "starboard", "neutral_us": 1510, "left_reversed": true}}})"),
                             &summary);
  expect_same_commands(expected, got);
  EXPECT_EQ(summary.columns_used.at("rudder_pct"), "port, starboard (config.commands)");
  // rudder_reversed flips the turn only.
  const auto flipped = read_grid(path, config_of(R"({"commands": {"skid_steer": {"left": "port",
      "right": "starboard", "neutral_us": 1510, "left_reversed": true, "rudder_reversed": true}}})"));
  ASSERT_EQ(flipped.size(), got.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(flipped[k].throttle_pct, got[k].throttle_pct);
    EXPECT_NEAR(flipped[k].rudder_pct, -got[k].rudder_pct, 1e-12);
  }
}

TEST(ForeignCsv, RepeatedFixesDroppedOnRequest) {
  // A 10 Hz table holding a 5 Hz fix: the held copies stair-step the track unless dropped.
  ScratchDir dir;
  const std::string native = turning_log({});
  Layout holding;
  holding.hold_fixes = true;
  const std::string held = turning_log(holding);
  const auto expected = read_grid(dir.write("native.csv", native), default_config());
  LogSummary summary;
  const auto got = read_grid(dir.write("held.csv", held),
                             config_of(R"({"drop_repeated_fixes": true})"), &summary);
  expect_same_grid(expected, got);
  EXPECT_NE(warnings_of(summary).find("300 repeated fix(es) dropped"), std::string::npos)
      << warnings_of(summary);
  const auto kept = read_grid(dir.write("held.csv", held), default_config());
  ASSERT_EQ(kept.size(), expected.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < kept.size(); ++k)
    worst = std::max(worst, std::fabs(kept[k].north_meas_m - expected[k].north_meas_m));
  EXPECT_GT(worst, 0.05);  // a held fix is 0.1 s × 2 m/s behind: the test can tell
}

TEST(ForeignCsvConfig, WrongKeysAreRefusedByName) {
  EXPECT_NE(config_error(R"({"units": {"heading_deg": "grad"}})")
                .find("key 'units.heading_deg': expected one of \"deg\", \"rad\""),
            std::string::npos);
  EXPECT_NE(config_error(R"({"units": {"lat_deg": "rad"}})").find("key 'units.lat_deg'"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"commands": {"skid_steer": {"left": "a", "right": "b"},
                                          "throttle": {"pwm": "c"}}})")
                .find("key 'commands.skid_steer'"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"columns": {"throttle_pct": "t"},
                             "commands": {"throttle": {"pwm": "c"}}})")
                .find("key 'commands.throttle': feeds throttle_pct"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"commands": {"rudder": {"pwm": "c", "span_us": 0}}})")
                .find("key 'commands.rudder.span_us'"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"commands": {"skid_steer": {"left": "a"}}})")
                .find("key 'commands.skid_steer.right'"),
            std::string::npos);
  EXPECT_NE(config_error(R"({"commands": {"skid_steer": {"left": "a", "right": "b",
                                          "left_reversed": 1}}})")
                .find("key 'commands.skid_steer.left_reversed': expected true or false"),
            std::string::npos);
  // What --effective-config writes reads back as the same configuration.
  const Config config = config_of(R"({"units": {"time_s": "ms"}, "drop_repeated_fixes": true,
      "commands": {"skid_steer": {"left": "a", "right": "b", "neutral_us": 1510}}})");
  const Config again = parse_config(to_json(config), "effective.json");
  EXPECT_EQ(to_json(again), to_json(config));
  EXPECT_EQ(again.commands.skid_steer->neutral_us, 1510.0);
}

TEST(ForeignCsvMessages, MissingCommandColumnNamesTheKey) {
  ScratchDir dir;
  const std::string path = dir.write("log.csv", turning_log({}, 20));
  EXPECT_NE(read_error(path, config_of(R"({"commands": {"skid_steer": {"left": "thr_left",
                                                         "right": "thr_right"}}})"))
                .find("log.csv:1: config.commands.skid_steer.left names column 'thr_left', "
                      "which the header does not have"),
            std::string::npos);
}

TEST(ForeignCsvMessages, HeaderThatDoesNotMatchIsShownWithTheColumnsKey) {
  ScratchDir dir;
  const std::string message =
      read_error(dir.write("log.csv", "stamp,Latitude,Longitude,Heading\n0,42,-71,10\n"));
  EXPECT_NE(message.find("log.csv:1: missing required column: expected 'time_s'"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("the header has 'stamp', 'Latitude', 'Longitude', 'Heading'"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("\"columns\": {\"time_s\": \"<its name>\"}"), std::string::npos)
      << message;
}

TEST(ForeignCsvMessages, SemicolonAndTabDelimitersAreNamed) {
  ScratchDir dir;
  const std::string semicolon =
      read_error(dir.write("semi.csv", "time_s;lat_deg;lon_deg;heading_deg\n0;42,1;-71;10\n"));
  EXPECT_NE(semicolon.find("semi.csv:1: the header is separated by ';' (3 of them"),
            std::string::npos)
      << semicolon;
  const std::string tab =
      read_error(dir.write("tab.csv", "time_s\tlat_deg\tlon_deg\theading_deg\n0\t42\t-71\t10\n"));
  EXPECT_NE(tab.find("tab.csv:1: the header is separated by tab (3 of them"), std::string::npos)
      << tab;
}

// ---- Plausibility: each of these logs was accepted in silence before the checks ----

TEST(Plausibility, TimeSecondsHoldingMillisecondsIsRefused) {
  ScratchDir dir;
  Layout ms;
  ms.time = [](double t) { return fixed(4959442.825 + t * 1000.0, 3); };
  const std::string message = read_error(dir.write("ms.csv", turning_log(ms)));
  EXPECT_NE(message.find("time_s looks like milliseconds: its fixes are a median 200 s apart"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("\"units\": {\"time_s\": \"ms\"}"), std::string::npos) << message;
  Layout us;
  us.time = [](double t) { return fixed(1e9 + t * 1e6, 0); };
  EXPECT_NE(read_error(dir.write("us.csv", turning_log(us))).find("time_s looks like microseconds"),
            std::string::npos);
}

TEST(Plausibility, TimeUsHoldingMillisecondsIsRefused) {
  ScratchDir dir;
  Layout ms;
  ms.header = "time_us,lat_deg,lon_deg,heading_deg,sog_mps";
  ms.time = [](double t) { return std::to_string(1700000000000LL + std::llround(t * 1e3)); };
  const std::string message = read_error(dir.write("ms.csv", turning_log(ms)));
  EXPECT_NE(message.find("time_us looks like milliseconds: its fixes are a median 200 µs apart"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("\"units\": {\"time_us\": \"ms\"}"), std::string::npos) << message;
}

TEST(Plausibility, HeadingInRadiansIsRefused) {
  ScratchDir dir;
  Layout radians;
  radians.heading_scale = kDeg;
  const std::string message = read_error(dir.write("rad.csv", turning_log(radians)));
  EXPECT_NE(message.find("heading_deg looks like radians: all 600 values of heading_deg lie "
                         "within 0.698"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("\"units\": {\"heading_deg\": \"rad\"}"), std::string::npos) << message;
}

// The stretches of track are measured in the navigation filter's plane (WGS-84), not on a
// sphere: due south along the equator's meridian, fixes 0.999 m apart there, a stretch of >= 5 m
// takes 6 fixes' steps (5 are 4.995 m; the fixes, written to 1e-12°, and the plane, within a
// millimetre of GeographicLib's 300 m out, are far finer than that 5 mm). On a 6371 km sphere
// 5 steps were 5.023 m (the meridian's radius of curvature at the equator is 6335 km): 59 of 299
// steps' stretches instead of 49. The heading, π rad, is the course as radians only.
TEST(Plausibility, StretchesAreMeasuredInTheNavigationPlane) {
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  for (int i = 0; i < 600; ++i) {
    const auto [lat, lon] = geodetic(0.0015, 10.0, -0.999 * (i / 2), 0.0);
    log += fixed(0.1 * i, 3) + "," +
           (i % 2 == 0 ? fixed(lat) + "," + fixed(lon) : std::string(",")) + "," +
           fixed(kPi<double>, 9) + "\n";
  }
  ScratchDir dir;
  const std::string message = read_error(dir.write("south.csv", log));
  EXPECT_NE(message.find("agrees with them as radians on 49 of 49 stretches of 5 m"),
            std::string::npos)
      << message;
}

TEST(Plausibility, SogInKnotsWarns) {
  ScratchDir dir;
  Layout knots;
  knots.sog_scale = 3600.0 / 1852.0;
  LogSummary summary;
  read_grid(dir.write("knots.csv", turning_log(knots)), default_config(), &summary);
  const std::string warnings = warnings_of(summary);
  EXPECT_NE(warnings.find("plausibility: sog_mps is 1.9"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("likely in knots (1.94×): set \"units\": {\"sog_mps\": \"knots\"}"),
            std::string::npos)
      << warnings;
}

TEST(Plausibility, GpsThatStopsWhileTheCompassGoesOnWarns) {
  ScratchDir dir;
  Layout stops;
  stops.fixes_until_s = 10.0;
  LogSummary summary;
  read_grid(dir.write("stops.csv", turning_log(stops)), default_config(), &summary);
  const std::string warnings = warnings_of(summary);
  EXPECT_NE(warnings.find("plausibility: the last fix is on line 100, 50 s before the last "
                          "heading"),
            std::string::npos)
      << warnings;
}

// A heading in degrees that stays within [0, 6.3] (a run due north) is read as degrees: the
// track agrees with it as degrees, so the radians check does not fire.
TEST(Plausibility, HeadingNearNorthInDegreesIsNotRadians) {
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  for (int i = 0; i < 600; ++i) {
    const double t = 0.1 * i, heading = 3.0 + 2.5 * std::sin(0.1 * t);
    const auto [lat, lon] = geodetic(kLat0, kLon0, kSpeed * t, 0.0);
    log += fixed(t, 3) + "," + (i % 2 == 0 ? fixed(lat) + "," + fixed(lon) : std::string(",")) +
           "," + fixed(heading, 6) + "\n";
  }
  ScratchDir dir;
  LogSummary summary;
  read_grid(dir.write("north.csv", log), default_config(), &summary);
  EXPECT_FALSE(has_plausibility_warning(summary)) << warnings_of(summary);
}

TEST(Plausibility, NoneFiresOnTheCanonicalFixtures) {
  ScratchDir dir;
  LogSummary summary;
  read_grid(dir.write("native.csv", turning_log({})), default_config(), &summary);
  EXPECT_FALSE(has_plausibility_warning(summary)) << warnings_of(summary);
  read_grid(dir.write("interleaved.csv", interleaved_log(60.0)), default_config(), &summary);
  EXPECT_FALSE(has_plausibility_warning(summary)) << warnings_of(summary);
}

}  // namespace
}  // namespace jaia_aie::test
