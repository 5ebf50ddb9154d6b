// The navigation filter in replay (replay/navigation_track.hpp): the spill files give the same
// numbers as memory, the new estimates.csv columns and summary.json keys, and evaluate's
// nav/smooth entries.
#include "replay/navigation_track.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/errors.hpp"
#include "common/geodesy.hpp"
#include "common/random.hpp"
#include "jaia_aie/angles.hpp"
#include "log_testing.hpp"
#include "replay/grid_smoother.hpp"
#include "replay/navigation_thread.hpp"
#include "replay/pipeline.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {
namespace {

// A sample of the wrong kind or unit does not compile where a typed one is fused: the velocity
// pair takes a SOG then a COG, a fix's use reads a fix.
static_assert(std::is_invocable_v<decltype(&fuse_velocity_pair), NavigationFilter<double>&,
                                  const NavigationConfig&, const SogSample&, const CogSample&>);
static_assert(!std::is_invocable_v<decltype(&fuse_velocity_pair), NavigationFilter<double>&,
                                   const NavigationConfig&, const CogSample&, const SogSample&>);
static_assert(
    !std::is_invocable_v<decltype(&fix_use_of), const NavigationConfig&, const HeadingSample&>);

// The sample queue spills the variant as raw bytes: every kind reads back as written.
TEST(SpillArray, ReadsBackSamplesOfEveryKind) {
  SpillArray<LogSample> spill(2);
  const auto sample = [](int i) -> LogSample {
    const double t = 0.1 * i;
    switch (i % 5) {
      case 0:
        return FixSample{t, 42.0 + i, -71.0 - i, 4.0f, 0.02f * static_cast<float>(i), 0.9f};
      case 1:
        return HeadingSample{t, 3.0 * i};
      case 2:
        return SogSample{t, 0.5 * i};
      case 3:
        return CogSample{t, 7.0 * i};
      default:
        return CommandSample{t, -2.0 * i};
    }
  };
  for (int i = 0; i < 23; ++i) spill.push_back(sample(i));
  ASSERT_TRUE(spill.spilled());
  for (std::int64_t i = 22; i >= 0; --i) {
    const LogSample expected = sample(static_cast<int>(i));
    const LogSample read = spill[i];
    ASSERT_EQ(read.index(), expected.index()) << i;
    EXPECT_EQ(sample_time(read), sample_time(expected)) << i;
    if (const FixSample* fix = std::get_if<FixSample>(&read)) {
      const FixSample& want = std::get<FixSample>(expected);
      EXPECT_EQ(fix->latitude_deg, want.latitude_deg);
      EXPECT_EQ(fix->longitude_deg, want.longitude_deg);
      EXPECT_EQ(fix->fix_sd_m, want.fix_sd_m);
      EXPECT_EQ(fix->hdop, want.hdop);
    } else if (const CommandSample* command = std::get_if<CommandSample>(&read)) {
      EXPECT_EQ(command->rudder_pct, std::get<CommandSample>(expected).rudder_pct);
    } else if (const CogSample* cog = std::get_if<CogSample>(&read)) {
      EXPECT_EQ(cog->cog_deg, std::get<CogSample>(expected).cog_deg);
    } else if (const SogSample* sog = std::get_if<SogSample>(&read)) {
      EXPECT_EQ(sog->sog_mps, std::get<SogSample>(expected).sog_mps);
    } else {
      EXPECT_EQ(std::get<HeadingSample>(read).heading_deg,
                std::get<HeadingSample>(expected).heading_deg);
    }
  }
}

TEST(SpillArray, ReadsBackWhatWasWrittenInEitherDirection) {
  SpillArray<double> spill(3);  // three in memory: most of the 20 go to the file
  for (int i = 0; i < 20; ++i) spill.push_back(i * 0.5);
  EXPECT_TRUE(spill.spilled());
  ASSERT_EQ(spill.size(), 20);
  for (std::int64_t i = 19; i >= 0; --i) EXPECT_EQ(spill[i], static_cast<double>(i) * 0.5);
  for (std::int64_t i = 0; i < 20; ++i) EXPECT_EQ(spill[i], static_cast<double>(i) * 0.5);
  spill.clear();
  EXPECT_EQ(spill.size(), 0);
  spill.push_back(7.0);
  EXPECT_EQ(spill[0], 7.0);
}

/// What run_circle adds to its noise-free fixes: white noise of σ `sd_m` per axis (seeded), and
/// every `outlier_every`-th fix (0: none) moved `outlier_m` north.
struct CircleFixNoise {
  double sd_m = 0.0;
  int outlier_every = 0;
  double outlier_m = 0.0;
  /// White noise [m/s] on the ground velocity (SOG and COG), along and across the heading.
  double velocity_along_sd = 0.0, velocity_across_sd = 0.0;
};

/// A vehicle on a circle of radius 50 m at 1.5 m/s: GPS at 5 Hz (noise-free unless `noise`),
/// compass at 10 Hz, SOG and COG with the fixes, grid steps every 0.5 s; every estimate of the
/// run, in order. `threaded`: fed through a NavigationThread, as replay does.
std::vector<NavigationEstimates> run_circle(std::size_t chunk, int grid_steps,
                                            bool threaded = false,
                                            std::vector<std::string>* warnings = nullptr,
                                            const CircleFixNoise& noise = {},
                                            nlohmann::json* summary = nullptr,
                                            const Config& config = default_config()) {
  NavigationTrack track(config, true, chunk);
  RandomStream random(25, 1);
  int fixes = 0;
  std::optional<NavigationThread> thread;
  if (threaded) thread.emplace(track);
  auto add_sample = [&](const LogSample& s) {
    if (thread)
      thread->add_sample(s);
    else
      track.add_sample(s);
  };
  const double origin_lat = 42.0, origin_lon = -71.0, radius = 50.0, speed = 1.5;
  const LocalPlane plane(origin_lat, origin_lon);
  auto heading_at = [&](double t) { return speed * t / radius; };  // clockwise from north
  StepEstimates inputs;
  inputs.surge.input.fill(0.8);
  inputs.heading.input.fill(0.1);
  int sample = 0;  // 10 Hz ticks
  for (int k = 0; k < grid_steps; ++k) {
    const double t = 0.5 * k;
    for (; sample * 0.1 <= t + 1e-12; ++sample) {
      const double ts = sample * 0.1, psi = heading_at(ts);
      add_sample(HeadingSample{ts, wrap_360(psi * kDegreesPerRadian)});
      if (sample % 2 != 0) continue;
      // The centre of the circle lies to starboard of the start (0, 0) heading north.
      double north = radius * std::sin(psi), east = radius * (1.0 - std::cos(psi));
      north += noise.sd_m * random.normal();
      east += noise.sd_m * random.normal();
      if (noise.outlier_every > 0 && ++fixes % noise.outlier_every == 0) north += noise.outlier_m;
      double lat = 0.0, lon = 0.0;
      plane.reverse(north, east, lat, lon);
      add_sample(FixSample{ts, lat, lon});
      // Drawn only when asked for, so the fixes' noise of the other tests stays as it was.
      const bool noisy_velocity = noise.velocity_along_sd > 0.0 || noise.velocity_across_sd > 0.0;
      const double along =
          speed + (noisy_velocity ? noise.velocity_along_sd * random.normal() : 0.0);
      const double across = noisy_velocity ? noise.velocity_across_sd * random.normal() : 0.0;
      add_sample(SogSample{ts, std::hypot(along, across)});
      add_sample(CogSample{ts, wrap_360((psi + std::atan2(across, along)) * kDegreesPerRadian)});
    }
    GridStep g;
    g.k = k;
    g.t_s = t;
    g.origin_lat_deg = origin_lat;
    g.origin_lon_deg = origin_lon;
    const double psi = heading_at(t);
    g.true_north_m = radius * std::sin(psi);
    g.true_east_m = radius * (1.0 - std::cos(psi));
    g.true_heading_rad = psi;
    g.true_speed_mps = speed;
    if (thread) {
      thread->step(g, track.inputs(inputs));
    } else {
      track.step(g);
      track.hold_inputs(inputs);
    }
  }
  if (thread) thread->finish();
  track.smooth();
  if (warnings) *warnings = track.warnings();
  if (summary) *summary = track.summary_json();
  std::vector<NavigationEstimates> out;
  for (std::int64_t k = 0; k < track.grid_steps(); ++k) out.push_back(track.next_smoothed());
  return out;
}

TEST(NavigationThread, GivesTheSingleThreadedNumbersBitForBit) {
  // ~8000 samples and 400 steps: several of the thread's batches (4096 samples each).
  const auto threaded = run_circle(7, 400, true);
  const auto direct = run_circle(7, 400);
  ASSERT_EQ(threaded.size(), 400u);
  ASSERT_EQ(threaded.size(), direct.size());
  for (std::size_t k = 0; k < threaded.size(); ++k)
    EXPECT_EQ(std::memcmp(&threaded[k], &direct[k], sizeof(NavigationEstimates)), 0) << k;
}

TEST(NavigationThread, PassesTheThreadsErrorOnInsteadOfHanging) {
  // The spills open their temporary file on the thread, at the first full chunk of 7.
  const char* saved = std::getenv("TMPDIR");
  const std::string restore = saved != nullptr ? saved : "";
  ::setenv("TMPDIR", "/nonexistent/jaia-aie-test", 1);
  try {
    run_circle(7, 400, true);
    ADD_FAILURE() << "the thread's error was lost";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("temporary file"), std::string::npos) << error.what();
  }
  if (saved != nullptr)
    ::setenv("TMPDIR", restore.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
}

TEST(NavigationTrack, SpilledForwardPassSmoothsToTheSameNumbersAsInMemory) {
  // 400 grid steps, ~2000 samples and ~2000 records: a chunk of 7 spills every array many
  // times over (at chunk boundaries in both directions); 1 << 20 keeps everything in memory.
  const auto spilled = run_circle(7, 400);
  const auto in_memory = run_circle(std::size_t{1} << 20, 400);
  ASSERT_EQ(spilled.size(), 400u);
  ASSERT_EQ(spilled.size(), in_memory.size());
  for (std::size_t k = 0; k < spilled.size(); ++k) {
    // Bit for bit: the same operations on the same numbers (the records are raw bytes).
    EXPECT_EQ(std::memcmp(&spilled[k], &in_memory[k], sizeof(NavigationEstimates)), 0) << k;
  }
  // And the smoother is worth having on this noise-free circle: after the start (the first
  // fix is at the origin with P0's 10 m), the smoothed track is within 0.5 m of the circle.
  for (std::size_t k = 40; k < spilled.size(); ++k) {
    const double psi = 1.5 * 0.5 * static_cast<double>(k) / 50.0;
    EXPECT_NEAR(spilled[k].smooth.north_m, 50.0 * std::sin(psi), 0.5) << k;
    EXPECT_NEAR(spilled[k].smooth.east_m, 50.0 * (1.0 - std::cos(psi)), 0.5) << k;
  }
}

TEST(Replay, NavigationColumnsSummaryAndTracks) {
  ScratchDir dir;
  ReplayOptions options = synthetic_replay_options(dir);
  const ReplayResult result = run_replay(default_config(), options);
  const auto rows = read_csv(dir.file("out/estimates.csv"));
  const auto& header = rows[0];
  for (const char* e : {"nav", "smooth"}) {
    for (const std::string name :
         {"north_", "east_", "lat_", "lon_", "heading_", "speed_", "course_", "sd_north_",
          "sd_east_", "sd_heading_", "sd_speed_"}) {
      const std::string unit = name.find("heading") != std::string::npos ||
                                       name.find("course") != std::string::npos || name == "lat_" ||
                                       name == "lon_"
                                   ? "_deg"
                               : name.find("speed") != std::string::npos ? "_mps"
                                                                         : "_m";
      column_index(header, name + e + unit);
    }
    column_index(header, std::string("status_") + e);
  }
  const std::size_t dS = column_index(header, "dS_smooth_m");
  column_index(header, "dtheta_smooth_rad");
  EXPECT_EQ(rows[1][dS], "");  // k = 0: no increment
  EXPECT_FALSE(rows[2][dS].empty());
  const auto& navigation = result.summary["navigation"];
  EXPECT_EQ(navigation["input_source"]["surge"], "none");  // the default (config.hpp)
  EXPECT_EQ(navigation["divergence"]["count"].get<int>(), 0);
  EXPECT_TRUE(navigation["divergence"]["times_s"].is_array());
  for (const char* sensor : {"gps", "heading", "sog", "cog", "velocity"})
    for (const char* key : {"fused", "rejected", "reset", "innovation_rms", "mean_nis"})
      EXPECT_TRUE(navigation["sensors"][sensor].contains(key)) << sensor << " " << key;
  EXPECT_GT(navigation["sensors"]["gps"]["fused"].get<int>(), 0);
  // The noise in use, nulls resolved: the defaults carry the GPS bias, not the compass's.
  EXPECT_EQ(navigation["noise"]["gps_sd_m"].get<double>(), kFixWhiteSdM);
  EXPECT_EQ(navigation["noise"]["heading_sd_deg"].get<double>(), kCompassWholeSdDeg);
  EXPECT_GT(navigation["noise"]["process_noise"]["yaw"].get<double>(), 0.0);
  const auto& truth = result.summary["truth"];
  for (const char* metric : {"position_m", "heading_deg", "speed_mps", "dS_m", "dtheta_rad"})
    for (const char* e : {"nav", "smooth"})
      EXPECT_TRUE(truth["rmse"][metric][e].is_number()) << metric << " " << e;
  EXPECT_TRUE(truth["consistency"]["smooth"]["position_inside_95_ellipse"].is_number());
}

// What replay warns of after the run is kept in summary.json's `warnings`, the same texts, so
// that the report (and anyone reading the files) sees it with -q too: fixes of 5 cm where the
// filter assumes an M8's 1.49 m give a GPS mean NIS per degree of freedom near 0.001, far below
// the bound 0.148.
TEST(Replay, SummaryKeepsWhatReplayWarnedOf) {
  ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 300;
  log.gps_noise_m = 0.05;
  ReplayOptions options;
  options.log_path = write_synthetic_log_file(dir.file("precise.csv"), log);
  options.output_dir = dir.file("out");
  options.warnings = false;
  const ReplayResult result = run_replay(default_config(), options);
  std::ifstream file(dir.file("out/summary.json"));
  const nlohmann::json written = nlohmann::json::parse(file);
  ASSERT_TRUE(written.at("warnings").is_array());
  EXPECT_EQ(written.at("warnings").get<std::vector<std::string>>(), result.fault_warnings);
  bool gps = false;
  for (const std::string& w : result.fault_warnings)
    gps = gps || w.find("navigation gps: mean NIS") != std::string::npos;
  EXPECT_TRUE(gps) << written.at("warnings");
}

// summary.json's navigation.noise (and tune's "chosen", the same JSON) names the configuration's
// own keys: its values, each changed to one no other leaf has (flags flipped) and set under its
// key in a configuration, are shown again each under its key. The parser refuses a key it does
// not know, so a key spelled apart from its declaration fails here, and a value shown under
// another member's key too.
TEST(Config, NavigationNoiseJsonNamesTheDeclaredKeys) {
  const Config defaults = parse_config(nlohmann::json::object(), "defaults.json");
  const nlohmann::json shown =
      navigation_noise_json(defaults.navigation, navigation_settings(defaults));
  nlohmann::json changed = shown.flatten();  // {"/process_noise/speed": value, ...}
  ASSERT_EQ(changed.size(), 20u) << shown;
  std::vector<double> numbers;
  double factor = 1.0;
  for (auto& leaf : changed.items()) {
    if (leaf.value().is_boolean()) {
      leaf.value() = !leaf.value().get<bool>();
    } else {
      factor += 0.1;
      leaf.value() = (leaf.value().get<double>() + 0.01) * factor;
      numbers.push_back(leaf.value().get<double>());
    }
  }
  std::sort(numbers.begin(), numbers.end());
  ASSERT_EQ(std::adjacent_find(numbers.begin(), numbers.end()), numbers.end()) << changed;
  const nlohmann::json expected = changed.unflatten();
  const Config config = parse_config({{"navigation", expected}}, "changed.json");
  EXPECT_EQ(navigation_noise_json(config.navigation, navigation_settings(config)), expected);
}

TEST(Config, NavigationInputSourceKeys) {
  const Config config =
      parse_config(nlohmann::json::parse(R"({"navigation": {"input_source": {"surge": "aie",
                               "heading": "augkf"}, "gps_sd_m": 3}})"),
                   "test.json");
  EXPECT_EQ(config.navigation.input_source.surge, InputSource::kAie);
  EXPECT_EQ(config.navigation.input_source.heading, InputSource::kAugkf);
  EXPECT_EQ(config.navigation.gps_sd_m, 3.0);
  EXPECT_EQ(parse_config(to_json(config), "round trip").navigation.input_source.heading,
            InputSource::kAugkf);
  try {
    parse_config(nlohmann::json::parse(R"({"navigation": {"input_source": {"surge": "gps"}}})"),
                 "bad.json");
    FAIL() << "an unknown input source was accepted";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("navigation.input_source.surge"), std::string::npos)
        << error.what();
  }
}

