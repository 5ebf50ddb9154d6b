// Property test of the replay outputs (issue 11): for random valid logs and configurations, every
// file that `replay` writes parses — estimates.csv has the header's field count on every row and
// a finite number or an empty cell in every field (so has navigation_samples.csv, on every second
// case, with --every-sample), summary.json and track.geojson are JSON — and
// none holds non-finite text (nan, inf). The cases are drawn from a fixed seed, so a failure
// reproduces; the case's parameters are in the failure message.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "common/random.hpp"
#include "gtest/gtest-spi.h"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {
namespace {

constexpr int kCases = 24;
constexpr std::uint64_t kSeed = 20261215;

struct Case {
  SyntheticLogOptions log;
  Config config = default_config();
  bool trace = false;
  bool every_sample = false;
  std::string description;
};

// A valid log and configuration: any rate, GPS ratio, gap, origin, clock and surge measurement.
Case draw_case(RandomStream& random, int index) {
  Case c;
  SyntheticLogOptions& o = c.log;
  o.seed = 1 + static_cast<std::uint64_t>(index);
  o.rows = 40 + static_cast<std::int64_t>(random.uniform(0.0, 400.0));
  o.rate_hz = random.uniform(2.0, 25.0);
  o.gps_every = 1 + static_cast<int>(random.uniform(0.0, 5.0));
  o.truth = random.uniform() < 0.7;
  o.sog = random.uniform() < 0.7;
  o.time_us = random.uniform() < 0.4;
  o.start_time_s = random.uniform(0.0, 1.0e5);
  o.gps_noise_m = random.uniform(0.0, 3.0);
  o.heading_noise_deg = random.uniform(0.0, 5.0);
  o.sog_noise_mps = random.uniform(0.0, 0.3);
  if (random.uniform() < 0.5) {
    o.gps_gap_start_s = random.uniform(0.0, 10.0);
    o.gps_gap_length_s = random.uniform(0.0, 6.0);
  }
  o.origin_lat_deg = random.uniform(-80.0, 80.0);
  o.origin_lon_deg = random.uniform(-179.0, 179.0);
  c.config.step_s = random.uniform(0.1, 1.5);
  c.config.max_gap_s = random.uniform(1.0, 4.0);
  if (o.sog && random.uniform() < 0.5)
    c.config = with_surge_measurement(c.config, SurgeMeasurement::kSog);
  c.trace = random.uniform() < 0.5;
  c.every_sample = index % 2 == 1;  // not drawn: the other cases stay as they were
  std::ostringstream d;
  d << "case " << index << ": rows " << o.rows << ", rate " << o.rate_hz << " Hz, gps_every "
    << o.gps_every << ", truth " << o.truth << ", sog " << o.sog << ", time_us " << o.time_us
    << ", origin " << o.origin_lat_deg << ' ' << o.origin_lon_deg << ", step_s " << c.config.step_s
    << ", measurement " << surge_measurement_name(c.config.surge.measurement) << ", trace "
    << c.trace << ", every_sample " << c.every_sample;
  c.description = d.str();
  return c;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

// Every row has the header's field count; every data cell is empty or a finite number.
void expect_estimates_parse(const std::string& path) {
  std::istringstream text(read_text(path));
  std::string line;
  ASSERT_TRUE(std::getline(text, line)) << path << ": empty";
  const std::size_t fields =
      csv::for_each_cell(line, [](std::string_view, std::int64_t) { return true; });
  std::int64_t line_number = 1, rows = 0;
  while (std::getline(text, line)) {
    ++line_number;
    ++rows;
    std::size_t found = 0;
    csv::for_each_cell(line, [&](std::string_view cell, std::int64_t column) {
      ++found;
      double value = 0.0;
      EXPECT_TRUE(cell.empty() || csv::parse_number(cell, value))
          << path << ':' << line_number << ':' << column << ": '" << cell << "'";
      return true;
    });
    ASSERT_EQ(found, fields) << path << ':' << line_number;
  }
  EXPECT_GT(rows, 0) << path;
}

// Strict JSON (bare NaN or Infinity fail to parse) and no string spelling a non-finite number.
nlohmann::json expect_json_parses(const std::string& path) {
  nlohmann::json document;
  EXPECT_NO_THROW(document = nlohmann::json::parse(read_text(path))) << path;
  std::vector<const nlohmann::json*> pending = {&document};
  while (!pending.empty()) {
    const nlohmann::json* value = pending.back();
    pending.pop_back();
    if (value->is_structured()) {
      for (const auto& child : *value) pending.push_back(&child);
    } else if (value->is_string()) {
      const std::string s = lower(value->get<std::string>());
      EXPECT_TRUE(s != "nan" && s != "inf" && s != "-inf" && s != "infinity" && s != "-infinity")
          << path << ": string value '" << s << "'";
    }
  }
  return document;
}

// The checks can fail: non-finite text, a short row and bare NaN in JSON are each caught.
void check_short_row(const std::string& path) { expect_estimates_parse(path); }

TEST(ReplayProperty, TheChecksCatchWhatTheyLookFor) {
  ScratchDir dir;
  EXPECT_NONFATAL_FAILURE(expect_estimates_parse(dir.write("nan.csv", "k,x\n0,nan\n")), "'nan'");
  EXPECT_NONFATAL_FAILURE(expect_estimates_parse(dir.write("inf.csv", "k,x\n0,-inf\n")), "'-inf'");
  static std::string short_row;
  short_row = dir.write("short.csv", "k,x\n0,1\n1\n");
  EXPECT_FATAL_FAILURE(check_short_row(short_row), "short.csv:3");
  EXPECT_NONFATAL_FAILURE(expect_json_parses(dir.write("bare.json", "{\"x\": NaN}")), "bare.json");
  EXPECT_NONFATAL_FAILURE(expect_json_parses(dir.write("text.json", "{\"x\": [\"inf\"]}")),
                          "'inf'");
}

TEST(ReplayProperty, EveryOutputOfARandomValidLogParsesAndIsFinite) {
  RandomStream random(kSeed, 0);
  for (int index = 0; index < kCases; ++index) {
    const Case c = draw_case(random, index);
    SCOPED_TRACE(c.description);
    ScratchDir dir;
    {
      std::ofstream log(dir.file("log.csv"), std::ios::binary);
      write_synthetic_log(log, c.log);
    }
    ReplayOptions options;
    options.log_path = dir.file("log.csv");
    options.output_dir = dir.file("out");
    options.trace = c.trace;
    options.every_sample = c.every_sample;
    options.warnings = false;
    ASSERT_NO_THROW(run_replay(c.config, options));
    expect_estimates_parse(dir.file("out/estimates.csv"));
    if (c.every_sample) expect_estimates_parse(dir.file("out/navigation_samples.csv"));
    expect_json_parses(dir.file("out/summary.json"));
    const nlohmann::json track = expect_json_parses(dir.file("out/track.geojson"));
    EXPECT_EQ(track.value("type", ""), "FeatureCollection");
  }
}

}  // namespace
}  // namespace jaia_aie::test
