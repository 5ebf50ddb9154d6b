// The JSON configuration: defaults, what a file overrides, and the messages of rejected files
// (each names the file, the key path and what was expected).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "jaia_aie/presets.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config(nlohmann::json::parse(text), "config.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Config, EmptyObjectGivesThePresets) {
  const Config config = parse_config(nlohmann::json::object(), "config.json");
  EXPECT_EQ(config.step_s, 0.546);
  EXPECT_EQ(config.max_gap_s, 2.0);
  EXPECT_EQ(config.surge.model.a, surge_preset<double>().a);
  EXPECT_EQ(config.surge.model.gain, surge_preset<double>().gain);
  EXPECT_EQ(config.heading.model.a, heading_preset<double>().a);
  EXPECT_EQ(config.heading.noise.V2, heading_preset<double>().noise.V2);
  EXPECT_EQ(config.heading.aie.ne, heading_preset<double>().aie.ne);
  // "auto": the log chooses; without SOG it is the fixes' difference along the heading.
  EXPECT_TRUE(config.surge.measurement_from_log);
  EXPECT_EQ(config.surge.measurement, SurgeMeasurement::kGpsAlongHeading);
}

TEST(Config, KeysOverrideTheDefaults) {
  const Config config = parse_config(nlohmann::json::parse(R"({
      "step_s": 0.5, "columns": {"lat_deg": "Latitude"},
      "surge": {"model": {"m": 2, "d": 1}, "aie": {"ne": 2, "Rtheta": 0.5},
                "augkf": {"q_u": 0.25}, "measurement": "sog"},
      "heading": {"noise": {"V1": [1, 2, 3], "x0": [1, 2, 3]}, "kf": {"nominal_input": -2}}})"),
                                     "config.json");
  EXPECT_EQ(config.step_s, 0.5);
  EXPECT_EQ(config.columns.at("lat_deg"), "Latitude");
  EXPECT_EQ(config.surge.model.a, 0.5);
  EXPECT_EQ(config.surge.model.b, 0.5);
  EXPECT_EQ(*config.surge.model.inertia, 2.0);
  EXPECT_EQ(config.surge.aie.ne, 2);
  EXPECT_EQ(config.surge.aie.Rtheta.rows(), 5);
  EXPECT_EQ(config.surge.aie.Rtheta(4, 4), 0.5);
  EXPECT_EQ(config.surge.augkf.q_u, 0.25);
  EXPECT_EQ(config.surge.measurement, SurgeMeasurement::kSog);
  // The sog measurement's V2 default, (T × 0.1 m/s)², follows the step.
  EXPECT_DOUBLE_EQ(config.surge.noise.V2, (0.1 * 0.5) * (0.1 * 0.5));
  EXPECT_EQ(config.heading.noise.V1(2, 2), 3.0);
  EXPECT_EQ(config.heading.noise.x0(1), 2.0);
  EXPECT_EQ(config.heading.kf.nominal_input, -2.0);
}

TEST(Config, EffectiveConfigurationReadsBackToTheSame) {
  const Config config = parse_config(
      nlohmann::json::parse(R"({"surge": {"model": {"m": 2, "d": 1}}, "step_s": 0.25})"),
      "config.json");
  EXPECT_EQ(to_json(parse_config(to_json(config), "effective.json")), to_json(config));
}

TEST(Config, UnknownKeyNamesThePathAndTheKnownKeys) {
  const std::string message = error_of(R"({"surge": {"aie": {"nee": 3}}})");
  EXPECT_EQ(message.rfind("config.json: key 'surge.aie.nee': unknown key (known here: ", 0), 0u)
      << message;
  EXPECT_NE(message.find("ne, "), std::string::npos) << message;
  EXPECT_EQ(error_of(R"({"colour": 1})").rfind("config.json: key 'colour': unknown key", 0), 0u);
  EXPECT_EQ(error_of(R"({"heading": {"measurement": "sog"}})")
                .rfind("config.json: key 'heading.measurement': unknown key", 0),
            0u)
      << "the measurement is a surge key only";
  const std::string column = error_of(R"({"columns": {"latitude": "lat"}})");
  EXPECT_EQ(column.rfind("config.json: key 'columns.latitude': unknown key (known here: ", 0), 0u)
      << column;
  EXPECT_NE(column.find("lat_deg"), std::string::npos) << column;
}