// Unset, the fix's and the compass's σ follow their bias states: the white part when the state
// carries the rest, the whole error when it does not (counting a bias twice, or not at all,
// would mis-weight the sensor); a value set is kept whatever the states; null round-trips.
TEST(Config, SensorSigmasFollowTheBiasStates) {
  const auto parse = [](const char* text) {
    return parse_config(nlohmann::json::parse(text), "test.json").navigation;
  };
  const NavigationConfig defaults = parse("{}");
  EXPECT_EQ(fix_sd_m(defaults), kFixWhiteSdM);
  EXPECT_EQ(compass_sd_deg(defaults), kCompassWholeSdDeg);  // compass_bias is off by default
  EXPECT_EQ(compass_sd_deg(parse(R"({"navigation": {"compass_bias": true}})")), kCompassWhiteSdDeg);
  const NavigationConfig without =
      parse(R"({"navigation": {"gps_bias": {"enabled": false}, "compass_bias": false}})");
  EXPECT_EQ(fix_sd_m(without), kFixWholeSdM);
  EXPECT_EQ(compass_sd_deg(without), kCompassWholeSdDeg);
  const NavigationConfig set =
      parse(R"({"navigation": {"gps_sd_m": 3, "heading_sd_deg": 0.5, "compass_bias": false}})");
  EXPECT_EQ(fix_sd_m(set), 3.0);
  EXPECT_EQ(compass_sd_deg(set), 0.5);
  const Config config = parse_config(nlohmann::json::object(), "defaults");
  const Config round_trip = parse_config(to_json(config), "round trip");
  EXPECT_FALSE(round_trip.navigation.gps_sd_m.has_value());
  EXPECT_FALSE(round_trip.navigation.heading_sd_deg.has_value());
  EXPECT_TRUE(to_json(config)["navigation"]["heading_sd_deg"].is_null());
}

