// `replay --every-sample` (replay/navigation_samples.hpp): the smoothed estimate at every filter
// time is the RTS smoother's over every forward record (an independent in-memory pass with
// rts_smooth), the grid rows are estimates.csv's, and navigation_samples.csv is one of the
// output set only with the flag.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/geodesy.hpp"
#include "common/random.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "log_testing.hpp"
#include "replay/navigation_samples.hpp"
#include "replay/navigation_track.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"
#include "synthetic_log.hpp"

#define XXH_INLINE_ALL  // header-only, as src/common/checksum.cpp
#include <xxhash.h>

namespace jaia_aie::test {
namespace {

using Filter = NavigationFilter<double>;

/// A noisy circle of radius 40 m at 1.5 m/s starting at heading −170° (it crosses the ±180°
/// seam): fix, SOG and COG at 5 Hz sharing one time, the compass between them and on every
/// second fix's time too (7.5 Hz; several samples per filter time), all at times jittered by up
/// to 20 ms, a second of samples before the first grid step, grid steps every 0.5 s.
struct CircleLog {
  std::vector<LogSample> samples;  ///< in time order
  std::vector<GridStep> grid;
  std::vector<double> surge_input, yaw_input;  ///< what the increment filters would hold
};

CircleLog circle_log(int grid_steps) {
  CircleLog log;
  const double origin_lat = 42.0, origin_lon = -71.0, radius = 40.0, speed = 1.5;
  const LocalPlane plane(origin_lat, origin_lon);
  RandomStream noise(23, 0);
  auto heading_at = [&](double t) { return -170.0 * kRadiansPerDegree + speed * t / radius; };
  const double end = 0.5 * (grid_steps - 1);
  for (int i = -10; 0.1 * i <= end; ++i) {
    const double t = 0.1 * i + 0.02 * noise.uniform();
    const double psi = heading_at(t);
    const double heading_deg =
        wrap_360((psi + kRadiansPerDegree * noise.normal()) * kDegreesPerRadian);
    if (i % 2 != 0) {
      log.samples.push_back(HeadingSample{t, heading_deg});
      continue;
    }
    // Clockwise at U along ψ: (north, east)' = U (cos ψ, sin ψ), radius U / ψ'.
    const double psi0 = heading_at(0.0);
    const double north = radius * (std::sin(psi) - std::sin(psi0)) + 0.5 * noise.normal();
    const double east = -radius * (std::cos(psi) - std::cos(psi0)) + 0.5 * noise.normal();
    double lat = 0.0, lon = 0.0;
    plane.reverse(north, east, lat, lon);
    log.samples.push_back(FixSample{t, lat, lon});
    if (i % 4 == 0) log.samples.push_back(HeadingSample{t, heading_deg});
    log.samples.push_back(SogSample{t, speed + 0.05 * noise.normal()});
    log.samples.push_back(CogSample{t, wrap_360(psi * kDegreesPerRadian)});
  }
  for (int k = 0; k < grid_steps; ++k) {
    GridStep g;
    g.k = k;
    g.t_s = 0.5 * k;
    g.origin_lat_deg = origin_lat;
    g.origin_lon_deg = origin_lon;
    g.true_north_m = g.true_east_m = g.true_heading_rad = g.true_speed_mps = std::nan("");
    log.grid.push_back(g);
    log.surge_input.push_back(0.8 + 0.1 * std::sin(0.05 * k));
    log.yaw_input.push_back(0.1 + 0.02 * std::cos(0.07 * k));
  }
  return log;
}

StepEstimates inputs_at(const CircleLog& log, std::size_t k) {
  StepEstimates e;
  e.surge.input.fill(log.surge_input[k]);
  e.heading.input.fill(log.yaw_input[k]);
  return e;
}

Config aie_driven_config() {
  Config config = default_config();
  config.navigation.input_source.surge = InputSource::kAie;  // the held inputs drive the dynamics
  config.navigation.input_source.heading = InputSource::kAie;
  return config;
}

/// The independent forward pass: the same filter fed the same samples and inputs in the same
/// order, one record per distinct time, all kept in memory (with `sensitivities`, the filter's
/// compass_bias_sensitivity() at each record).
std::vector<Filter::Record> forward_records(const Config& config, const CircleLog& log,
                                            std::vector<Filter::Vector>* sensitivities = nullptr) {
  Filter filter(navigation_settings(config));
  const LocalPlane plane(log.grid[0].origin_lat_deg, log.grid[0].origin_lon_deg);
  std::vector<Filter::Record> records;
  bool started = false;
  auto keep = [&] {
    records.push_back(filter.record());
    if (sensitivities) sensitivities->push_back(filter.compass_bias_sensitivity());
  };
  auto advance = [&](double t) {
    if (started && t > filter.time()) keep();
    started = true;
    filter.predict_to(t);
  };
  std::size_t next = 0;
  for (std::size_t k = 0; k < log.grid.size(); ++k) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= log.grid[k].t_s; ++next) {
      const LogSample& sample = log.samples[next];
      advance(sample_time(sample));
      // SOG and COG of one time as one ground-velocity vector (navigation.velocity_vector).
      const SogSample* sog = std::get_if<SogSample>(&sample);
      const CogSample* cog =
          next + 1 < log.samples.size() ? std::get_if<CogSample>(&log.samples[next + 1]) : nullptr;
      if (config.navigation.velocity_vector && sog && cog && cog->t_s == sog->t_s) {
        ++next;
        const double course = cog->cog_deg * kRadiansPerDegree;
        const double sd = config.navigation.sog_sd_mps;
        const double crab = config.navigation.crab_sd_deg * kRadiansPerDegree;
        filter.fuse_ground_velocity(sog->sog_mps * std::cos(course),
                                    sog->sog_mps * std::sin(course), sd * sd, crab * crab);
        continue;
      }
      fuse_sample(filter, config.navigation, plane, sample);
    }
    advance(log.grid[k].t_s);
    filter.set_inputs(log.surge_input[k], log.yaw_input[k]);
  }
  keep();
  return records;
}