TEST(Config, BadValueNamesThePathAndWhatWasExpected) {
  EXPECT_EQ(error_of(R"({"step_s": -1})"),
            "config.json: key 'step_s': expected a number from 0.001 to 60 (seconds), got -1");
  // Regression (issue 11): a tiny step made the grid grow memory without bound.
  EXPECT_EQ(error_of(R"({"step_s": 1e-9})"),
            "config.json: key 'step_s': expected a number from 0.001 to 60 (seconds), got 1e-09");
  EXPECT_EQ(error_of(R"({"step_s": 5e-324})"),
            "config.json: key 'step_s': expected a number from 0.001 to 60 (seconds), got "
            "5e-324");
  EXPECT_EQ(error_of(R"({"max_gap_s": 1e9})"),
            "config.json: key 'max_gap_s': expected a number from 0.001 to 3600 (seconds), got "
            "1000000000.0");
  EXPECT_EQ(error_of(R"({"surge": {"aie": {"ne": 0}}})"),
            "config.json: key 'surge.aie.ne': expected an integer from 1 to 8, got 0");
  EXPECT_EQ(error_of(R"({"surge": {"aie": {"ne": 2.5}}})"),
            "config.json: key 'surge.aie.ne': expected an integer from 1 to 8, got 2.5");
  EXPECT_EQ(error_of(R"({"heading": {"aie": {"lambda": 1.5}}})"),
            "config.json: key 'heading.aie.lambda': expected a number in (0, 1], got 1.5");
  EXPECT_EQ(error_of(R"({"surge": {"model": {"gain": 0}}})"),
            "config.json: key 'surge.model.gain': expected a non-zero number, got 0");
  EXPECT_EQ(error_of(R"({"surge": {"augkf": {"q_u": "x"}}})"),
            "config.json: key 'surge.augkf.q_u': expected a number >= 0, got \"x\"");
  EXPECT_EQ(error_of(R"({"surge": {"measurement": "gps"}})"),
            "config.json: key 'surge.measurement': expected \"auto\", \"gps_difference\", "
            "\"gps_along_heading\" or \"sog\", got "
            "\"gps\"");
  EXPECT_EQ(error_of(R"({"surge": 3})"), "config.json: key 'surge': expected an object, got 3");
  EXPECT_EQ(error_of(R"({"columns": {"lat_deg": ""}})"),
            "config.json: key 'columns.lat_deg': expected the log's column name (a non-empty "
            "string), got \"\"");
  EXPECT_EQ(error_of(R"({"heading": {"noise": {"x0": [1, 2]}}})"),
            "config.json: key 'heading.noise.x0': expected a list of 3 numbers [p, v, p_prev], "
            "got [1,2]");
  // Keys that were accepted and then did nothing, or blamed the log (issue 28).
  EXPECT_EQ(error_of(R"({"hdf5": {"paths": {"time_us": "/a/b/_utime_"}}})"),
            "config.json: key 'hdf5.paths.time_us': expected no time mapping: each table's time "
            "is its own _utime_ dataset (docs/hdf5.md), got \"/a/b/_utime_\"");
  EXPECT_EQ(error_of(R"({"hdf5": {"heading": "imu", "magnetic_declination_deg": 1e300}})"),
            "config.json: key 'hdf5.magnetic_declination_deg': expected a number from -180 to "
            "180 (degrees, east positive), got 1e+300");
}

TEST(Config, AConfigurationPathThatIsADirectoryIsNamedAsOne) {
  const test::ScratchDir scratch;
  const std::string directory = scratch.path().string();
  try {
    load_configs({directory});
    FAIL() << "a directory was read as a configuration";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              directory + ": cannot open the configuration file: it is a directory");
  }
}

TEST(Config, LongValuesAreShortenedInMessages) {
  const std::string message =
      error_of(R"({"surge": {"noise": {"V2": ")" + std::string(100, 'x') + R"("}}})");
  EXPECT_EQ(message.rfind("config.json: key 'surge.noise.V2': expected a number > 0, got \"xxx", 0),
            0u)
      << message;
  EXPECT_EQ(message.substr(message.size() - 3), "...") << message;
}