// The compass bias's prior reaches the filter's P0 in radians² (default: the data sheet's 3°),
// a bad one is refused by its key, and the value round-trips.
TEST(Config, CompassBiasPriorSetsTheFiltersInitialVariance) {
  const auto bias_variance = [](const Config& config) {
    return navigation_settings(config).P0_diagonal(kNavCompassBias);
  };
  const double deg2 = kRadiansPerDegree * kRadiansPerDegree;
  const Config defaults = parse_config(nlohmann::json::object(), "defaults");
  EXPECT_EQ(defaults.navigation.compass_bias_sd_deg, kCompassBiasSdDeg);
  EXPECT_NEAR(bias_variance(defaults), 9.0 * deg2, 1e-15);
  const Config set = parse_config(
      nlohmann::json::parse(R"({"navigation": {"compass_bias_sd_deg": 1.5}})"), "test.json");
  EXPECT_NEAR(bias_variance(set), 2.25 * deg2, 1e-15);
  EXPECT_EQ(parse_config(to_json(set), "round trip").navigation.compass_bias_sd_deg, 1.5);
  for (const char* bad : {"0", "-2", "\"3\"", "null"})
    expect_navigation_value_refused("compass_bias_sd_deg", bad, "navigation.compass_bias_sd_deg");
}