/// |a − b| ≤ 1e-9 (1 + |b|): the grid smoother composes the recursion over each grid step in
/// another order than rts_smooth (grid_smoother.hpp), so the two differ by round-off only.
void expect_close(double a, double b, const char* what, std::size_t i) {
  EXPECT_LE(std::fabs(a - b), 1e-9 * (1.0 + std::fabs(b))) << what << " at record " << i;
}

TEST(NavigationSamples, EverySampleSmoothedIsRtsOverEveryRecord) {
  const Config config = aie_driven_config();
  const CircleLog log = circle_log(240);
  NavigationTrack track(config, true, 7);  // a chunk of 7: every spill is read back from file
  track.keep_every_sample();
  std::size_t next = 0;
  std::vector<NavigationPoint> forward_at_grid;
  for (std::size_t k = 0; k < log.grid.size(); ++k) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= log.grid[k].t_s; ++next)
      track.add_sample(log.samples[next]);
    forward_at_grid.push_back(track.step(log.grid[k]));
    track.hold_inputs(inputs_at(log, k));
  }
  track.smooth();

  std::vector<Filter::Vector> sensitivities;
  const std::vector<Filter::Record> records = forward_records(config, log, &sensitivities);
  // The σ carry the unestimated compass bias (compass_bias off): σ_b² J Jᵀ with the forward J
  // and σ_b² the compass's whole error less its white part (docs/navigation.md, "The heading's
  // interval").
  ASSERT_FALSE(config.navigation.compass_bias);
  const double bias_variance =
      (kCompassWholeSdDeg * kCompassWholeSdDeg - kCompassWhiteSdDeg * kCompassWhiteSdDeg) *
      kRadiansPerDegree * kRadiansPerDegree;
  std::vector<SmoothedEstimate<double, Filter::kStates>> reference(records.size());
  EXPECT_TRUE(rts_smooth(records.data(), records.size(), reference.data()).ok());
  ASSERT_GT(records.size(), 2 * log.grid.size());  // several records per grid step
  ASSERT_EQ(track.sample_rows(), static_cast<std::int64_t>(records.size()));

  std::size_t grid_k = 0, wrapped = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const NavigationSampleRow row = track.sample_row(static_cast<std::int64_t>(i));
    const Filter::Record& r = records[i];
    ASSERT_EQ(row.t_s, r.time) << i;
    // The forward estimate is the record's, bit for bit (the same filter, the same calls).
    EXPECT_EQ(row.nav.north_m, r.filtered[kNavNorth]) << i;
    EXPECT_EQ(row.nav.east_m, r.filtered[kNavEast]) << i;
    EXPECT_EQ(row.nav.heading_rad, wrap_pi(r.filtered[kNavHeading])) << i;
    EXPECT_EQ(row.nav.speed_mps, r.filtered[kNavSpeed]) << i;
    const Filter::Vector& j = sensitivities[i];
    const auto with_bias = [&](double variance, int state) {
      return std::sqrt(variance + bias_variance * j(state) * j(state));
    };
    expect_close(row.nav.sd_north_m, with_bias(r.filtered_cov()(kNavNorth, kNavNorth), kNavNorth),
                 "forward sd", i);
    // The smoothed estimate is rts_smooth's over all the records.
    const auto& s = reference[i];
    expect_close(row.smooth.north_m, s.state(kNavNorth), "north", i);
    expect_close(row.smooth.east_m, s.state(kNavEast), "east", i);
    expect_close(row.smooth.speed_mps, s.state(kNavSpeed), "speed", i);
    EXPECT_LE(std::fabs(wrap_pi(row.smooth.heading_rad - s.state(kNavHeading))), 1e-9) << i;
    expect_close(row.smooth.sd_north_m, with_bias(s.covariance(kNavNorth, kNavNorth), kNavNorth),
                 "sd", i);
    expect_close(row.smooth.sd_heading_deg,
                 with_bias(s.covariance(kNavHeading, kNavHeading), kNavHeading) * kDegreesPerRadian,
                 "sd heading", i);
    if (std::fabs(row.smooth.heading_rad) > 170.0 * kRadiansPerDegree) ++wrapped;
    // The grid rows are estimates.csv's: the same numbers as next_smoothed().
    if (grid_k < log.grid.size() && r.time == log.grid[grid_k].t_s) {
      const NavigationEstimates e = track.next_smoothed();
      EXPECT_EQ(row.smooth.north_m, e.smooth.north_m) << grid_k;
      EXPECT_EQ(row.smooth.east_m, e.smooth.east_m) << grid_k;
      EXPECT_EQ(row.smooth.heading_deg, e.smooth.heading_deg) << grid_k;
      EXPECT_EQ(row.smooth.sd_east_m, e.smooth.sd_east_m) << grid_k;
      EXPECT_EQ(row.smooth.status.bits, e.smooth.status.bits) << grid_k;
      EXPECT_EQ(row.nav.north_m, forward_at_grid[grid_k].north_m) << grid_k;
      EXPECT_EQ(row.nav.heading_deg, forward_at_grid[grid_k].heading_deg) << grid_k;
      EXPECT_EQ(row.nav.sd_speed_mps, forward_at_grid[grid_k].sd_speed_mps) << grid_k;
      ++grid_k;
    }
  }
  EXPECT_EQ(grid_k, log.grid.size());    // every grid step is a row
  EXPECT_GT(wrapped, 10u);               // the seam was crossed, so the wrapped paths ran
  EXPECT_LT(records.front().time, 0.0);  // and the records before the first grid step are rows
}

