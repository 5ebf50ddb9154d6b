// Track reconstruction (docs/algorithm.md §5), the replay outputs and the evaluation.
#include "replay/pipeline.hpp"
#include "jaia_aie/angles.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.hpp"
#include "log_testing.hpp"
#include "replay/navigation_track.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Track, ConstantIncrementsTraceAChordPolygonOnTheKnownCircle) {
  // Constant ΔS and Δθ > 0 (clockwise) from the origin heading north: every vertex lies on the
  // circle of radius R = ΔS / (2 sin(Δθ/2)) centred R metres east, and n = 2π/Δθ steps close it.
  const double dS = 0.7, dtheta = 2.0 * kPi<double> / 90.0;
  const double radius = dS / (2.0 * std::sin(dtheta / 2.0));
  TrackPoint p{0.0, 0.0, 0.0};
  for (int k = 1; k <= 90; ++k) {
    p = advance_track(p, dS, dtheta);
    // Round-off of 90 additions of O(1) terms: 1e-12 m is ample.
    EXPECT_NEAR(std::hypot(p.north_m, p.east_m - radius), radius, 1e-12) << k;
    // Vertex k at the central angle k Δθ.
    EXPECT_NEAR(p.north_m, radius * std::sin(k * dtheta), 1e-12) << k;
    EXPECT_NEAR(p.east_m, radius * (1.0 - std::cos(k * dtheta)), 1e-12) << k;
  }
  EXPECT_NEAR(p.north_m, 0.0, 1e-12);
  EXPECT_NEAR(p.east_m, 0.0, 1e-12);
  EXPECT_NEAR(p.heading_rad, 2.0 * kPi<double>, 1e-12);
}

TEST(Track, StraightLineAtAFixedHeading) {
  TrackPoint p{5.0, -2.0, 30.0 * kDeg};
  for (int k = 0; k < 10; ++k) p = advance_track(p, 1.5, 0.0);
  EXPECT_NEAR(p.north_m, 5.0 + 15.0 * std::cos(30.0 * kDeg), 1e-12);
  EXPECT_NEAR(p.east_m, -2.0 + 15.0 * std::sin(30.0 * kDeg), 1e-12);
}

GridStep grid_step(std::int64_t k, double north, double east, double heading_rad,
                   double previous_north, double previous_east, double previous_heading) {
  GridStep g;
  g.k = k;
  g.t_s = 0.5 * static_cast<double>(k);
  g.north_meas_m = north;
  g.east_meas_m = east;
  g.heading_meas_rad = heading_rad;
  g.dS_gps_difference_m = k == 0 ? kNaN : std::hypot(north - previous_north, east - previous_east);
  g.dS_meas_m = g.dS_gps_difference_m;
  g.dS_sog_m = kNaN;
  g.dtheta_meas_rad = k == 0 ? kNaN : wrap_pi(heading_rad - previous_heading);
  g.throttle_pct = g.rudder_pct = g.sog_mps = kNaN;
  g.true_north_m = north;
  g.true_east_m = east;
  g.true_heading_rad = heading_rad;
  g.true_speed_mps = g.true_thrust_n = g.true_yaw_torque_nm = kNaN;
  g.origin_lat_deg = 42.0;
  g.origin_lon_deg = -71.0;
  g.held_north_m = north;
  g.held_east_m = east;
  g.held_heading_rad = heading_rad;
  return g;
}

// The navigation filter's "nominal" input is the known-input KF's, whatever that is: the constant
// kf.nominal_input, or the logged command through kf.command_* (held between samples, 0 inside
// the dead band) with kf.input "command".
TEST(Pipeline, NominalNavigationInputIsTheKnownInputKfsInput) {
  Config config = default_config();
  config.heading.kf.input = KfInput::kCommand;
  config.heading.kf.command_scale = 0.02;
  config.heading.kf.command_offset = -0.5;
  config.heading.kf.command_dead_band = 3.0;
  config.surge.kf.nominal_input = 0.7;
  ReplayPipeline pipeline(config, SurgeMeasurement::kGpsDifference, false);
  const double rudder[] = {kNaN, 40.0, kNaN, -2.0, -30.0};
  const double expected[] = {0.0, 0.02 * 39.5, 0.02 * 39.5, 0.0, 0.02 * -30.5};
  for (int k = 0; k < 5; ++k) {
    GridStep g = grid_step(k, 0.5 * k, 0.0, 0.0, 0.0, 0.0, 0.0);
    g.rudder_pct = rudder[k];
    const StepEstimates& e = pipeline.step(g);
    EXPECT_DOUBLE_EQ(navigation_input(InputSource::kNominal, e.heading), expected[k]) << k;
    EXPECT_EQ(navigation_input(InputSource::kNominal, e.surge), 0.7) << k;
    EXPECT_EQ(navigation_input(InputSource::kNone, e.heading), 0.0) << k;
  }
}