// The velocity vector's switch (on by default, with the compass-bias state off) round-trips.
TEST(Config, VelocityVectorKey) {
  const Config defaults = parse_config(nlohmann::json::object(), "defaults");
  EXPECT_FALSE(navigation_settings(defaults).compass_bias);
  EXPECT_TRUE(defaults.navigation.velocity_vector);
  const Config set = parse_config(
      nlohmann::json::parse(R"({"navigation": {"velocity_vector": false}})"), "test.json");
  EXPECT_FALSE(set.navigation.velocity_vector);
  EXPECT_FALSE(parse_config(to_json(set), "round trip").navigation.velocity_vector);
  try {
    parse_config(nlohmann::json::parse(R"({"navigation": {"velocity_vector": 1}})"), "bad.json");
    ADD_FAILURE() << "a number was accepted for navigation.velocity_vector";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("navigation.velocity_vector"), std::string::npos)
        << error.what();
  }
}

// A noise-free circle: every sensor's innovations are far smaller than the noise the filter
// assumes, so the GPS's mean NIS per degree of freedom falls below χ²(10)/10's 0.1 % quantile
// (0.148) and a warning says so; nothing diverges on it.
TEST(NavigationTrack, WarnsWhenASensorsMeanNisIsFarFromOne) {
  std::vector<std::string> warnings;
  nlohmann::json summary;
  run_circle(1024, 200, false, &warnings, {}, &summary);
  bool gps = false;
  for (const std::string& w : warnings) {
    EXPECT_EQ(w.find("diverged"), std::string::npos) << w;
    gps = gps || w.find("navigation gps: mean NIS") != std::string::npos;
  }
  EXPECT_TRUE(gps) << warnings.size() << " warnings";
  // summary.json says what the warning used, for the report to mark the same values: the
  // bounds per degree of freedom, each sensor's degrees of freedom and its gate.
  const nlohmann::json& sensors = summary.at("sensors");
  const double low = summary.at("mean_nis_bounds_per_dof").at(0).get<double>();
  const double high = summary.at("mean_nis_bounds_per_dof").at(1).get<double>();
  const double gps_nis = sensors.at("gps").at("mean_nis").get<double>();
  const int gps_dof = sensors.at("gps").at("degrees_of_freedom").get<int>();
  EXPECT_EQ(gps_dof, 2);
  EXPECT_TRUE(gps_nis < low * gps_dof || gps_nis > high * gps_dof) << gps_nis;
  EXPECT_EQ(sensors.at("velocity").at("degrees_of_freedom").get<int>(), 2);
  EXPECT_EQ(sensors.at("heading").at("degrees_of_freedom").get<int>(), 1);
  EXPECT_EQ(sensors.at("velocity").at("gate").get<double>(), kChiSquare999TwoDof);
  EXPECT_EQ(sensors.at("heading").at("gate").get<double>(), kChiSquare999OneDof);
}

