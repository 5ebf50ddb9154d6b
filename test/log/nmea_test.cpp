// The NMEA 0183 reader (log/nmea_source, log/nmea_sentence) on fixtures written here: checksums,
// bad sentences counted and skipped, epochs and untimed sentences, the clock across midnight,
// headings (HDT, HDG with deviation and variation, HDM with the declination), GST and the fix
// quality carried to the navigation filter's samples.
#include <gtest/gtest.h>

#include <ctime>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "log/nmea_sentence.hpp"
#include "log_testing.hpp"
#include "nmea_testing.hpp"

namespace jaia_aie::test {
namespace {

namespace nf = nmea_fixture;
using log::nmea::Verdict;

/// Seconds since the epoch of 00:00 UTC on a date (the C library's timegm: independent of the
/// reader's own calendar arithmetic).
double midnight_utc(int year, int month, int day) {
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  return static_cast<double>(timegm(&tm));
}

struct NmeaRead {
  LogSummary summary;
  std::vector<GridStep> steps;
  std::vector<LogSample> samples;
};

NmeaRead read_nmea(const std::string& path, const Config& config = Config{}) {
  NmeaRead out;
  LogReadOptions options;
  options.warnings = false;
  options.on_sample = [&out](const LogSample& s) { out.samples.push_back(s); };
  out.summary = read_log_grid(
      path, config, [&out](const GridStep& g) { out.steps.push_back(g); }, options);
  return out;
}

/// A 5 Hz receiver on `track` from time of day `start_s` for `seconds`: GGA (quality), RMC, VTG
/// and HDT (heading = course + 10°) each epoch, as the RTK USV logs them.
std::string receiver_log(const nf::StraightTrack& track, double start_s, double seconds,
                         int quality, const std::string& ddmmyy = "071224") {
  std::string log;
  const double knots = track.speed * 3600.0 / 1852.0;
  for (int i = 0; i * 0.2 <= seconds + 1e-9; ++i) {
    const double t = i * 0.2;
    const auto [lat, lon] = track.at(t);
    log += nf::gga(start_s + t, lat, lon, quality);
    log += nf::rmc(start_s + t, lat, lon, knots, track.course_deg, ddmmyy);
    log += nf::vtg(track.course_deg, knots);
    log += nf::hdt(track.course_deg + 10.0);
  }
  return log;
}

TEST(NmeaSentence, ChecksumsAreVerifiedAndFieldsDecoded) {
  const std::string good = nf::gga(3723.5, -22.25, 114.75, 4, 0.8);
  const auto s = log::nmea::decode(good);
  ASSERT_EQ(s.verdict, Verdict::kDecoded) << s.reason;
  EXPECT_EQ(s.time_of_day_us, 3723500000);  // 01:02:03.5
  EXPECT_NEAR(s.lat_deg, -22.25, 1e-9);     // 8 decimals of minutes: 1.7e-10 deg
  EXPECT_NEAR(s.lon_deg, 114.75, 1e-9);
  EXPECT_EQ(s.quality, 4.0);
  EXPECT_EQ(s.hdop, 0.8);
  std::string flipped = good;
  flipped[10] = flipped[10] == '1' ? '2' : '1';
  EXPECT_EQ(log::nmea::decode(flipped).verdict, Verdict::kBadChecksum);
  EXPECT_EQ(log::nmea::decode(good.substr(0, good.find('*'))).verdict, Verdict::kBadChecksum);
  EXPECT_EQ(log::nmea::decode(nf::sentence("GPGSV,3,1,11,03,03,111,00")).verdict,
            Verdict::kUnknownId);
  const auto bad_lat =
      log::nmea::decode(nf::sentence("GPGGA,010203.00,22x4.1,N,11430.0,E,1,9,1,,"));
  EXPECT_EQ(bad_lat.verdict, Verdict::kMalformed);
  EXPECT_NE(bad_lat.reason.find("latitude"), std::string::npos) << bad_lat.reason;
  EXPECT_EQ(log::nmea::decode(nf::sentence("GPGGA,256000.00,2234.1,N,11430.0,E,1,9,1,,")).verdict,
            Verdict::kMalformed);  // hour 25
  EXPECT_EQ(log::nmea::decode("21235.20,A,2234.14,N*17").verdict, Verdict::kNotSentence);
  EXPECT_EQ(log::nmea::decode("!AIVDM,1,1,,A,13aG?P0P00PD;88MD5MTDww@2<0L,0*23").verdict,
            Verdict::kUnknownId);
}

TEST(NmeaSentence, SpeedIsConvertedFromKnotsAndHeadingsFromMagnetic) {
  const auto rmc = log::nmea::decode(nf::rmc(0.0, 1.0, 2.0, 10.0, 123.4, "010125"));
  ASSERT_EQ(rmc.verdict, Verdict::kDecoded) << rmc.reason;
  EXPECT_NEAR(rmc.sog_mps, 10.0 * 1852.0 / 3600.0, 1e-12);
  EXPECT_EQ(rmc.cog_deg, 123.4);
  EXPECT_EQ(static_cast<double>(rmc.day) * 86400.0, midnight_utc(2025, 1, 1));
  const auto vtg = log::nmea::decode(nf::vtg(200.5, 4.0));
  EXPECT_NEAR(vtg.sog_mps, 4.0 * 1852.0 / 3600.0, 1e-12);
  EXPECT_EQ(vtg.cog_deg, 200.5);
  // HDG: magnetic = sensor + deviation (east positive); the variation is carried.
  const auto hdg = log::nmea::decode(nf::hdg(100.0, -2.0, 5.0));
  ASSERT_EQ(hdg.verdict, Verdict::kDecoded) << hdg.reason;
  EXPECT_DOUBLE_EQ(hdg.heading_deg, 98.0);
  EXPECT_DOUBLE_EQ(hdg.variation_deg, 5.0);
  EXPECT_TRUE(hdg.heading_magnetic);
  // THS: only an autonomous heading (mode A) is a measurement.
  EXPECT_EQ(log::nmea::decode(nf::ths(12.5, 'A')).heading_deg, 12.5);
  EXPECT_TRUE(std::isnan(log::nmea::decode(nf::ths(12.5, 'V')).heading_deg));
  const auto gst = log::nmea::decode(nf::gst(0.0, 0.03, 0.04));
  EXPECT_NEAR(gst.fix_sd_m, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2.0), 1e-12);
}

TEST(NmeaReader, EpochsGiveTheCanonicalColumnsAndTheDateGivesUnixTime) {
  ScratchDir dir;
  const nf::StraightTrack track;
  const double start = 2 * 3600 + 12 * 60 + 35.0;  // 02:12:35 on 7 Dec 2024
  const auto read = read_nmea(dir.write("rtk.nmea", receiver_log(track, start, 20.0, 4)));
  EXPECT_EQ(read.summary.format, "nmea");
  EXPECT_EQ(read.summary.time_column, "time_us");
  EXPECT_EQ(read.summary.fixes, 101);
  EXPECT_EQ(read.summary.headings, 101);
  EXPECT_EQ(read.summary.format_counts.at("epochs"), 101);
  EXPECT_EQ(read.summary.format_counts.at("sentences_read"), 404);
  EXPECT_DOUBLE_EQ(read.summary.first_grid_time_s, midnight_utc(2024, 12, 7) + start);
  EXPECT_TRUE(read.summary.warnings.empty());
  // Each HDT is its epoch's (the GGA before it): a heading at every fix time, course + 10°.
  int fixes = 0, headings = 0;
  double last_fix_t = -1.0;
  for (const LogSample& s : read.samples) {
    if (const FixSample* fix = std::get_if<FixSample>(&s)) {
      ++fixes;
      last_fix_t = fix->t_s;
      EXPECT_EQ(fix->gps_quality, 4.0f);
      EXPECT_TRUE(std::isnan(fix->fix_sd_m));  // no GST
    } else if (const HeadingSample* heading = std::get_if<HeadingSample>(&s)) {
      ++headings;
      EXPECT_EQ(heading->t_s, last_fix_t);
      EXPECT_NEAR(heading->heading_deg, 50.0, 1e-9);
    } else if (const SogSample* sog = std::get_if<SogSample>(&s)) {
      EXPECT_NEAR(sog->sog_mps, 2.0, 1e-5);  // 5 decimals of knots in VTG
    }
  }
  EXPECT_EQ(fixes, 101);
  EXPECT_EQ(headings, 101);
}

// Some loggers write each epoch's VTG after the RMC of the epoch before (the RTK USV's logs:
// every VTG equals the next RMC). An untimed VTG that differs from its epoch's RMC by more than
// the two fields' rounding is another epoch's: the epoch's own RMC velocity is used, and counted.
TEST(NmeaReader, AVtgThatIsAnotherEpochsVelocityGivesWayToItsEpochsRmc) {
  ScratchDir dir;
  const nf::StraightTrack track;
  const double start = 3 * 3600.0;
  const int epochs = 51;  // 10 s at 5 Hz
  // Speeding up by 0.05 m/s per epoch: consecutive speeds differ by 0.097 kn, far more than
  // RMC's rounding (0.0005 kn, 3 decimals) plus VTG's (0.000005 kn).
  const auto knots = [](int i) { return (1.0 + 0.05 * i) * 3600.0 / 1852.0; };
  std::string lagging, aligned;
  for (int i = 0; i < epochs; ++i) {
    const auto [lat, lon] = track.at(0.2 * i);
    const std::string fix =
        nf::gga(start + 0.2 * i, lat, lon, 4) +
        nf::rmc(start + 0.2 * i, lat, lon, knots(i), track.course_deg, "071224");
    lagging += fix + nf::vtg(track.course_deg, knots(i + 1)) + nf::hdt(50.0);
    aligned += fix + nf::vtg(track.course_deg, knots(i)) + nf::hdt(50.0);
  }
  const auto speeds = [](const NmeaRead& read) {
    std::vector<double> out;
    for (const LogSample& s : read.samples)
      if (const SogSample* sog = std::get_if<SogSample>(&s)) out.push_back(sog->sog_mps);
    return out;
  };
  const NmeaRead late = read_nmea(dir.write("lagging.nmea", lagging));
  EXPECT_EQ(late.summary.format_counts.at("vtg_of_another_epoch"), epochs);
  const std::vector<double> late_speeds = speeds(late);
  ASSERT_EQ(late_speeds.size(), static_cast<std::size_t>(epochs));
  for (int i = 0; i < epochs; ++i)  // RMC's speed: within its rounding, 0.0005 kn
    EXPECT_NEAR(late_speeds[static_cast<std::size_t>(i)], 1.0 + 0.05 * i, 0.0005 * 1852.0 / 3600.0);
  // Read right, so no warning (the logs of a boat whose logger does this would all carry one).
  EXPECT_TRUE(late.summary.warnings.empty());
  // The same log with each VTG in its own epoch: VTG's five decimals are used, nothing counted.
  const NmeaRead own = read_nmea(dir.write("aligned.nmea", aligned));
  EXPECT_EQ(own.summary.format_counts.at("vtg_of_another_epoch"), 0);
  EXPECT_TRUE(own.summary.warnings.empty());
  const std::vector<double> own_speeds = speeds(own);
  ASSERT_EQ(own_speeds.size(), static_cast<std::size_t>(epochs));
  for (int i = 0; i < epochs; ++i)  // VTG's rounding: 0.000005 kn
    EXPECT_NEAR(own_speeds[static_cast<std::size_t>(i)], 1.0 + 0.05 * i, 1e-5 * 1852.0 / 3600.0);
}

TEST(NmeaReader, BadSentencesAreCountedSkippedAndWarnedOnce) {
  ScratchDir dir;
  const nf::StraightTrack track;
  std::string log = ",4,16,0.8,-4.4,M,-1.3,M,01,0000*53\r\n";  // a capture begun mid-sentence
  log += receiver_log(track, 100.0, 2.0, 4);
  std::string corrupt = nf::hdt(10.0);
  corrupt[8] = '9';  // the checksum no longer matches
  log += corrupt;
  log += nf::sentence("GPGGA,000302.20,22x0.0,N,11430.0,E,4,9,1,,,,,,");  // malformed latitude
  log += nf::sentence("GPGSV,3,1,11,03,03,111,00");                       // not read
  log += "garbage line\r\n";
  log += receiver_log(track, 102.2, 2.0, 4);
  const auto read = read_nmea(dir.write("bad.nmea", log));
  const auto& counts = read.summary.format_counts;
  EXPECT_EQ(counts.at("partial_first_line"), 1);
  EXPECT_EQ(counts.at("bad_checksum"), 1);
  EXPECT_EQ(counts.at("malformed"), 1);
  EXPECT_EQ(counts.at("unknown_id"), 1);
  EXPECT_EQ(counts.at("not_sentence"), 1);
  EXPECT_EQ(read.summary.fixes, 22);
  ASSERT_EQ(read.summary.warnings.size(), 1u);
  const std::string& warning = read.summary.warnings[0];
  EXPECT_NE(warning.find("3 bad NMEA line(s) skipped (1 checksum, 1 malformed, 1 not a sentence)"),
            std::string::npos)
      << warning;
  EXPECT_NE(warning.find("line 46: checksum"), std::string::npos) << warning;
}

TEST(NmeaReader, TheClockRunsOnAcrossMidnight) {
  ScratchDir dir;
  const nf::StraightTrack track;
  const double start = 86400.0 - 10.0;  // 23:59:50 on 31 Dec 2024, 20 s
  const auto read =
      read_nmea(dir.write("midnight.nmea", receiver_log(track, start, 20.0, 1, "311224")));
  EXPECT_DOUBLE_EQ(read.summary.first_grid_time_s, midnight_utc(2024, 12, 31) + start);
  EXPECT_EQ(read.summary.gaps, 0);
  EXPECT_EQ(read.summary.format_counts.at("out_of_order"), 0);
  ASSERT_FALSE(read.steps.empty());
  // The grid covers the whole 20 s: step_s apart from the first fix to the last.
  EXPECT_NEAR(read.steps.back().log_time_s - read.summary.first_grid_time_s, 20.0, Config{}.step_s);
}

TEST(NmeaReader, WithoutADateTheClockIsTheTimeOfDay) {
  ScratchDir dir;
  std::string log;
  const nf::StraightTrack track;
  for (int i = 0; i < 20; ++i) {
    const auto [lat, lon] = track.at(0.2 * i);
    log += nf::gga(50.0 + 0.2 * i, lat, lon, 1) + nf::hdt(40.0);
  }
  const auto read = read_nmea(dir.write("nodate.nmea", log));
  EXPECT_DOUBLE_EQ(read.summary.first_grid_time_s, 50.0);
  ASSERT_EQ(read.summary.warnings.size(), 1u);
  EXPECT_NE(read.summary.warnings[0].find("no RMC or ZDA date"), std::string::npos);
}

TEST(NmeaReader, HdgIsMadeTrueAndUntimedHeadingsAreSpreadToTheNextEpoch) {
  ScratchDir dir;
  std::string log;
  const nf::StraightTrack track;
  for (int i = 0; i < 10; ++i) {
    const auto [lat, lon] = track.at(0.2 * i);
    if (i != 7 && i != 8) log += nf::gga(50.0 + 0.2 * i, lat, lon, 1);  // a 0.6 s drop-out
    // 100 read, 2° W deviation, 5° E variation: 103° true; then a 10 Hz HDT (two per epoch).
    log += i < 5 ? nf::hdg(100.0, -2.0, 5.0) : nf::hdt(300.0 + i) + nf::hdt(300.5 + i);
  }
  const auto read = read_nmea(dir.write("hdg.nmea", log));
  std::vector<HeadingSample> headings;
  std::vector<FixSample> fixes;
  for (const LogSample& s : read.samples) {
    if (const HeadingSample* heading = std::get_if<HeadingSample>(&s))
      headings.push_back(*heading);
    else
      fixes.push_back(std::get<FixSample>(s));  // GGA and headings only: throws on another kind
  }
  ASSERT_EQ(headings.size(), 15u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(headings[static_cast<std::size_t>(i)].heading_deg, 103.0, 1e-9);
    EXPECT_EQ(headings[static_cast<std::size_t>(i)].t_s, fixes[static_cast<std::size_t>(i)].t_s);
  }
  // Epochs 5 and 6: their two HDT at t and t + 0.1 s. Epoch 6 holds the drop-out's four more
  // (epochs 7 and 8 have no GGA): six over the 0.6 s to epoch 9, 0.1 s apart.
  const double t5 = fixes[5].t_s;
  const double expected_t[10] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  const double expected_a[10] = {305, 305.5, 306, 306.5, 307, 307.5, 308, 308.5, 309, 309.5};
  for (int k = 0; k < 10; ++k) {
    const HeadingSample& h = headings[static_cast<std::size_t>(5 + k)];
    EXPECT_NEAR(h.t_s - t5, expected_t[k], 1e-6) << k;  // µs time stamps
    EXPECT_NEAR(h.heading_deg, expected_a[k], 1e-9) << k;
  }
  // After its epoch's time: one HDT of epochs 5 and 9 (the last: spread over one 0.2 s receiver
  // period), five of epoch 6.
  EXPECT_EQ(read.summary.format_counts.at("headings_spread"), 1 + 5 + 1);
}

TEST(NmeaReader, MagneticHeadingsNeedTheDeclinationKey) {
  ScratchDir dir;
  std::string log;
  const nf::StraightTrack track;
  for (int i = 0; i < 10; ++i) {
    const auto [lat, lon] = track.at(0.2 * i);
    log += nf::gga(50.0 + 0.2 * i, lat, lon, 1) + nf::hdm(350.0);
  }
  const std::string path = dir.write("hdm.nmea", log);
  try {
    read_nmea(path);
    ADD_FAILURE() << "HDM without a declination was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("hdf5.magnetic_declination_deg"), std::string::npos)
        << error.what();
  }
  Config config;
  config.hdf5.magnetic_declination_deg = 12.5;
  const auto read = read_nmea(path, config);
  for (const LogSample& s : read.samples)
    if (const HeadingSample* heading = std::get_if<HeadingSample>(&s))
      EXPECT_NEAR(heading->heading_deg, 2.5, 1e-9);
}

TEST(NmeaReader, FixQualityAndGstReachTheFilterAndUnusableFixesAreRejected) {
  ScratchDir dir;
  std::string log;
  const nf::StraightTrack track;
  const int qualities[] = {4, 0, 6, 5, 2};
  for (int i = 0; i < 25; ++i) {
    const auto [lat, lon] = track.at(0.2 * i);
    log += nf::gga(50.0 + 0.2 * i, lat, lon, qualities[i % 5]) +
           nf::gst(50.0 + 0.2 * i, 0.03, 0.04) + nf::hdt(40.0);
  }
  const std::string path = dir.write("quality.nmea", log);
  auto read = read_nmea(path);
  EXPECT_EQ(read.summary.fixes, 15);  // quality 0 (invalid) and 6 (dead reckoning) rejected
  EXPECT_EQ(read.summary.fixes_rejected_quality, 10);
  for (const LogSample& s : read.samples) {
    const FixSample* fix = std::get_if<FixSample>(&s);
    if (!fix) continue;
    EXPECT_TRUE(fix->gps_quality == 4.0f || fix->gps_quality == 5.0f || fix->gps_quality == 2.0f);
    EXPECT_NEAR(fix->fix_sd_m, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2.0), 1e-6);  // float
  }
  Config config;
  config.navigation.fix_quality[6].use = true;
  read = read_nmea(path, config);
  EXPECT_EQ(read.summary.fixes, 20);
}

TEST(NmeaReader, ALogWithNothingUsableIsAnErrorNamingTheLine) {
  ScratchDir dir;
  const std::string path =
      dir.write("empty.nmea", nf::hdt(10.0) + nf::sentence("GPGGA,010203.00,,,,,0,0,,,,,,,") +
                                  nf::hdt(11.0) + nf::sentence("GPGSV,3,1,11,03,03,111,00"));
  try {
    read_nmea(path);
    ADD_FAILURE() << "a log without a fix was accepted";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("empty.nmea:4: no usable fix in the NMEA log (4 lines, 3 sentences read, "
                        "1 epochs)"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace jaia_aie::test
