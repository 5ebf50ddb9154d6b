// Logs are recognised by their first bytes, not their names (log/log_format.hpp), and a file the
// tool does not read is refused with a message naming what it looks like.
#include "log/log_format.hpp"

#include <gtest/gtest.h>

#include <string>

#include "common/errors.hpp"
#include "log_reader_testing.hpp"

namespace jaia_aie::test {
namespace {

using log::LogFormat;
using log::recognise_log_format;

LogFormat format_of(const std::string& head, const std::string& path = "log") {
  return recognise_log_format(head, path).format;
}

TEST(LogFormat, EachKnownFormatIsRecognisedByItsFirstBytes) {
  EXPECT_EQ(format_of("\x89HDF\r\n\x1a\n\0\0"), LogFormat::kHdf5);
  EXPECT_EQ(format_of(std::string("ULog\x01\x12\x35\x01", 8)), LogFormat::kULog);
  EXPECT_EQ(format_of(std::string("\xA3\x95\x80\x80\x59", 5)), LogFormat::kDataFlash);
  EXPECT_EQ(format_of("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"),
            LogFormat::kNmea);
  EXPECT_EQ(format_of("\xEF\xBB\xBF\r\n!AIVDM,1,1,,A,13aG?P0P00PD;88MD5MTDww@2<0L,0*23\n"),
            LogFormat::kNmea);
  EXPECT_EQ(format_of("time_s,lat_deg,lon_deg,heading_deg\n0,42,-71,10\n"), LogFormat::kCsv);
}

TEST(LogFormat, ASerialCaptureThatBeginsInTheMiddleOfASentenceIsNmea) {
  EXPECT_EQ(format_of("37,T*12\r\n$GPGGA,022718.80,2234.0,N,11431.9,E,4,19,0.9,3.4,M,-1.3,M,00,"
                      "0000*7F\r\n$GNHDT,304.0,T*2E\r\n$GPRMC,022718.80,A"),
            LogFormat::kNmea);
  // A CSV with one sentence-like line among many rows is not.
  EXPECT_EQ(format_of("time_s,note\n0,a\n1,b\n2,c\n$GPGGA,x\n"), LogFormat::kCsv);
}

TEST(LogFormat, TheNameDoesNotDecideWhenTheContentSaysOtherwise) {
  // A DataFlash log named .csv, a CSV named .bin: the content wins.
  EXPECT_EQ(format_of(std::string("\xA3\x95\x80\x80\x59", 5), "flight.csv"), LogFormat::kDataFlash);
  EXPECT_EQ(format_of("time_s,lat_deg\n", "00000001.BIN"), LogFormat::kCsv);
  // An HDF5 file may start with a user block, so its name breaks the tie for unknown bytes.
  EXPECT_EQ(format_of(std::string(512, ' '), "bot.h5"), LogFormat::kHdf5);
}

TEST(LogFormat, TextInAnotherEncodingIsStillText) {
  // A Latin-1 degree sign in a header is not binary.
  EXPECT_EQ(format_of("time_s,lat_deg,lon_deg,heading_\xB0\n0,42,-71,10\n"), LogFormat::kCsv);
  // Nor is "$" that does not start a sentence.
  EXPECT_EQ(format_of("$price,lat_deg\n"), LogFormat::kCsv);
}

TEST(LogFormat, UnreadableFilesSayWhatTheyLookLike) {
  EXPECT_EQ(recognise_log_format("\x1f\x8b\x08\x00", "log.csv.gz").what, "a gzip-compressed file");
  EXPECT_EQ(recognise_log_format("PK\x03\x04", "logs.zip").what, "a zip archive");
  EXPECT_EQ(format_of(std::string("ab\0cd", 5)), LogFormat::kUnreadable);
  // A MAVLink 2 frame after an 8-byte big-endian UNIX time in microseconds (2024).
  const std::string tlog("\x00\x06\x1f\x3e\x9a\x00\x00\x00\xFD\x1c", 10);
  EXPECT_EQ(format_of(tlog, "flight.tlog"), LogFormat::kMavlinkTlog);
}

TEST(LogFormat, TheReaderRefusesAnUnreadableFileNamingItAndWhatItReads) {
  ScratchDir dir;
  const std::string path = dir.write("flight.csv", std::string("\x1f\x8b\x08\x00\x00\x00", 6));
  try {
    read_grid(path, Config{});
    FAIL() << "a gzip file was read as a log";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ": a gzip-compressed file, not a log"), std::string::npos)
        << message;
    EXPECT_NE(message.find("docs/formats.md"), std::string::npos) << message;
  }
}

TEST(LogFormat, ADirectoryIsNamedAsOne) {
  ScratchDir dir;
  try {
    read_grid(dir.path().string(), Config{});
    FAIL() << "a directory was read as a log";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.path().string() + ": cannot open the log: it is a directory");
  }
}

TEST(LogFormat, TheBytesReadToRecogniseTheLogAreReadAgainAsItsFirstLines) {
  // A CSV longer than the recognised head: every row must still reach the grid.
  ScratchDir dir;
  const std::string log = interleaved_log(60.0);
  ASSERT_GT(log.size(), log::kRecogniseBytes * 2);
  const auto steps = read_grid(dir.write("long.csv", log), Config{});
  const auto expected_steps = static_cast<std::size_t>(60.0 / Config{}.step_s) + 1;
  EXPECT_EQ(steps.size(), expected_steps);
}

}  // namespace
}  // namespace jaia_aie::test