/// The GPS's mean NIS per degree of freedom and the warnings of a noisy circle (σ 1.49 m, the
/// filter's own autonomous-fix σ) with 15 m outliers every `outlier_every`-th fix.
double circle_gps_nis(int outlier_every, std::vector<std::string>& warnings, nlohmann::json& gps) {
  nlohmann::json summary;
  run_circle(1024, 1200, false, &warnings, {1.49, outlier_every, 15.0}, &summary);
  gps = summary["sensors"]["gps"];
  return gps["mean_nis"].get<double>() / 2.0;
}

// Mean NIS over the accepted updates (Bar-Shalom's consistency check), rejections counted
// apart. 600 s of 5 Hz fixes at the σ the filter assumes, and 15 m outliers in 0.5 % of them:
// each outlier's NIS is ~(15 / 1.6)² ≈ 90 before the gate, so averaged in, 15 of them would lift
// the mean per dof by ~0.2 from ~1; the check must not depend on them at all. Accepted, the
// GPS's mean NIS per dof stays in [0.5, 1.5] (a correlated GPS-bias state and 3000 innovations:
// a consistent filter's is 1 within ~±0.2) and moves by under 0.05 (the outliers are rejected, the
// fixes between them the same), every outlier is rejected, and the rejected share (0.5 %, under
// the warning's 1 %) is not warned about; with outliers in 5 % of the fixes it is.
TEST(NavigationTrack, MeanNisAveragesTheAcceptedUpdatesAndRejectionsAreCountedApart) {
  std::vector<std::string> warnings;
  nlohmann::json gps;
  const double clean = circle_gps_nis(0, warnings, gps);
  EXPECT_GE(clean, 0.5);
  EXPECT_LE(clean, 1.5);
  EXPECT_EQ(gps["nis_updates"].get<long long>(),
            gps["fused"].get<long long>() - gps["reset"].get<long long>());
  const auto tested = [&] {
    return gps["fused"].get<long long>() + gps["rejected"].get<long long>();
  };
  const double with_outliers = circle_gps_nis(200, warnings, gps);
  EXPECT_GE(gps["rejected"].get<long long>(), tested() / 200);
  EXPECT_NEAR(with_outliers, clean, 0.05);
  EXPECT_FALSE(has_warning(warnings, "navigation gps: mean NIS")) << with_outliers;
  EXPECT_FALSE(has_warning(warnings, "updates rejected by the gate"));
  circle_gps_nis(20, warnings, gps);
  EXPECT_GE(gps["rejected"].get<long long>(), tested() / 20);
  EXPECT_TRUE(has_warning(warnings, "navigation gps: ")) << warnings.size() << " warnings";
  EXPECT_TRUE(has_warning(warnings, "updates rejected by the gate"));
  std::printf("GPS mean NIS per dof: clean %.3f, 0.5 %% outliers %.3f (accepted updates)\n", clean,
              with_outliers);
}

