// The navigation block's declarations (config/navigation_parameters.cpp): the public JSON keys
// they read and write, a round trip of values other than the defaults, their messages; and what
// tune writes (config_difference, the provenance record).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "config/config_sections.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie {
namespace {

void collect_keys(const nlohmann::json& node, const std::string& key, std::set<std::string>& out) {
  if (!node.is_object() || node.empty()) {
    out.insert(key);
    return;
  }
  for (const auto& item : node.items())
    collect_keys(item.value(), key.empty() ? item.key() : key + "." + item.key(), out);
}

// The block's keys are the public interface: the declarations must read and write exactly these
// (the list as docs/configuration.md had it before the declarations; fix_quality per quality).
TEST(NavigationParameters, WriteThePublicKeys) {
  std::set<std::string> keys;
  collect_keys(to_json(default_config())["navigation"], "", keys);
  std::set<std::string> expected = {"input_source.surge",
                                    "input_source.heading",
                                    "gps_sd_m",
                                    "fix_sd_from_log",
                                    "hdop_reference",
                                    "heading_sd_deg",
                                    "sog_sd_mps",
                                    "process_noise.speed",
                                    "process_noise.yaw",
                                    "process_noise.heading",
                                    "process_noise.current",
                                    "process_noise.sway",
                                    "gps_bias.enabled",
                                    "gps_bias.sd_m",
                                    "gps_bias.time_constant_s",
                                    "compass_bias",
                                    "compass_bias_sd_deg",
                                    "heading_offset_deg",
                                    "velocity_vector",
                                    "crab_sd_deg",
                                    "yaw_noise_schedule.enabled",
                                    "yaw_noise_schedule.quiet_noise",
                                    "yaw_noise_schedule.full_noise",
                                    "yaw_noise_schedule.full_command_pct",
                                    "yaw_noise_schedule.compass_window_s",
                                    "yaw_noise_schedule.compass_full_nis",
                                    "yaw_noise_schedule.compass_quiet_fraction",
                                    "speed_noise_schedule.enabled",
                                    "speed_noise_schedule.full_noise",
                                    "speed_noise_schedule.full_change_pct",
                                    "speed_noise_schedule.window_s"};
  for (const char* quality : {"autonomous", "dgps", "pps", "rtk_fixed", "rtk_float",
                              "dead_reckoning", "manual", "simulation"})
    for (const char* key : {"use", "sd_m", "gps_bias"})
      expected.insert(std::string("fix_quality.") + quality + "." + key);
  EXPECT_EQ(keys, expected);
}

TEST(NavigationParameters, EveryValueRoundTrips) {
  const nlohmann::json document = nlohmann::json::parse(R"({"navigation": {
      "input_source": {"surge": "augkf", "heading": "nominal"}, "gps_sd_m": 0.7,
      "fix_quality": {"dgps": {"use": false, "sd_m": 0.9, "gps_bias": false}},
      "fix_sd_from_log": false, "hdop_reference": 1.5, "heading_sd_deg": 1.25,
      "sog_sd_mps": 0.08,
      "process_noise": {"speed": 0.02, "yaw": 0.3, "heading": 1e-6, "current": 2e-5,
                        "sway": 0.01},
      "gps_bias": {"enabled": false, "sd_m": 2.5, "time_constant_s": 60},
      "compass_bias": true, "compass_bias_sd_deg": 4, "heading_offset_deg": -12.5,
      "velocity_vector": false,
      "yaw_noise_schedule": {"enabled": false, "quiet_noise": 0.003, "full_noise": 0.5,
                             "full_command_pct": 80}}})");
  const NavigationConfig n = parse_config(document, "nav.json").navigation;
  EXPECT_EQ(n.input_source.surge, InputSource::kAugkf);
  EXPECT_EQ(n.input_source.heading, InputSource::kNominal);
  EXPECT_EQ(n.gps_sd_m, 0.7);
  EXPECT_FALSE(n.fix_quality[2].use);
  EXPECT_EQ(n.fix_quality[2].sd_m, 0.9);
  EXPECT_FALSE(n.fix_quality[2].gps_bias);
  EXPECT_TRUE(n.fix_quality[1].use);  // an unnamed quality keeps its default
  EXPECT_FALSE(n.fix_sd_from_log);
  EXPECT_EQ(n.hdop_reference, 1.5);
  EXPECT_EQ(n.heading_sd_deg, 1.25);
  EXPECT_EQ(n.sog_sd_mps, 0.08);
  EXPECT_EQ(n.process_noise.speed, 0.02);
  EXPECT_EQ(n.process_noise.yaw, 0.3);
  EXPECT_EQ(n.process_noise.heading, 1e-6);
  EXPECT_EQ(n.process_noise.current, 2e-5);
  EXPECT_EQ(n.process_noise.sway, 0.01);
  EXPECT_FALSE(n.gps_bias.enabled);
  EXPECT_EQ(n.gps_bias.sd_m, 2.5);
  EXPECT_EQ(n.gps_bias.time_constant_s, 60.0);
  EXPECT_TRUE(n.compass_bias);
  EXPECT_EQ(n.compass_bias_sd_deg, 4.0);
  EXPECT_EQ(n.heading_offset_deg, -12.5);
  EXPECT_FALSE(n.velocity_vector);
  EXPECT_EQ(n.yaw_noise_schedule.enabled, false);
  EXPECT_EQ(n.yaw_noise_schedule.quiet_noise, 0.003);
  EXPECT_EQ(n.yaw_noise_schedule.full_noise, 0.5);
  EXPECT_EQ(n.yaw_noise_schedule.full_command_pct, 80.0);
  // Written and read again: the same document (every key, so a key written but not read, or
  // read into another field, shows).
  const nlohmann::json written = to_json(parse_config(document, "nav.json"));
  EXPECT_EQ(to_json(parse_config(written, "written.json")), written);
  for (const auto& item : document["navigation"]["process_noise"].items())
    EXPECT_EQ(written["navigation"]["process_noise"][item.key()], item.value()) << item.key();
}