// The spilled entry loses nothing rts_step reads: every record of an AIE-driven run across the
// ±180° seam comes back bit for bit (the covariances are exactly symmetric, and the
// transition's entries outside kNavTransitionPattern exactly the identity's).
TEST(NavigationSamples, PackedEntriesRestoreTheRecordsExactly) {
  const CircleLog log = circle_log(40);
  const std::vector<Filter::Record> records = forward_records(aie_driven_config(), log);
  ASSERT_GT(records.size(), 100u);
  for (std::size_t i = 0; i < records.size(); ++i) {
    const Filter::Record& r = records[i];
    const Filter::Record back = NavigationSamples::unpack(NavigationSamples::pack(r, Status{}, 0));
    ASSERT_EQ(back.time, r.time) << i;
    EXPECT_EQ(back.predicted_state(), r.predicted_state()) << i;
    EXPECT_EQ(back.filtered_state(), r.filtered_state()) << i;
    EXPECT_EQ(back.predicted_cov(), r.predicted_cov()) << i;
    EXPECT_EQ(back.filtered_cov(), r.filtered_cov()) << i;
    EXPECT_EQ(back.transition_matrix(), r.transition_matrix()) << i;
  }
}

/// Each distinct filter time's last update per sensor, read from an independent forward pass
/// (the same calls as forward_records) right after each fuse: what navigation_samples.csv's
/// innovation_*, sd_innovation_*, nis_* and gate_* cells must hold (angles in degrees).
std::vector<NavigationUpdates> reference_updates(const Config& config, const CircleLog& log) {
  Filter filter(navigation_settings(config));
  const LocalPlane plane(log.grid[0].origin_lat_deg, log.grid[0].origin_lon_deg);
  std::vector<NavigationUpdates> out;
  NavigationUpdates pending;
  const double none = std::nan("");
  auto clear = [&] {
    for (NavigationUpdate& u : pending) u = {{none, none}, {none, none}, none, none};
  };
  clear();
  bool started = false;
  auto advance = [&](double t) {
    if (started && t > filter.time()) {
      out.push_back(pending);
      clear();
    }
    started = true;
    filter.predict_to(t);
  };
  auto capture = [&](NavigationSensor sensor, long long before, double scale, double gate) {
    const NavigationSensorCounts& c = filter.counts(sensor);
    if (c.fused + c.rejected == before) return;
    NavigationUpdate& u = pending[sensor];
    const int size = sensor == kSensorGps || sensor == kSensorVelocity ? 2 : 1;
    for (int i = 0; i < size; ++i) {
      u.innovation[i] = filter.innovation(sensor)(i) * scale;
      u.sd[i] = std::sqrt(filter.innovation_covariance(sensor)(i, i)) * scale;
    }
    u.nis = filter.nis(sensor);
    u.gate = gate;
  };
  auto used = [&](NavigationSensor sensor) {
    return filter.counts(sensor).fused + filter.counts(sensor).rejected;
  };
  std::size_t next = 0;
  for (std::size_t k = 0; k < log.grid.size(); ++k) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= log.grid[k].t_s; ++next) {
      const LogSample& sample = log.samples[next];
      advance(sample_time(sample));
      const SogSample* sog = std::get_if<SogSample>(&sample);
      const CogSample* cog =
          next + 1 < log.samples.size() ? std::get_if<CogSample>(&log.samples[next + 1]) : nullptr;
      if (config.navigation.velocity_vector && sog && cog && cog->t_s == sog->t_s) {
        ++next;
        const long long before = used(kSensorVelocity);
        const double course = cog->cog_deg * kRadiansPerDegree;
        const double sd = config.navigation.sog_sd_mps;
        const double crab = config.navigation.crab_sd_deg * kRadiansPerDegree;
        filter.fuse_ground_velocity(sog->sog_mps * std::cos(course),
                                    sog->sog_mps * std::sin(course), sd * sd, crab * crab);
        capture(kSensorVelocity, before, 1.0, kChiSquare999TwoDof);
        continue;
      }
      const bool fix = std::holds_alternative<FixSample>(sample);
      const NavigationSensor sensor = fix ? kSensorGps : kSensorHeading;
      EXPECT_TRUE(fix || std::holds_alternative<HeadingSample>(sample));  // the circle's others
      const long long before = used(sensor);
      fuse_sample(filter, config.navigation, plane, sample);
      capture(sensor, before, fix ? 1.0 : kDegreesPerRadian,
              fix ? kChiSquare999TwoDof : kChiSquare999OneDof);
    }
    advance(log.grid[k].t_s);
    filter.set_inputs(log.surge_input[k], log.yaw_input[k]);
  }
  out.push_back(pending);
  return out;
}

