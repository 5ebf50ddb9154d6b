// The sections declared key by key besides the navigation block (config_sections.hpp): the root
// keys, the readers' blocks, surge.measurement and a channel's model, noise and aie blocks. A range
// error names its key (one per section), every key reads back as written, and the docs table has
// one row per declaration.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie {
namespace {

std::string section_error(const char* document) {
  try {
    (void)parse_config(nlohmann::json::parse(document), "s.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

// The messages are those the hand-written parsers gave (compared with the binary before the
// declarations on 69 refused files and 13 model blocks: the same text for all but the order of
// "known here").
TEST(DeclaredSections, ARangeErrorNamesItsKey) {
  EXPECT_EQ(section_error(R"({"max_gap_s": 0})"),
            "s.json: key 'max_gap_s': expected a number from 0.001 to 3600 (seconds), got 0");
  EXPECT_EQ(section_error(R"({"commands": {"throttle": {"pwm": "a", "neutral_us": 3000}}})"),
            "s.json: key 'commands.throttle.neutral_us': expected a number from 500 to 2500 (µs), "
            "got 3000");
  EXPECT_EQ(section_error(R"({"commands": {"skid_steer": {"left": "a", "right": "b",
                                                          "span_us": 0}}})"),
            "s.json: key 'commands.skid_steer.span_us': expected a number from 1 to 1000 (µs), "
            "got 0");
  EXPECT_EQ(section_error(R"({"commands": {"rudder": {"neutral_us": 1500}}})"),
            "s.json: key 'commands.rudder.pwm': missing: expected the log's column name (a "
            "string)");
  EXPECT_EQ(section_error(R"({"hdf5": {"magnetic_declination_deg": 200}})"),
            "s.json: key 'hdf5.magnetic_declination_deg': expected a number from -180 to 180 "
            "(degrees, east positive), got 200");
  EXPECT_EQ(section_error(R"({"ulog": {"rudder_channel": 256}})"),
            "s.json: key 'ulog.rudder_channel': expected an integer from 0 to 255, got 256");
  EXPECT_EQ(section_error(R"({"ulog": {"instance": 1.5}})"),
            "s.json: key 'ulog.instance': expected an integer from 0 to 255, got 1.5");
  EXPECT_EQ(section_error(R"({"dataflash": {"channels": {"steering": 15}}})"),
            "s.json: key 'dataflash.channels.steering': expected an integer from 0 to 14, got 15");
  EXPECT_EQ(section_error(R"({"heading": {"noise": {"V2": -1}}})"),
            "s.json: key 'heading.noise.V2': expected a number > 0, got -1");
  EXPECT_EQ(section_error(R"({"surge": {"aie": {"nf": 17}}})"),
            "s.json: key 'surge.aie.nf': expected an integer from 1 to 16, got 17");
  EXPECT_EQ(section_error(R"({"surge": {"aie": {"health": {"window": 0}}}})"),
            "s.json: key 'surge.aie.health.window': expected an integer from 1 to 64, got 0");
  EXPECT_EQ(section_error(R"({"surge": {"aie": {"variable_forgetting": {"min_lambda": 1.5}}}})"),
            "s.json: key 'surge.aie.variable_forgetting.min_lambda': expected a number in (0, 1], "
            "got 1.5");
  EXPECT_EQ(section_error(R"({"heading": {"model": {"I": 2, "c": -1}}})"),
            "s.json: key 'heading.model.c': expected a number >= 0, got -1");
  EXPECT_EQ(section_error(R"({"surge": {"model": {"m": null, "d": 1}}})"),
            "s.json: key 'surge.model.m': expected a number > 0, got null");
  EXPECT_EQ(section_error(R"({"surge": {"measurement": "gps"}})"),
            "s.json: key 'surge.measurement': expected \"auto\", \"gps_difference\", "
            "\"gps_along_heading\" "
            "or \"sog\", got \"gps\"");
  // The heading channel has no measurement key.
  EXPECT_NE(section_error(R"({"heading": {"measurement": "sog"}})").find("unknown key"),
            std::string::npos);
}

// The rules across keys stay after the declarations: each refusal names the key it is about.
TEST(DeclaredSections, CrossKeyRulesFollowParsing) {
  EXPECT_NE(section_error(R"({"hdf5": {"heading": "imu"}})")
                .find("key 'hdf5.magnetic_declination_deg': the IMU heading is magnetic"),
            std::string::npos);
  EXPECT_NE(section_error(R"({"dataflash": {"channels": {"throttle_left": 2}}})")
                .find("key 'dataflash.channels': skid steer needs both"),
            std::string::npos);
  EXPECT_NE(section_error(R"({"surge": {"aie": {"variable_forgetting": {"short_window": 50}}}})")
                .find("short_window': expected fewer steps than long_window"),
            std::string::npos);
  EXPECT_NE(section_error(R"({"commands": {"throttle": {"pwm": "c"}},
                              "columns": {"throttle_pct": "t"}})")
                .find("key 'commands.throttle': feeds throttle_pct"),
            std::string::npos);
  EXPECT_NE(section_error(R"({"surge": {"model": {"m": 1, "b": 2}}})")
                .find("key 'surge.model.b': give either 'a' and 'b' or 'm' and 'd', not both"),
            std::string::npos);
  // A model given physically reads back physically, and a later a or b makes it direct again.
  const nlohmann::json physical = nlohmann::json::parse(R"({"m": 0.5, "d": 0.25, "gain": 2.0})");
  Config p = parse_config(nlohmann::json{{"surge", {{"model", physical}}}}, "p");
  EXPECT_EQ(to_json(p)["surge"]["model"], physical);
  EXPECT_EQ(p.surge.model.a, 0.5);
  EXPECT_EQ(p.surge.model.b, 2.0);
  p = parse_config(nlohmann::json::parse(R"({"surge": {"model": {"b": 3}}})"), "q", p);
  EXPECT_EQ(to_json(p)["surge"]["model"],
            nlohmann::json::parse(R"({"a": 0.5, "b": 3.0, "gain": 2.0})"));
  // Rtheta is read at the size the same file's ne gives, whatever the document's order.
  const Config c =
      parse_config(nlohmann::json::parse(R"({"surge": {"aie": {"Rtheta": 2, "ne": 2}}})"), "s");
  EXPECT_EQ(c.surge.aie.Rtheta.rows(), 5);
  EXPECT_EQ(c.surge.aie.Rtheta(4, 4), 2.0);
  // A new ne without Rtheta: the channel's default multiple of the identity at the new size.
  const Config h = parse_config(nlohmann::json::parse(R"({"heading": {"aie": {"ne": 1}}})"), "s");
  EXPECT_EQ(h.heading.aie.Rtheta.rows(), 3);
  EXPECT_EQ(h.heading.aie.Rtheta(2, 2), default_config().heading.aie.Rtheta(0, 0));
}