// The velocity vector's innovations in the filter's heading frame (summary.json's
// `heading_frame`, the warnings): a rotation of the same innovations, so along² + across² is
// twice the per-axis innovation RMS² (to rounding), and white velocity noise of 0.3 m/s (six
// times the filter's σ of 0.05 m/s, which no model can follow) shows on the axis it is on: its
// innovations there at least twice those of the other axis and twice their predicted σ.
TEST(NavigationTrack, TheVelocityWarningSaysWhichWayAcrossOrAlongTheHeadingItIsOff) {
  for (const bool across : {true, false}) {
    std::vector<std::string> warnings;
    nlohmann::json summary;
    CircleFixNoise noise{1.49};
    (across ? noise.velocity_across_sd : noise.velocity_along_sd) = 0.3;
    run_circle(1024, 1200, false, &warnings, noise, &summary);
    const nlohmann::json& velocity = summary.at("sensors").at("velocity");
    const nlohmann::json& frame = velocity.at("heading_frame");
    const double rms = velocity.at("innovation_rms").get<double>();
    const double along_rms = frame.at("innovation_rms_along").get<double>();
    const double across_rms = frame.at("innovation_rms_across").get<double>();
    EXPECT_NEAR(along_rms * along_rms + across_rms * across_rms, 2.0 * rms * rms, 1e-9 * rms * rms);
    const double noisy = across ? across_rms : along_rms, quiet = across ? along_rms : across_rms;
    const double predicted =
        frame.at(across ? "predicted_sd_across" : "predicted_sd_along").get<double>();
    EXPECT_GT(noisy, 2.0 * quiet) << (across ? "across" : "along");
    EXPECT_GT(noisy, 2.0 * predicted) << (across ? "across" : "along");
    EXPECT_TRUE(has_warning(warnings, "navigation velocity: "));
    EXPECT_TRUE(has_warning(warnings, "; along the heading ")) << warnings.size() << " warnings";
    std::printf("velocity noise %s: along %.3f m/s (%.3f predicted), across %.3f (%.3f)\n",
                across ? "across" : "along", along_rms,
                frame.at("predicted_sd_along").get<double>(), across_rms,
                frame.at("predicted_sd_across").get<double>());
  }
}