TEST(Pipeline, TracksIntegrateTheFilteredIncrementsFromTheFirstFix) {
  // A circle driven by the pipeline: the tracks must equal an independent integration of the
  // increments the pipeline reports, starting at the measured position and heading of step 0.
  ReplayPipeline pipeline(default_config(), SurgeMeasurement::kGpsDifference, true);
  const double radius = 20.0, rate = 0.05;  // rad per step
  double pn = 0.0, pe = 0.0, ph = 0.0;
  std::array<TrackPoint, kEstimatorCount> expected{};
  for (int k = 0; k < 200; ++k) {
    const double angle = rate * k;
    const double north = 3.0 + radius * std::sin(angle);
    const double east = -1.0 + radius * (1.0 - std::cos(angle));
    const double heading = std::remainder(angle, 2.0 * kPi<double>);
    const StepEstimates& e = pipeline.step(grid_step(k, north, east, heading, pn, pe, ph));
    for (int est = kAie; est < kEstimatorCount; ++est) {
      if (k == 0) {
        expected[est] = {north, east, heading};
      } else {
        const double mid = expected[est].heading_rad + 0.5 * e.heading.increment[est];
        expected[est].north_m += e.surge.increment[est] * std::cos(mid);
        expected[est].east_m += e.surge.increment[est] * std::sin(mid);
        expected[est].heading_rad += e.heading.increment[est];
      }
      EXPECT_NEAR(e.north_m[est], expected[est].north_m, 1e-9) << k;
      EXPECT_NEAR(e.east_m[est], expected[est].east_m, 1e-9) << k;
      double heading_deg = std::fmod(expected[est].heading_rad / kDeg, 360.0);
      if (heading_deg < 0.0) heading_deg += 360.0;
      EXPECT_NEAR(e.heading_deg[est], heading_deg, 1e-9) << k;
      // The tangent plane round trip: back to the same latitude/longitude as GeographicLib.
      const auto [lat, lon] = geodetic(42.0, -71.0, e.north_m[est], e.east_m[est]);
      EXPECT_NEAR(e.lat_deg[est], lat, 1e-12);
      EXPECT_NEAR(e.lon_deg[est], lon, 1e-12);
    }
    pn = north;
    pe = east;
    ph = heading;
  }
  EXPECT_EQ(pipeline.steps(), 200);
  // Truth equals the measurements here, so the measured errors vanish.
  EXPECT_NEAR(pipeline.truth().position_m[kMeasured].rms(), 0.0, 1e-12);
  EXPECT_NEAR(pipeline.truth().dS_m[kMeasured].rms(), 0.0, 1e-12);
  EXPECT_NEAR(pipeline.truth().dtheta_rad[kMeasured].rms(), 0.0, 1e-12);
  EXPECT_EQ(pipeline.truth().dS_m[kMeasured].skipped(), 1);  // k = 0
}

TEST(Pipeline, LocalCartesianRoundTripOfTheMeasuredTrack) {
  // Fixes exactly on the grid: the measured track converted back gives the logged lat/lon.
  ScratchDir dir;
  std::string log = "time_s,lat_deg,lon_deg,heading_deg\n";
  std::vector<std::pair<double, double>> fixes;
  for (int i = 0; i <= 20; ++i) {
    const auto [lat, lon] = geodetic(-33.9, 151.2, 30.0 * i, -12.0 * i);  // 700 m, southern
    fixes.emplace_back(lat, lon);
    log += std::to_string(i) + "," + fixed(lat, 12) + "," + fixed(lon, 12) + ",90\n";
  }
  Config config = default_config();
  config.step_s = 1.0;
  ReplayOptions options;
  options.log_path = dir.write("round.csv", log);
  options.output_dir = dir.file("out");
  options.warnings = false;
  run_replay(config, options);
  const auto rows = read_csv(dir.file("out/estimates.csv"));
  ASSERT_EQ(rows.size(), 22u);
  const int lat_column = column_index(rows[0], "lat_meas_deg");
  const int lon_column = column_index(rows[0], "lon_meas_deg");
  const int north_column = column_index(rows[0], "north_meas_m");
  for (int i = 0; i <= 20; ++i) {
    // The tangent plane is used in 2-D (its "up" is dropped), so a point d metres away comes
    // back displaced by about (d²/2R)·(d/R): 2e-11 degree (3 µm) at 700 m; 1e-9 degree (0.1 mm)
    // bounds it with margin while catching any real error (a swapped axis is metres).
    EXPECT_NEAR(std::stod(rows[i + 1][lat_column]), fixes[i].first, 1e-9);
    EXPECT_NEAR(std::stod(rows[i + 1][lon_column]), fixes[i].second, 1e-9);
    // geodetic() placed the fixes at the plane's height, not on the ellipsoid: same effect.
    EXPECT_NEAR(std::stod(rows[i + 1][north_column]), 30.0 * i, 1e-4);
  }
}