// navigation_samples.csv's per-update cells: each filter time's innovations, their σ, the NIS
// and the gate are the filter's own (an independent pass read after each fuse), at that time's
// row only; a scalar sensor's NIS is (ν/σ)².
TEST(NavigationSamples, EachUpdatesInnovationNisAndGateAtItsTime) {
  const Config config = default_config();  // SOG and COG fused as one velocity vector
  const CircleLog log = circle_log(60);
  NavigationTrack track(config, true, 7);
  track.keep_every_sample();
  std::size_t next = 0;
  for (std::size_t k = 0; k < log.grid.size(); ++k) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= log.grid[k].t_s; ++next)
      track.add_sample(log.samples[next]);
    track.step(log.grid[k]);
    track.hold_inputs(inputs_at(log, k));
  }
  track.smooth();
  const std::vector<NavigationUpdates> reference = reference_updates(config, log);
  ASSERT_EQ(track.sample_rows(), static_cast<std::int64_t>(reference.size()));
  std::array<int, kNavigationSensors> updates{};
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const NavigationSampleRow row = track.sample_row(static_cast<std::int64_t>(i));
    for (int sensor = 0; sensor < kNavigationSensors; ++sensor) {
      const NavigationUpdate& want = reference[i][sensor];
      const NavigationUpdate& got = row.updates[sensor];
      // Bit for bit: the same filter and calls; NaN (no update) compared as NaN.
      auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
      for (int j = 0; j < 2; ++j) {
        EXPECT_TRUE(same(got.innovation[j], want.innovation[j])) << i << " " << sensor;
        EXPECT_TRUE(same(got.sd[j], want.sd[j])) << i << " " << sensor;
      }
      EXPECT_TRUE(same(got.nis, want.nis)) << i << " " << sensor;
      EXPECT_TRUE(same(got.gate, want.gate)) << i << " " << sensor;
      if (std::isnan(got.nis)) continue;
      ++updates[sensor];
      if (sensor == kSensorHeading) {
        // S is 1×1: νᵀS⁻¹ν = (ν/√S)²; the filter's LDLᵀ solve rounds differently (1e-12).
        const double ratio = got.innovation[0] / got.sd[0];
        EXPECT_NEAR(got.nis, ratio * ratio, 1e-12 * (1.0 + ratio * ratio)) << i;
      }
    }
  }
  // Every fix, compass sample and SOG/COG pair of the circle is an update at its own time.
  EXPECT_GT(updates[kSensorGps], 100);
  EXPECT_GT(updates[kSensorHeading], 100);
  EXPECT_GT(updates[kSensorVelocity], 100);
  EXPECT_EQ(updates[kSensorSog], 0);
  EXPECT_EQ(updates[kSensorCog], 0);
}