// summary.json's log-likelihood of the innovations, log N(ν; 0, S) summed: the standard
// likelihood, so for fixes made with white noise of σ 1.49 m it is highest for the filter told
// 1.49 m, not half or twice that (maximum likelihood; 3,000 fixes make the margins many nats);
// and the total is the sensors' sum, over the same terms.
TEST(NavigationTrack, TheLogLikelihoodOfTheInnovationsPrefersTheTrueFixNoise) {
  std::map<double, double> gps_log_likelihood;
  for (const double told : {0.75, 1.49, 3.0}) {
    Config config = default_config();
    config.navigation.gps_sd_m = told;
    nlohmann::json summary;
    run_circle(1024, 1200, false, nullptr, {1.49}, &summary, config);
    gps_log_likelihood[told] = summary.at("sensors").at("gps").at("log_likelihood").get<double>();
    double total = 0.0;
    std::int64_t terms = 0;
    for (const auto& [name, sensor] : summary.at("sensors").items()) {
      total += sensor.at("log_likelihood").get<double>();
      terms += sensor.at("log_likelihood_terms").get<std::int64_t>();
    }
    EXPECT_NEAR(summary.at("log_likelihood").at("total").get<double>(), total,
                1e-9 * std::fabs(total));
    EXPECT_EQ(summary.at("log_likelihood").at("terms").get<std::int64_t>(), terms);
    // Every fix but the first (which re-initialises from a guess) is a term.
    const nlohmann::json& gps = summary.at("sensors").at("gps");
    EXPECT_EQ(gps.at("log_likelihood_terms").get<std::int64_t>(),
              gps.at("fused").get<std::int64_t>() + gps.at("rejected").get<std::int64_t>() - 1);
  }
  EXPECT_GT(gps_log_likelihood[1.49], gps_log_likelihood[0.75] + 100.0);
  EXPECT_GT(gps_log_likelihood[1.49], gps_log_likelihood[3.0] + 100.0);
  std::printf("GPS log-likelihood, told 0.75 / 1.49 / 3.0 m: %.0f / %.0f / %.0f\n",
              gps_log_likelihood[0.75], gps_log_likelihood[1.49], gps_log_likelihood[3.0]);
}

}  // namespace
}  // namespace jaia_aie::test