TEST(Pipeline, CorrelationAndRmsAccumulators) {
  CorrelationAccumulator positive, negative, constant;
  RmsAccumulator rms;
  for (int i = 0; i < 10; ++i) {
    positive.add(i, 2.0 * i + 1.0);
    negative.add(i, -3.0 * i);
    constant.add(i, 5.0);
    rms.add(i % 2 == 0 ? 3.0 : -3.0);
  }
  positive.add(kNaN, 1.0);
  rms.add(kNaN);
  EXPECT_NEAR(positive.pearson(), 1.0, 1e-12);
  EXPECT_NEAR(negative.pearson(), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(constant.pearson()));
  EXPECT_EQ(positive.skipped(), 1);
  EXPECT_NEAR(rms.rms(), 3.0, 1e-15);
  EXPECT_EQ(rms.count(), 10);
  EXPECT_EQ(rms.skipped(), 1);
  EXPECT_TRUE(std::isnan(RmsAccumulator().rms()));
}

TEST(Replay, WritesEstimatesSummaryAndTrack) {
  ScratchDir dir;
  ReplayOptions options = synthetic_replay_options(dir);
  options.trace = true;
  const ReplayResult result = run_replay(default_config(), options);
  const auto rows = read_csv(dir.file("out/estimates.csv"));
  const auto& header = rows[0];
  // Grouped by estimator: the step and its times, then every measured column, every AIE, KF and
  // augmented-KF column, then the status words, then the trace.
  const std::vector<std::string> leading = {"k", "t_s", "log_time_s", "dS_meas_m"};
  ASSERT_GE(header.size(), leading.size());
  for (std::size_t i = 0; i < leading.size(); ++i) EXPECT_EQ(header[i], leading[i]);
  auto group_of = [](const std::string& name) {
    if (name.rfind("true_", 0) == 0) return 6;
    if (name.rfind("status_", 0) == 0) return 7;
    if (name.rfind("z_", 0) == 0 || name.rfind("theta_", 0) == 0) return 8;
    for (const auto& [tag, group] : {std::pair<const char*, int>{"_smooth", 5},
                                     {"_nav", 5},
                                     {"_augkf", 4},
                                     {"_kf", 3},
                                     {"_aie", 2},
                                     {"_meas", 1}})
      if (name.find(tag) != std::string::npos) return group;
    return 0;
  };
  for (std::size_t i = 1; i < header.size(); ++i)
    EXPECT_LE(group_of(header[i - 1]), group_of(header[i])) << header[i - 1] << " " << header[i];
  for (const char* name : {"lat_meas_deg", "status_surge_aie", "status_heading_augkf",
                           "u_heading_augkf", "lon_kf_deg"})
    column_index(header, name);
  std::string joined;
  for (const auto& name : header) joined += (joined.empty() ? "" : ",") + name;
  EXPECT_EQ(joined, estimates_header(default_config(), true));
  EXPECT_EQ(header[column_index(header, "theta_surge_8")], "theta_surge_8");      // 2 ne + 1 = 9
  EXPECT_EQ(header[column_index(header, "theta_heading_6")], "theta_heading_6");  // ne = 3
  column_index(header, "z_surge");
  for (const auto& row : rows) EXPECT_EQ(row.size(), header.size());
  EXPECT_EQ(rows[1][column_index(header, "dS_meas_m")], "");  // k = 0: no measurement, empty cell
  EXPECT_EQ(rows[1][column_index(header, "status_surge_aie")], "1");  // kNoMeasurement
  EXPECT_NEAR(std::stod(rows[1][column_index(header, "log_time_s")]), 1000.0, 1.0);

  std::ifstream summary_file(dir.file("out/summary.json"));
  const auto summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary, result.summary);
  EXPECT_EQ(summary["config"], to_json(default_config()));
  EXPECT_EQ(summary["models"], models_json(default_config()));
  // "auto" (the default) takes the synthetic log's speed over ground, and says so.
  EXPECT_EQ(summary["config"]["surge"]["measurement"], "auto");
  EXPECT_EQ(summary["surge_measurement"], "sog");
  ASSERT_EQ(summary["estimates_columns"].size(), header.size());
  for (std::size_t i = 0; i < header.size(); ++i) {
    EXPECT_EQ(summary["estimates_columns"][i]["name"], header[i]);
    EXPECT_FALSE(summary["estimates_columns"][i]["meaning"].get<std::string>().empty());
  }
  EXPECT_EQ(summary["input"]["rows"], 300);
  EXPECT_EQ(summary["input"]["format"], "native");
  EXPECT_EQ(summary["grid"]["steps"], static_cast<int>(rows.size()) - 1);
  EXPECT_EQ(summary["status_counts"]["aie"]["surge"]["no_measurement"],
            summary["steps_without_measurement"]["surge"]);
  EXPECT_TRUE(summary["innovation_rms"]["kf"]["heading"].is_number());
  EXPECT_TRUE(summary["truth"]["rmse"]["position_m"]["augkf"].is_number());

  std::ifstream track_file(dir.file("out/track.geojson"));
  const auto track = nlohmann::json::parse(track_file);
  EXPECT_EQ(track["type"], "FeatureCollection");
  // The navigation layer first, the truth, the fixes, then the paper's reconstructions.
  ASSERT_EQ(track["features"].size(), 7u);
  const char* estimators[] = {"smooth", "nav", "true", "meas", "aie", "kf", "augkf"};
  const char* layers[] = {"navigation",     "navigation",     "truth",         "measurement",
                          "reconstruction", "reconstruction", "reconstruction"};
  for (int i = 0; i < 7; ++i) {
    const auto& feature = track["features"][i];
    EXPECT_EQ(feature["properties"]["estimator"], estimators[i]);
    EXPECT_EQ(feature["properties"]["layer"], layers[i]);
    EXPECT_EQ(feature["geometry"]["type"], "LineString");
    EXPECT_EQ(feature["properties"]["points"], feature["geometry"]["coordinates"].size());
    EXPECT_EQ(feature["properties"]["log_time_s"].size(),
              feature["geometry"]["coordinates"].size());
    const auto& first = feature["geometry"]["coordinates"][0];
    EXPECT_NEAR(first[0].get<double>(), -71.0589, 1e-3);  // [lon, lat]
    EXPECT_NEAR(first[1].get<double>(), 42.3601, 1e-3);
  }
  EXPECT_EQ(track["features"][4]["properties"]["points"], static_cast<int>(rows.size()) - 1);
}