TEST(NavigationSamples, WithoutTheFlagNoRows) {
  const Config config = default_config();
  const CircleLog log = circle_log(20);
  NavigationTrack track(config, true);
  std::size_t next = 0;
  for (std::size_t k = 0; k < log.grid.size(); ++k) {
    for (; next < log.samples.size() && sample_time(log.samples[next]) <= log.grid[k].t_s; ++next)
      track.add_sample(log.samples[next]);
    track.step(log.grid[k]);
    track.hold_inputs(inputs_at(log, k));
  }
  track.smooth();
  EXPECT_EQ(track.sample_rows(), 0);
}

/// XXH3-64 of a file's bytes as 16 hex digits, by xxHash's one-shot call over the whole file
/// (docs/outputs.md), not by common/checksum.hpp's streaming read.
std::string xxh3_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
  return hex;
}

bool finite_number(const std::string& cell) {
  if (cell.empty()) return false;
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  return *end == '\0' && std::isfinite(value);
}

TEST(Replay, EverySampleFileIsOfTheSetOnlyWithTheFlag) {
  ScratchDir dir;
  ReplayOptions options = synthetic_replay_options(dir);
  options.every_sample = true;
  const ReplayResult result = run_replay(default_config(), options);
  const std::string samples_path = dir.file("out/navigation_samples.csv");
  const auto samples = read_csv(samples_path);
  const auto estimates = read_csv(dir.file("out/estimates.csv"));
  ASSERT_GT(samples.size(), 1u);

  // The header: t_s, log_time_s, then estimates.csv's navigation columns in its order.
  std::vector<std::string> expected = {"t_s", "log_time_s"};
  for (const std::string& name : estimates[0])
    if (name.find("_nav_") != std::string::npos || name.find("_smooth_") != std::string::npos ||
        name == "status_nav" || name == "status_smooth")
      if (name != "dS_smooth_m" && name != "dtheta_smooth_rad") expected.push_back(name);
  // Then each sensor's per-update columns (innovations, their σ, NIS, gate).
  ASSERT_GT(samples[0].size(), expected.size());
  EXPECT_EQ(std::vector<std::string>(samples[0].begin(),
                                     samples[0].begin() + static_cast<long>(expected.size())),
            expected);
  for (std::size_t c = expected.size(); c < samples[0].size(); ++c) {
    const std::string& name = samples[0][c];
    EXPECT_TRUE(name.rfind("innovation_", 0) == 0 || name.rfind("sd_innovation_", 0) == 0 ||
                name.rfind("nis_", 0) == 0 || name.rfind("gate_", 0) == 0)
        << name;
  }
  // Each sensor's updates in the file are those summary.json counts and averages (the
  // summary's from its own accumulators over the run, the file's from the rows).
  for (const char* sensor : kNavigationSensorNames) {
    const auto nis =
        static_cast<std::size_t>(column_index(samples[0], std::string("nis_") + sensor));
    const auto gate =
        static_cast<std::size_t>(column_index(samples[0], std::string("gate_") + sensor));
    // The mean NIS is over the updates the gate accepted (NIS <= gate; a rejection's and a
    // reset's NIS is above it): the rows' own gate cell decides, independently of the summary.
    double sum = 0.0;
    std::int64_t count = 0, accepted = 0;
    for (std::size_t i = 1; i < samples.size(); ++i)
      if (!samples[i][nis].empty()) {
        ++count;
        const double value = std::stod(samples[i][nis]);
        if (value > std::stod(samples[i][gate])) continue;
        sum += value;
        ++accepted;
      }
    const auto& statistics = result.summary["navigation"]["sensors"][sensor];
    EXPECT_EQ(count,
              statistics["fused"].get<std::int64_t>() + statistics["rejected"].get<std::int64_t>())
        << sensor;
    EXPECT_EQ(accepted, statistics["nis_updates"].get<std::int64_t>()) << sensor;
    if (std::string(sensor) == "gps" || std::string(sensor) == "heading") {
      EXPECT_GT(count, 0) << sensor;
    }
    if (accepted == 0) continue;
    // The cells are printed shortest round-trip: the mean is the summary's to round-off.
    EXPECT_NEAR(sum / static_cast<double>(accepted), statistics["mean_nis"].get<double>(),
                1e-9 * statistics["mean_nis"].get<double>())
        << sensor;
  }

  // One row per forward record, in time order, every cell a finite number (geodetic log).
  const auto& summary = result.summary;
  EXPECT_EQ(static_cast<std::int64_t>(samples.size() - 1),
            summary["navigation"]["forward_records"].get<std::int64_t>());
  EXPECT_EQ(summary["navigation_samples"]["rows"].get<std::size_t>(), samples.size() - 1);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    ASSERT_EQ(samples[i].size(), samples[0].size()) << i;
    for (std::size_t c = 0; c < expected.size(); ++c)
      EXPECT_TRUE(finite_number(samples[i][c])) << i << " " << expected[c] << " " << samples[i][c];
    if (i > 1) {
      EXPECT_LT(std::stod(samples[i - 1][0]), std::stod(samples[i][0])) << i;
    }
  }

  // The rows at the grid times carry estimates.csv's cells exactly, but for status_nav: a
  // grid row's has every bit raised since the previous grid time, a sample row's those raised
  // at its own time, so the grid's is the union over the rows after the previous grid time.
  std::size_t row = 1, matched = 0;
  const int t_column = column_index(estimates[0], "t_s");
  std::size_t status_nav = 0;
  while (expected[status_nav] != "status_nav") ++status_nav;
  for (std::size_t k = 1; k < estimates.size(); ++k) {
    unsigned long since_grid = 0;
    while (row < samples.size() && samples[row][0] != estimates[k][t_column])
      since_grid |= std::stoul(samples[row++][status_nav]);
    ASSERT_LT(row, samples.size()) << "no row at grid time " << estimates[k][t_column];
    since_grid |= std::stoul(samples[row][status_nav]);
    for (std::size_t c = 1; c < expected.size(); ++c) {
      const std::string& cell = estimates[k][column_index(estimates[0], expected[c])];
      if (c == status_nav)
        EXPECT_EQ(std::to_string(since_grid), cell) << k;
      else
        EXPECT_EQ(samples[row][c], cell) << k << " " << expected[c];
    }
    ++row;
    ++matched;
  }
  EXPECT_EQ(matched, estimates.size() - 1);

  // Recorded in summary.json's file set with its size and checksum.
  bool listed = false;
  for (const auto& file : summary["files"])
    if (file["name"] == "navigation_samples.csv") {
      listed = true;
      EXPECT_EQ(file["bytes"].get<std::uintmax_t>(), std::filesystem::file_size(samples_path));
      EXPECT_EQ(file["xxh3_64"].get<std::string>(), xxh3_of(samples_path));
    }
  EXPECT_TRUE(listed);

  // Without the flag the stale file of the earlier run is removed, and not listed.
  options.every_sample = false;
  const ReplayResult again = run_replay(default_config(), options);
  EXPECT_FALSE(std::filesystem::exists(samples_path));
  for (const auto& file : again.summary["files"]) EXPECT_NE(file["name"], "navigation_samples.csv");
  EXPECT_FALSE(again.summary.contains("navigation_samples"));
}

}  // namespace
}  // namespace jaia_aie::test