namespace jaia_aie::test {
namespace {

/// The grid smoother's estimate at grid step k against rts_smooth's over every record: 1e-9
/// relative (plus 1e-9 absolute for entries near zero); the same estimate, composed in another
/// order, differs by round-off only.
void expect_near_rts(const SmoothedEstimate<double, NavigationFilter<double>::kStates>& r,
                     const NavigationFilter<double>::Vector& x,
                     const NavigationFilter<double>::Matrix& P, std::int64_t k) {
  for (int i = 0; i < NavigationFilter<double>::kStates; ++i) {
    const double difference = i == kNavHeading ? wrap_pi(x(i) - r.state(i)) : x(i) - r.state(i);
    EXPECT_LE(std::fabs(difference), 1e-9 * (1.0 + std::fabs(r.state(i)))) << k << " " << i;
  }
  EXPECT_LE((P - r.covariance).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + r.covariance.norm())) << k;
}

/// Forward records of a navigation filter on a noisy circle (GPS 5 Hz, compass 10 Hz), every
/// fifth marked as a grid step; the heading starts 170° off so that it crosses the ±180° seam.
TEST(GridSmoother, MatchesRtsSmoothOverEveryRecordAtTheGridSteps) {
  using Filter = NavigationFilter<double>;
  NavigationSettings<double> settings = default_navigation_settings<double>(InputSource::kNone);
  settings.x0(kNavHeading) = 170.0 * kRadiansPerDegree;
  Filter filter(settings);
  RandomStream noise(11, 0);
  std::vector<Filter::Record> records;
  std::vector<std::int64_t> grid;
  GridSmoother<Filter::kStates> smoother(5);    // spills
  GridSmoother<Filter::kStates> from_views(5);  // the same records read in place
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.1 * i, psi = wrap_pi(-3.0 + 1.5 * t / 40.0);
    filter.predict_to(t);
    filter.fuse_heading(wrap_pi(psi + kRadiansPerDegree * noise.normal()),
                        kRadiansPerDegree * kRadiansPerDegree);
    if (i % 2 == 0)
      filter.fuse_gps(40.0 * std::sin(1.5 * t / 40.0) + 1.5 * noise.normal(),
                      40.0 * (1.0 - std::cos(1.5 * t / 40.0)) + 1.5 * noise.normal(), 2.25, 2.25);
    records.push_back(filter.record());
    const std::int64_t k = i % 5 == 0 ? i / 5 : -1;
    grid.push_back(k);
    smoother.add(records.back(), k);
    from_views.add(filter.record_view(), k);
  }
  std::vector<SmoothedEstimate<double, Filter::kStates>> reference(records.size());
  rts_smooth(records.data(), records.size(), reference.data());
  std::int64_t checked = 0;
  std::vector<Filter::Vector> states;
  std::vector<Filter::Matrix> covariances;
  smoother.smooth([&](std::int64_t k, const Filter::Vector& x, const Filter::Matrix& P, Status) {
    expect_near_rts(reference[static_cast<std::size_t>(k * 5)], x, P, k);
    ++checked;
    states.push_back(x);
    covariances.push_back(P);
  });
  EXPECT_EQ(checked, 600);
  // A view is the record's numbers in place: the same smoother bit for bit.
  std::size_t i = 0;
  from_views.smooth([&](std::int64_t k, const Filter::Vector& x, const Filter::Matrix& P, Status) {
    ASSERT_LT(i, states.size());
    EXPECT_TRUE(x == states[i] && P == covariances[i]) << k;
    ++i;
  });
  EXPECT_EQ(i, states.size());
}

/// The records the fixed-point composition cannot take go through as single RTS steps: a GPS
/// jump of 30 m for 20 s (rejected, then the position reset: change_rank −1) and a duplicated
/// time with more columns than a record keeps (−1 as well); and a 60 s outage. Same 1e-9 bar
/// (measured: ≤ 1.1e-12).
TEST(GridSmoother, MatchesRtsSmoothAcrossResetsAndDuplicatedTimes) {
  using Filter = NavigationFilter<double>;
  Filter filter(default_navigation_settings<double>(InputSource::kNone));
  RandomStream noise(12, 0);
  std::vector<Filter::Record> records;
  GridSmoother<Filter::kStates> smoother(7);  // spills
  int dense_changes = 0;
  for (int i = 0; i < 4000; ++i) {
    const double t = 0.1 * i, psi = wrap_pi(0.5 + 1.5 * t / 40.0);
    filter.predict_to(t);
    filter.fuse_heading(wrap_pi(psi + kRadiansPerDegree * noise.normal()),
                        kRadiansPerDegree * kRadiansPerDegree);
    const bool outage = t >= 250.0 && t < 310.0;
    const double jump = t >= 100.0 && t < 120.0 ? 30.0 : 0.0;
    const double north = 40.0 * std::sin(1.5 * t / 40.0) + jump;
    const double east = 40.0 * (1.0 - std::cos(1.5 * t / 40.0));
    if (i % 2 == 0 && !outage) {
      filter.fuse_gps(north + 1.5 * noise.normal(), east + 1.5 * noise.normal(), 2.25, 2.25);
      if (i % 50 == 0)  // the same fix three more times: 1 + 2 + 2 + 2 columns > 6
        for (int repeat = 0; repeat < 3; ++repeat)
          filter.fuse_gps(north + 1.5 * noise.normal(), east + 1.5 * noise.normal(), 2.25, 2.25);
    }
    records.push_back(filter.record());
    if (i > 0 && records.back().change_rank < 0) ++dense_changes;
    smoother.add(records.back(), i % 5 == 0 ? i / 5 : -1);
  }
  EXPECT_GT(filter.counts(kSensorGps).resets, 0);
  EXPECT_GT(dense_changes, 10);  // the resets and the repeated fixes
  std::vector<SmoothedEstimate<double, Filter::kStates>> reference(records.size());
  rts_smooth(records.data(), records.size(), reference.data());
  std::int64_t checked = 0;
  smoother.smooth([&](std::int64_t k, const Filter::Vector& x, const Filter::Matrix& P, Status) {
    expect_near_rts(reference[static_cast<std::size_t>(k * 5)], x, P, k);
    ++checked;
  });
  EXPECT_EQ(checked, 800);
}

}  // namespace
}  // namespace jaia_aie::test