TEST(DeclaredSections, EveryKeyReadsBackAsWritten) {
  const nlohmann::json document = nlohmann::json::parse(R"({
      "step_s": 0.25, "max_gap_s": 5.0, "columns": {"lat_deg": "Lat"}, "units": {"time_s": "ms"},
      "commands": {"rudder": {"pwm": "r", "neutral_us": 1520.0, "span_us": 450.0,
                              "reversed": true}},
      "drop_repeated_fixes": true,
      "hdf5": {"paths": {"lat_deg": "/a/b/lat"}, "heading": "imu",
               "magnetic_declination_deg": -3.5},
      "ulog": {"instance": 2, "throttle_channel": 3, "rudder_channel": 4, "pwm_neutral_us": 1490.0,
               "pwm_span_us": 420.0},
      "dataflash": {"heading": "mag", "magnetic_declination_deg": 12.0,
                    "channels": {"throttle": 3, "steering": 1, "throttle_left": 5,
                                 "throttle_right": 6}},
      "surge": {"measurement": "sog",
                "noise": {"V1": [[0.5, 0.1, 0.0], [0.1, 0.5, 0.0], [0.0, 0.0, 0.0]], "V2": 0.3,
                          "P0": 2.0, "x0": [1.0, 2.0, 3.0]},
                "aie": {"ne": 2, "nf": 5, "Rz": 2.0, "Rd": 3.0, "Rtheta": 0.5, "lambda": 0.99,
                        "max_abs_input": 7.0, "forgetting": "variable",
                        "health": {"enabled": false, "window": 12, "nis_threshold": 50.0,
                                   "covariance_growth": 10.0},
                        "variable_forgetting": {"eta": 0.2, "short_window": 3, "long_window": 9,
                                                "min_lambda": 0.8}}}})");
  const nlohmann::json written = to_json(parse_config(document, "s.json"));
  for (const char* key : {"step_s", "max_gap_s", "columns", "units", "drop_repeated_fixes", "hdf5",
                          "ulog", "dataflash"})
    EXPECT_EQ(written[key], document[key]) << key;
  EXPECT_EQ(written["commands"]["rudder"], document["commands"]["rudder"]);
  EXPECT_EQ(written["commands"]["throttle"], nullptr);
  for (const char* key : {"measurement", "noise", "aie"})
    EXPECT_EQ(written["surge"][key], document["surge"][key]) << key;
}

// Each declared key has its row, under its section's prefix, in the docs' tables.
TEST(DeclaredSections, TheDocsTablesHaveARowPerDeclaration) {
  using namespace config_sections;
  auto expect_rows = [](const auto& parameters, const std::string& section,
                        const std::string& prefix) {
    const std::string table = config_table(section);
    for (const auto& p : parameters)
      EXPECT_NE(table.find("| `" + prefix + p.key + "` |"), std::string::npos)
          << prefix << p.key << " in\n"
          << table;
  };
  expect_rows(root_parameters(), "root", "");
  expect_rows(pwm_parameters(), "root", "commands.throttle.");
  expect_rows(skid_steer_parameters(), "root", "commands.skid_steer.");
  expect_rows(hdf5_parameters(), "root", "hdf5.");
  expect_rows(ulog_parameters(), "root", "ulog.");
  expect_rows(dataflash_parameters(), "root", "dataflash.");
  expect_rows(surge_parameters(), "root", "surge.");
  expect_rows(model_parameters(), "model", "");
  expect_rows(physical_model_parameters(Channel::kSurge), "model", "surge.model.");
  expect_rows(physical_model_parameters(Channel::kHeading), "model", "heading.model.");
  expect_rows(noise_parameters(), "noise", "");
  expect_rows(aie_parameters(), "aie", "");
  expect_rows(aie_health_parameters(), "aie", "health.");
  expect_rows(variable_forgetting_parameters(), "aie", "variable_forgetting.");
  for (const char* row : {"| `ulog.rudder_channel` | `null` | | integer from 0 to 255 or `null` |",
                          "| `ne` | 4; 3 | | integer from 1 to 8 |",
                          "| `P0` | I | p², v² | symmetric positive definite |",
                          "| `step_s` | 0.546 | s | from 0.001 to 60 (seconds) |"})
    EXPECT_NE((config_table("root") + config_table("noise") + config_table("aie")).find(row),
              std::string::npos)
        << row;
}

}  // namespace
}  // namespace jaia_aie