TEST(Config, MatricesAreCheckedForShapeSymmetryAndDefiniteness) {
  EXPECT_EQ(error_of(R"({"surge": {"noise": {"P0": [1, 2]}}})"),
            "config.json: key 'surge.noise.P0': expected a number, a list of 3 numbers (a "
            "diagonal) or a 3x3 list of lists, got [1,2]");
  EXPECT_EQ(error_of(R"({"surge": {"noise": {"P0": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]}}})"),
            "config.json: key 'surge.noise.P0': expected a symmetric matrix, got "
            "[[1,2,0],[0,1,0],[0,0,1]]");
  EXPECT_EQ(error_of(R"({"surge": {"noise": {"P0": [1, 0, 1]}}})"),
            "config.json: key 'surge.noise.P0': expected a positive definite matrix");
  EXPECT_EQ(error_of(R"({"surge": {"noise": {"V1": -1}}})"),
            "config.json: key 'surge.noise.V1': expected a positive semidefinite matrix");
}

TEST(Config, PhysicalAndDirectModelKeysDoNotMix) {
  EXPECT_EQ(error_of(R"({"surge": {"model": {"m": 2, "a": 1}}})"),
            "config.json: key 'surge.model.a': give either 'a' and 'b' or 'm' and 'd', not both");
  EXPECT_EQ(error_of(R"({"heading": {"model": {"I": 2}}})"),
            "config.json: key 'heading.model.c': missing: 'I' and 'c' go together");
}

TEST(Config, TopLevelMustBeAnObject) {
  EXPECT_EQ(error_of("[1, 2]").rfind("config.json: ", 0), 0u);
  EXPECT_NE(error_of("[1, 2]").find("expected "), std::string::npos);
}

// Several files: each applied on top of the ones before (key by key); errors name their file.
TEST(Config, LaterFilesOverrideEarlierOnesKeyByKey) {
  const test::ScratchDir scratch;
  const std::string dir = scratch.path().string() + "/";
  std::ofstream(dir + "first.json") << R"({"heading": {"aie": {"Rd": 0.5, "nf": 2}}})";
  std::ofstream(dir + "second.json") << R"({"heading": {"aie": {"nf": 6}}, "step_s": 0.5})";
  std::ofstream(dir + "bad.json") << "{\n  \"surge\": {\"aie\": {\"Rd\": }}\n}";
  const Config both = load_configs({dir + "first.json", dir + "second.json"});
  EXPECT_EQ(both.heading.aie.Rd, 0.5);  // kept from the first file
  EXPECT_EQ(both.heading.aie.nf, 6);    // overridden by the second
  EXPECT_EQ(both.step_s, 0.5);
  EXPECT_EQ(to_json(load_configs({})), to_json(default_config()));
  try {
    (void)load_configs({dir + "first.json", dir + "bad.json"});
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.json:2:"), std::string::npos) << error.what();
  }
}

// The bound on |û| is the input that would hold 10 m/s (surge) or 2 rad/s (heading) on the
// channel's model, an identified one included, unless a file gives it; a later file's model
// moves it, a given bound stays.
TEST(Config, MaxAbsInputFollowsTheModelUnlessGiven) {
  const Config defaults = default_config();
  EXPECT_DOUBLE_EQ(defaults.surge.aie.max_abs_input, 0.66397 * 10.0 / 1.4162);
  EXPECT_DOUBLE_EQ(defaults.heading.aie.max_abs_input, 1.82249 * 2.0 / 0.200474);
  EXPECT_EQ(defaults.surge.aie.max_abs_input, surge_preset<double>().aie.max_abs_input);
  const test::ScratchDir scratch;
  const std::string dir = scratch.path().string() + "/";
  std::ofstream(dir + "model.json") << R"({"surge": {"model": {"a": 0.5, "b": 2.0, "gain": 1}}})";
  std::ofstream(dir + "bound.json") << R"({"surge": {"aie": {"max_abs_input": 7}}})";
  const Config identified = load_configs({dir + "model.json"});
  EXPECT_DOUBLE_EQ(identified.surge.aie.max_abs_input, 0.5 * 10.0 / 2.0);
  EXPECT_EQ(load_configs({dir + "bound.json", dir + "model.json"}).surge.aie.max_abs_input, 7.0);
  // Without drag no input holds a steady speed: the library's own bound (found by fuzz_config:
  // the bound was 0, and the effective configuration did not read back).
  std::ofstream(dir + "no_drag.json") << R"({"surge": {"model": {"m": 20, "d": 0, "gain": 1}}})";
  const Config no_drag = load_configs({dir + "no_drag.json"});
  EXPECT_EQ(no_drag.surge.aie.max_abs_input, AieSettings<double>{}.max_abs_input);
  EXPECT_EQ(parse_config(to_json(no_drag), "effective.json").surge.aie.max_abs_input, 1e4);
  // The effective configuration reads back to the same bound.
  EXPECT_EQ(parse_config(to_json(identified), "effective.json").surge.aie.max_abs_input,
            identified.surge.aie.max_abs_input);
}