// The figures' truth: estimates.csv's true_* columns are the log's truth resampled onto the grid
// (the same numbers the errors in summary.json are computed from), and the truth's track in
// track.geojson is those positions; a log without truth has empty cells and no truth feature.
TEST(Replay, WritesTheTruthForTheFigures) {
  for (const bool truth : {true, false}) {
    ScratchDir dir;
    SyntheticLogOptions log;
    log.rows = 200;
    log.truth = truth;
    ReplayOptions options;
    options.log_path = write_synthetic_log_file(dir.file("sim.csv"), log);
    options.output_dir = dir.file("out");
    options.warnings = false;
    run_replay(default_config(), options);
    const auto rows = read_csv(dir.file("out/estimates.csv"));
    const auto& header = rows[0];
    const auto north = column_index(header, "true_north_m");
    const auto smooth_north = column_index(header, "north_smooth_m");
    const auto lat = column_index(header, "true_lat_deg");
    std::ifstream track_file(dir.file("out/track.geojson"));
    const auto track = nlohmann::json::parse(track_file);
    bool has_truth_feature = false;
    for (const auto& feature : track["features"])
      if (feature["properties"]["estimator"] == "true") {
        has_truth_feature = true;
        ASSERT_EQ(feature["geometry"]["coordinates"].size(), rows.size() - 1);
        // The feature's latitude is the column's (both printed shortest round-trip).
        EXPECT_EQ(feature["geometry"]["coordinates"][10][1].get<double>(),
                  std::stod(rows[11][lat]));
      }
    EXPECT_EQ(has_truth_feature, truth);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (!truth) {
        EXPECT_EQ(rows[i][north], "");
        continue;
      }
      // The smoother follows the truth within a metre or so (fixes of σ = 0.5 m per axis); 10 m
      // leaves room for its start-up, while another quantity (the origin, an east) would not fit.
      EXPECT_NEAR(std::stod(rows[i][north]), std::stod(rows[i][smooth_north]), 10.0) << i;
    }
  }
}