std::string parameter_error_of(const std::string& text) {
  try {
    parse_config(nlohmann::json::parse(text), "nav.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(NavigationParameters, RangesAndTypesNameTheKey) {
  EXPECT_EQ(parameter_error_of(R"({"navigation": {"process_noise": {"speed": -1}}})"),
            "nav.json: key 'navigation.process_noise.speed': expected a number >= 0, got -1");
  EXPECT_EQ(parameter_error_of(R"({"navigation": {"gps_bias": {"enabled": 1}}})"),
            "nav.json: key 'navigation.gps_bias.enabled': expected true or false, got 1");
  EXPECT_EQ(parameter_error_of(R"({"navigation": {"yaw_noise_schedule": {"enabled": "on"}}})"),
            "nav.json: key 'navigation.yaw_noise_schedule.enabled': expected true, false or "
            "null, got \"on\"");
  EXPECT_EQ(parameter_error_of(R"({"navigation": {"input_source": {"surge": "kf"}}})"),
            "nav.json: key 'navigation.input_source.surge': expected \"aie\", \"augkf\", "
            "\"nominal\" or \"none\", got \"kf\"");
  EXPECT_NE(
      parameter_error_of(R"({"navigation": {"process_noise": {"sped": 1}}})").find("unknown key"),
      std::string::npos);
}

TEST(NavigationParameters, TheDocsTableHasARowPerDeclaration) {
  const std::string table = config_table("navigation");
  for (const char* row :
       {"| `process_noise.speed` | `null` | m²/s³ | ≥ 0 or `null` |",
        "| `sog_sd_mps` | 0.05 | m/s | > 0 |", "| `velocity_vector` | true | | true, false |",
        "| `input_source.surge` | `\"none\"` |"})
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  EXPECT_THROW(config_table("surge"), InputError);
  // A channel block's default is each channel's preset, joined where they differ.
  EXPECT_NE(config_table("augkf").find("| `q_u` | 0.01; 0.1 | u² per step | ≥ 0 |"),
            std::string::npos)
      << config_table("augkf");
  EXPECT_NE(config_table("kf").find("| `command_dead_band` | 0 | % | ≥ 0 |"), std::string::npos);
}

TEST(ChannelParameters, KfAndAugkfKeysRoundTrip) {
  const nlohmann::json document = nlohmann::json::parse(R"({"heading": {
      "kf": {"nominal_input": 0.5, "input": "command", "command_scale": 2, "command_offset": -3,
             "command_dead_band": 4},
      "augkf": {"q_u": 0.2, "input_variance0": 3, "input0": -1}}})");
  const ChannelConfig c = parse_config(document, "ch.json").heading;
  EXPECT_EQ(c.kf.nominal_input, 0.5);
  EXPECT_EQ(c.kf.input, KfInput::kCommand);
  EXPECT_EQ(c.kf.command_scale, 2.0);
  EXPECT_EQ(c.kf.command_offset, -3.0);
  EXPECT_EQ(c.kf.command_dead_band, 4.0);
  EXPECT_EQ(c.augkf.q_u, 0.2);
  EXPECT_EQ(c.augkf.input_variance0, 3.0);
  EXPECT_EQ(c.augkf.input0, -1.0);
  const nlohmann::json written = to_json(parse_config(document, "ch.json"));
  EXPECT_EQ(written["heading"]["kf"], document["heading"]["kf"]);
  EXPECT_EQ(written["heading"]["augkf"], document["heading"]["augkf"]);
  EXPECT_EQ(parameter_error_of(R"({"surge": {"augkf": {"input_variance0": 0}}})"),
            "nav.json: key 'surge.augkf.input_variance0': expected a number > 0, got 0");
  EXPECT_EQ(parameter_error_of(R"({"surge": {"kf": {"input": "none"}}})"),
            "nav.json: key 'surge.kf.input': expected \"nominal\" or \"command\", got \"none\"");
}