TEST(Config, KnownInputKfCanTakeTheLoggedCommand) {
  const Config c = parse_config(nlohmann::json::parse(R"({"heading": {"kf": {"input": "command",
      "command_scale": 2, "command_offset": -1, "command_dead_band": 3}}})"),
                                "test");
  EXPECT_EQ(c.heading.kf.input, KfInput::kCommand);
  EXPECT_EQ(c.surge.kf.input, KfInput::kNominal);
  EXPECT_EQ(c.heading.kf.command_input(10.0), 2.0 * (10.0 - 1.0));
  EXPECT_EQ(c.heading.kf.command_input(-2.5), 0.0);          // inside the dead band
  EXPECT_EQ(c.heading.kf.command_input(std::nan("")), 0.0);  // no command yet: 0 (in the band)
  EXPECT_EQ(to_json(parse_config(to_json(c), "again")), to_json(c));
  EXPECT_NE(
      error_of(R"({"surge": {"kf": {"input": "thrust"}}})").find("\"nominal\" or \"command\""),
      std::string::npos);
}

// The AIE's divergence-monitor and forgetting keys: defaults from settings.hpp, overrides, the
// effective configuration reading back to the same, and key-path errors.
TEST(AieHealthConfig, DefaultsAreTheLibrarys) {
  const Config config = parse_config(nlohmann::json::object(), "config.json");
  const AieSettings<double> library;
  EXPECT_EQ(config.surge.aie.health.enabled, library.health.enabled);
  EXPECT_EQ(config.surge.aie.health.window, library.health.window);
  EXPECT_EQ(config.heading.aie.health.nis_threshold, library.health.nis_threshold);
  EXPECT_EQ(config.surge.aie.forgetting, AieForgetting::kConstant);
  EXPECT_EQ(config.heading.aie.variable_forgetting.long_window,
            library.variable_forgetting.long_window);
}

TEST(AieHealthConfig, KeysOverrideAndReadBack) {
  const Config config = parse_config(nlohmann::json::parse(R"({"surge": {"aie": {
      "health": {"enabled": false, "window": 20, "nis_threshold": 50, "covariance_growth": 10},
      "forgetting": "variable",
      "variable_forgetting": {"eta": 0.5, "short_window": 3, "long_window": 30,
                              "min_lambda": 0.95}}}})"),
                                     "config.json");
  const auto& aie = config.surge.aie;
  EXPECT_FALSE(aie.health.enabled);
  EXPECT_EQ(aie.health.window, 20);
  EXPECT_EQ(aie.health.nis_threshold, 50.0);
  EXPECT_EQ(aie.health.covariance_growth, 10.0);
  EXPECT_EQ(aie.forgetting, AieForgetting::kVariable);
  EXPECT_EQ(aie.variable_forgetting.eta, 0.5);
  EXPECT_EQ(aie.variable_forgetting.short_window, 3);
  EXPECT_EQ(aie.variable_forgetting.long_window, 30);
  EXPECT_EQ(aie.variable_forgetting.min_lambda, 0.95);
  EXPECT_TRUE(config.heading.aie.health.enabled) << "the heading channel keeps its defaults";
  const nlohmann::json effective = to_json(config);
  EXPECT_EQ(to_json(parse_config(effective, "effective.json")), effective);
}

TEST(AieHealthConfig, BadValuesNameTheKeyPath) {
  EXPECT_NE(error_of(R"({"surge": {"aie": {"health": {"window": 0}}}})")
                .find("key 'surge.aie.health.window'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"surge": {"aie": {"health": {"enabled": 1}}}})").find("true or false"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"heading": {"aie": {"forgetting": "fast"}}})")
                .find("expected \"constant\" or \"variable\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"surge": {"aie": {"variable_forgetting": {"short_window": 9,
                                                                    "long_window": 5}}}})")
                .find("short_window"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"surge": {"aie": {"health": {"speed": 1}}}})").find("unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace jaia_aie
