// The replay's writer (replay/writer.hpp): two formatting threads must write exactly what one
// formatter would, in order, and a writer error must stop the reader, not hang it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ios>
#include <limits>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "common/random.hpp"
#include "replay/writer.hpp"

namespace jaia_aie {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Cells of every length (so batches take unequal times and finish out of order), and some NaN
// and ±inf for the non-finite counts.
double draw_value(RandomStream& random) {
  const double u = random.uniform();
  if (u < 0.05) return kNaN;
  if (u < 0.06) return u < 0.055 ? kInf : -kInf;
  return random.normal() * std::pow(10.0, random.uniform(-4.0, 4.0));
}

void draw_point(RandomStream& random, NavigationPoint& point) {
  for (double* field : {&point.north_m, &point.east_m, &point.heading_rad, &point.heading_deg,
                        &point.speed_mps, &point.course_deg, &point.sd_north_m, &point.sd_east_m,
                        &point.sd_heading_deg, &point.sd_speed_mps, &point.cov_north_east_m2})
    *field = draw_value(random);
  point.status.bits = static_cast<std::uint32_t>(random.uniform(0.0, 65536.0));
}

// The smoother's track has no point in the first batches and augKF's none at all: the comma
// between the runs of points of successive batches must still come out right.
EstimateRecord draw_record(RandomStream& random, std::int64_t k) {
  EstimateRecord r;
  r.k = k;
  r.t_s = 0.1 * static_cast<double>(k);
  r.log_time_s = random.uniform() < 0.03 ? kNaN : 1.7e9 + r.t_s;
  for (StepEstimates::Channel* channel : {&r.e.surge, &r.e.heading}) {
    for (int est = 0; est < kEstimatorCount; ++est) {
      channel->increment[est] = draw_value(random);
      channel->input[est] = draw_value(random);
      channel->innovation[est] = draw_value(random);
      channel->status[est].bits = static_cast<std::uint32_t>(random.uniform(0.0, 4096.0));
    }
  }
  for (int est = 0; est < kEstimatorCount; ++est) {
    r.e.heading_deg[est] = draw_value(random);
    r.e.north_m[est] = draw_value(random);
    r.e.east_m[est] = draw_value(random);
    const bool missing = est == kAugkf || random.uniform() < 0.05;
    r.e.lat_deg[est] = missing ? kNaN : 42.36 + 1e-3 * random.normal();
    r.e.lon_deg[est] = missing ? kNaN : -71.06 + 1e-3 * random.normal();
  }
  draw_point(random, r.nav.nav);
  draw_point(random, r.nav.smooth);
  r.nav.nav.lat_deg = 42.36 + 1e-3 * random.normal();
  r.nav.nav.lon_deg = random.uniform() < 0.05 ? kNaN : -71.06 + 1e-3 * random.normal();
  const bool smooth_missing = k < 1500;
  r.nav.smooth.lat_deg = smooth_missing ? kNaN : 42.36 + 1e-3 * random.normal();
  r.nav.smooth.lon_deg = smooth_missing ? kNaN : -71.06 + 1e-3 * random.normal();
  // The truth: missing on a run of records in the middle (as a log whose truth stops).
  const bool truth_missing = k >= 4000 && k < 6000;
  r.e.truth.lat_deg = truth_missing ? kNaN : 42.36 + 1e-3 * random.normal();
  r.e.truth.lon_deg = truth_missing ? kNaN : -71.06 + 1e-3 * random.normal();
  r.nav.dS_smooth_m = draw_value(random);
  r.nav.dtheta_smooth_rad = draw_value(random);
  for (double& theta : r.theta) theta = draw_value(random);
  return r;
}

// The independent reference: the records formatted one after the other on this thread.
struct Expected {
  std::string estimates;
  std::vector<NonFiniteCount> non_finite;
  std::array<std::string, kTrackCount> coordinates, times;
  std::array<std::int64_t, kTrackCount> points{};
};

Expected format_in_order(const std::vector<EstimateColumn>& columns,
                         const std::vector<EstimateRecord>& records) {
  Expected out;
  out.estimates = estimates_header(columns) + "\n";
  out.non_finite.resize(columns.size());
  for (const EstimateRecord& r : records) {
    append_estimates_row(out.estimates, columns, r, &out.non_finite);
    const std::string time = std::isfinite(r.log_time_s) ? shortest(r.log_time_s) : "null";
    for (int track = 0; track < kTrackCount; ++track) {
      const double lon = track == kNavTrack      ? r.nav.nav.lon_deg
                         : track == kSmoothTrack ? r.nav.smooth.lon_deg
                         : track == kTruthTrack  ? r.e.truth.lon_deg
                                                 : r.e.lon_deg[track];
      const double lat = track == kNavTrack      ? r.nav.nav.lat_deg
                         : track == kSmoothTrack ? r.nav.smooth.lat_deg
                         : track == kTruthTrack  ? r.e.truth.lat_deg
                                                 : r.e.lat_deg[track];
      if (!std::isfinite(lon) || !std::isfinite(lat)) continue;
      const char* comma = out.points[track] > 0 ? "," : "";
      out.coordinates[track] += comma + ("[" + shortest(lon) + "," + shortest(lat) + "]");
      out.times[track] += comma + time;
      ++out.points[track];
    }
  }
  return out;
}

TEST(EstimatesWriter, ManyBatchesComeOutAsFromOneFormatter) {
  const std::vector<EstimateColumn> columns = estimate_columns(true, 3, 5);
  RandomStream random(20261215, 0);
  // 23 batches of 512 and a partial one: far more than the 4 that circulate.
  std::vector<EstimateRecord> records;
  for (std::int64_t k = 0; k < 23 * 512 + 77; ++k) records.push_back(draw_record(random, k));
  const Expected expected = format_in_order(columns, records);

  std::ostringstream estimates;
  std::array<TrackSpool, kTrackCount> tracks;
  EstimatesWriter writer(columns, estimates, tracks);
  for (const EstimateRecord& record : records) writer.next() = record;
  writer.finish();

  EXPECT_TRUE(estimates.str() == expected.estimates);  // (not EXPECT_EQ: 20 MB of diff)
  EXPECT_EQ(estimates.str().size(), expected.estimates.size());
  for (int track = 0; track < kTrackCount; ++track) {
    std::ostringstream coordinates, times;
    tracks[track].copy_coordinates_to(coordinates);
    tracks[track].copy_times_to(times);
    EXPECT_EQ(tracks[track].points(), expected.points[track]) << track;
    EXPECT_TRUE(coordinates.str() == expected.coordinates[track]) << track;
    EXPECT_TRUE(times.str() == expected.times[track]) << track;
  }
  EXPECT_EQ(expected.points[kAugkf], 0);  // the edge cases the records were drawn for
  EXPECT_GT(expected.points[kSmoothTrack], 0);
  EXPECT_GT(expected.points[kTruthTrack], 0);
  std::int64_t nan = 0, inf = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    EXPECT_EQ(writer.non_finite_counts()[c].nan, expected.non_finite[c].nan) << columns[c].name;
    EXPECT_EQ(writer.non_finite_counts()[c].inf, expected.non_finite[c].inf) << columns[c].name;
    nan += expected.non_finite[c].nan;
    inf += expected.non_finite[c].inf;
  }
  EXPECT_GT(nan, 0);
  EXPECT_GT(inf, 0);
}