// summary.json opens with the navigation results: the errors against the truth, the smoother's
// and the filter's before the increment filters'.
TEST(Replay, SummaryOpensWithTheNavigationResults) {
  ScratchDir dir;
  run_replay(default_config(), synthetic_replay_options(dir));
  std::ifstream file(dir.file("out/summary.json"));
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto ordered = nlohmann::ordered_json::parse(text);
  ASSERT_EQ(ordered.begin().key(), "truth");
  EXPECT_EQ(std::next(ordered.begin()).key(), "navigation");
  const auto& position = ordered["truth"]["rmse"]["position_m"];
  std::vector<std::string> keys;
  for (auto it = position.begin(); it != position.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"smooth", "nav", "meas", "aie", "augkf", "kf"}));
  EXPECT_EQ(ordered["truth"].begin().key(), "rmse");
  EXPECT_EQ(nlohmann::json::parse(text), nlohmann::json(ordered));  // the same document
}

TEST(Replay, FailureLeavesNoFinishedLookingFile) {
  ScratchDir dir;
  SyntheticLogOptions o;
  o.rows = 200;
  std::string log;
  {
    std::ostringstream out;
    write_synthetic_log(out, o);
    log = out.str() + "0.5,42,-71,0,1,0,0,42,-71,0,0,0,0\n";  // time goes backwards at the end
  }
  ReplayOptions options;
  options.log_path = dir.write("bad.csv", log);
  options.output_dir = dir.file("out");
  options.warnings = false;
  EXPECT_THROW(run_replay(default_config(), options), InputError);
  ASSERT_TRUE(std::filesystem::exists(dir.file("out")));
  EXPECT_TRUE(std::filesystem::is_empty(dir.file("out")));  // no outputs, no temporary files
}

TEST(Evaluate, NeedsTruthAndSogForTheComparison) {
  ScratchDir dir;
  SyntheticLogOptions o;
  o.rows = 100;
  o.truth = false;
  EvaluateOptions options;
  options.log_path = write_synthetic_log_file(dir.file("notruth.csv"), o);
  options.warnings = false;
  try {
    run_evaluate(default_config(), options);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("no ground-truth columns"), std::string::npos);
  }
  o.truth = true;
  o.sog = false;
  options.log_path = write_synthetic_log_file(dir.file("nosog.csv"), o);
  options.compare_measurements = true;
  EXPECT_THROW(run_evaluate(default_config(), options), InputError);
}

TEST(Evaluate, NoiseFreeMeasurementsMatchTheTruth) {
  // Sensors equal to the truth, interpolated the same way: the measurements' errors are
  // interpolation round-off only (the fixes are rounded to 1e-8 degree ≈ 1 mm in the log).
  ScratchDir dir;
  SyntheticLogOptions o;
  o.rows = 400;
  o.gps_noise_m = 0.0;
  o.heading_noise_deg = 0.0;
  o.sog_noise_mps = 0.0;
  o.gps_every = 1;
  EvaluateOptions options;
  options.log_path = write_synthetic_log_file(dir.file("clean.csv"), o);
  options.compare_measurements = true;
  options.warnings = false;
  const EvaluateResult result = run_evaluate(default_config(), options);
  const auto& gps = result.json["gps_difference"];
  EXPECT_LT(gps["rmse"]["position_m"]["meas"].get<double>(), 2e-3);
  EXPECT_LT(gps["rmse"]["dS_m"]["meas"].get<double>(), 3e-3);
  EXPECT_LT(gps["rmse"]["heading_deg"]["meas"].get<double>(), 1e-2);  // 0.01° rounding
  EXPECT_EQ(gps["surge_measurement"], "gps_difference");
  EXPECT_EQ(result.json["sog"]["surge_measurement"], "sog");
  EXPECT_EQ(gps["steps"], result.json["sog"]["steps"]);
  for (const char* metric : {"dS_m", "dtheta_rad", "heading_deg", "position_m"})
    for (const char* est : {"meas", "aie", "kf", "augkf"})
      EXPECT_TRUE(gps["rmse"][metric].contains(est)) << metric << est;
  EXPECT_TRUE(gps["input_correlation"]["surge"]["aie"].is_number());
  EXPECT_TRUE(gps["input_correlation"]["heading"]["augkf"].is_number());
  EXPECT_NE(result.table.find("position [m]"), std::string::npos);
}

TEST(Replay, DefaultOutputDirectoryIsNamedAfterTheLog) {
  EXPECT_EQ(default_output_dir("/data/run 3/lake.csv"), "./jaia-aie-out/lake");
  EXPECT_EQ(default_output_dir("-"), "./jaia-aie-out/stdin");
}

}  // namespace
}  // namespace jaia_aie::test