// key_of finds a declared field by where it is, one struct down as well (tune names its keys
// so); a field no declaration binds (V2_given is bookkeeping, not a key) is refused.
TEST(NavigationParameters, KeyOfPlainAndNestedFields) {
  using config_parameters::key_of;
  const auto& parameters = config_sections::navigation_config_parameters();
  EXPECT_EQ(key_of(parameters, &NavigationConfig::sog_sd_mps), "sog_sd_mps");
  EXPECT_EQ(key_of(parameters, &NavigationConfig::gps_bias, &GpsBiasConfig::time_constant_s),
            "gps_bias.time_constant_s");
  EXPECT_EQ(key_of(parameters, &NavigationConfig::process_noise, &ProcessNoiseConfig::sway),
            "process_noise.sway");
  EXPECT_EQ(key_of(parameters, &NavigationConfig::yaw_noise_schedule,
                   &YawNoiseScheduleConfig::full_command_pct),
            "yaw_noise_schedule.full_command_pct");
  EXPECT_THROW(key_of(config_sections::surge_parameters(), &ChannelConfig::V2_given),
               std::logic_error);
}

TEST(ConfigDifference, HoldsWhatChangedAndGivesItBack) {
  const Config base =
      parse_config(nlohmann::json::parse(R"({"surge": {"model": {"a": 0.5}}})"), "base.json");
  Config changed = base;
  changed.surge.noise.V2 = 0.25;
  changed.surge.V2_given = true;
  changed.navigation.process_noise.speed = 0.03;
  const nlohmann::json difference = config_difference(base, changed);
  EXPECT_EQ(difference, nlohmann::json::parse(R"({"surge": {"noise": {"V2": 0.25}},
                                                  "navigation": {"process_noise": {"speed": 0.03}}})"));
  EXPECT_EQ(to_json(parse_config(difference, "difference", base)), to_json(changed));
  EXPECT_EQ(config_difference(base, base), nlohmann::json::object());
}

TEST(Provenance, IsAcceptedIgnoredAndNoOverride) {
  const Config plain = parse_config(nlohmann::json::object(), "a.json");
  const Config recorded = parse_config(
      nlohmann::json::parse(R"({"provenance": {"written_by": "jaia-aie tune", "log": "x.csv"}})"),
      "a.json");
  EXPECT_EQ(to_json(recorded), to_json(plain));
  EXPECT_NE(parameter_error_of(R"({"provenance": 3})").find("key 'provenance': expected an object"),
            std::string::npos);
  const test::ScratchDir scratch;
  const std::string dir = scratch.path().string() + "/";
  for (const char* name : {"p1.json", "p2.json"}) {
    std::ofstream(dir + name) << R"({"provenance": {"log": ")" << name << R"("}})";
  }
  std::vector<std::string> overrides;
  (void)load_configs({dir + "p1.json", dir + "p2.json"}, overrides);
  EXPECT_TRUE(overrides.empty()) << overrides.front();
}

}  // namespace
}  // namespace jaia_aie