// Takes `capacity` bytes, then fails every write (a full disk, a closed pipe).
class FailingBuffer : public std::streambuf {
 public:
  explicit FailingBuffer(std::streamsize capacity) : left_(capacity) {}

 protected:
  std::streamsize xsputn(const char*, std::streamsize count) override {
    const std::streamsize taken = std::min(count, left_);
    left_ -= taken;
    return taken;
  }
  int_type overflow(int_type c) override {
    if (left_ == 0) return traits_type::eof();
    --left_;
    return traits_type::not_eof(c);
  }

 private:
  std::streamsize left_;
};

TEST(EstimatesWriter, AWriteErrorMidwayStopsTheReaderAndIsTheErrorReported) {
  const std::vector<EstimateColumn> columns = estimate_columns(false, 0, 0);
  RandomStream random(7, 0);
  const EstimateRecord record = draw_record(random, 2000);
  FailingBuffer buffer(100000);  // the header and part of the first batch's rows
  std::ostream estimates(&buffer);
  estimates.exceptions(std::ios_base::badbit);
  std::array<TrackSpool, kTrackCount> tracks;
  EstimatesWriter writer(columns, estimates, tracks);
  bool reader_stopped = false;
  try {
    for (int i = 0; i < 100 * 512; ++i) writer.next() = record;  // only 4 batches circulate
  } catch (const InputError&) {
    reader_stopped = true;
  }
  EXPECT_TRUE(reader_stopped);
  EXPECT_THROW(writer.abort(), std::ios_base::failure);  // the first cause, not the reader's
}

TEST(EstimatesWriter, AReaderErrorStopsTheWriterWithoutOneOfItsOwn) {
  const std::vector<EstimateColumn> columns = estimate_columns(false, 0, 0);
  RandomStream random(8, 0);
  const EstimateRecord record = draw_record(random, 2000);
  std::ostringstream estimates;
  std::array<TrackSpool, kTrackCount> tracks;
  {
    EstimatesWriter writer(columns, estimates, tracks);
    for (int i = 0; i < 3 * 512 + 5; ++i) writer.next() = record;
    EXPECT_NO_THROW(writer.abort());  // the caller rethrows the reader's error
  }
  {
    EstimatesWriter unfinished(columns, estimates, tracks);  // the destructor stops it
    for (int i = 0; i < 9 * 512; ++i) unfinished.next() = record;
  }
}

}  // namespace
}  // namespace jaia_aie
