// The HDF5 reader (log/hdf5_source.cpp) on small files written with log/hdf5_writer.hpp in the
// goby_log_tool layout: the same grid as the CSV of the same samples, the layout's conventions
// (publisher index, scheme, integer "unset" values, magnetic IMU heading, path overrides), and
// bad files named by file and dataset path.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "common/errors.hpp"
#include "log/hdf5_layout.hpp"
#include "log/hdf5_writer.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

using log::hdf5::Writer;
namespace h5 = log::hdf5;

constexpr std::uint64_t kEpochUs = 1718452800000000;
const std::string kTpv = h5::kTpv, kNode = h5::kNodeStatus, kImu = h5::kImu;

std::vector<std::uint64_t> times(int n, std::uint64_t step_us, std::uint64_t offset_us = 0) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(kEpochUs + offset_us + step_us * i);
  return out;
}

/// A straight run north at 1 m/s: fixes at 5 Hz, headings at 10 Hz (offset 50 ms).
struct SmallLog {
  std::vector<double> lat, lon, heading;
  std::vector<std::int32_t> mode, tpv_scheme = std::vector<std::int32_t>(50, 1);
  SmallLog() {
    for (int i = 0; i < 50; ++i) {
      const auto [lat_i, lon_i] = geodetic(42.0, -71.0, 0.2 * i, 0.0);
      lat.push_back(lat_i);
      lon.push_back(lon_i);
      mode.push_back(3);
    }
    for (int i = 0; i < 100; ++i) heading.push_back(10.0 + 0.1 * i);
  }
  void write_tables(Writer& out, const std::string& tpv_group = kTpv,
                    bool compact_lon = false) const {
    out.write(tpv_group + "/_utime_", times(50, 200000));
    out.write(tpv_group + "/_scheme_", tpv_scheme);
    out.write(tpv_group + "/location/lat", lat);
    if (compact_lon)
      out.write_compact(tpv_group + "/location/lon", lon);
    else
      out.write(tpv_group + "/location/lon", lon);
    out.write(tpv_group + "/mode", mode);
    out.write(kNode + "/_utime_", times(100, 100000, 50000));
    out.write(kNode + "/_scheme_", std::vector<std::int32_t>(100, 1));
    out.write(kNode + "/pose/heading", heading);
  }
  /// The same samples as a native CSV log (time_us), merged in time order.
  std::string csv() const {
    std::string text = "time_us,lat_deg,lon_deg,gps_mode,heading_deg\n";
    for (int i = 0; i < 100; ++i) {
      if (i % 2 == 0)
        text += std::to_string(kEpochUs + 200000 * (i / 2)) + "," + shortest(lat[i / 2]) + "," +
                shortest(lon[i / 2]) + ",3,\n";
      text += std::to_string(kEpochUs + 50000 + 100000 * i) + ",,,," + shortest(heading[i]) + "\n";
    }
    return text;
  }
  static std::string shortest(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
  }
};

std::string write_h5(const ScratchDir& dir, const std::string& name,
                     const std::function<void(Writer&)>& fill) {
  const std::string path = dir.file(name);
  Writer out(path);
  fill(out);
  out.close();
  return path;
}

void expect_same_grid(const std::vector<GridStep>& a, const std::vector<GridStep>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Exactly equal (NaN == NaN): the same samples must give the same doubles.
    auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
    EXPECT_TRUE(same(a[k].north_meas_m, b[k].north_meas_m)) << k;
    EXPECT_TRUE(same(a[k].heading_meas_rad, b[k].heading_meas_rad)) << k;
    EXPECT_TRUE(same(a[k].dS_meas_m, b[k].dS_meas_m)) << k;
    EXPECT_TRUE(same(a[k].log_time_s, b[k].log_time_s)) << k;
  }
}

TEST(Hdf5, GivesTheSameGridAsTheCsvOfTheSameSamples) {
  ScratchDir dir;
  const SmallLog log;
  const std::string h5 = write_h5(dir, "bot.h5", [&](Writer& out) { log.write_tables(out); });
  Config config = default_config();
  LogSummary from_h5, from_csv;
  const auto grid_h5 = read_grid(h5, config, &from_h5);
  const auto grid_csv = read_grid(dir.write("bot.csv", log.csv()), config, &from_csv);
  EXPECT_EQ(from_h5.format, "hdf5");
  EXPECT_EQ(from_h5.time_column, "time_us");
  EXPECT_EQ(from_h5.fixes, 50);
  EXPECT_EQ(from_h5.headings, 100);
  EXPECT_EQ(from_h5.columns_used.at("lat_deg"), kTpv + "/location/lat");
  EXPECT_GT(grid_h5.size(), 5u);
  expect_same_grid(grid_h5, grid_csv);
}

TEST(Hdf5, PublisherIndexSchemeAndUnsetIntegersFollowGoby) {
  ScratchDir dir;
  SmallLog log;
  log.mode[10] = std::numeric_limits<std::int32_t>::max();  // unset: not a rejected fix
  log.mode[11] = 1;                                         // no fix: rejected
  const std::string tpv_indexed =
      "/goby::middleware::groups::gpsd::tpv;1" + kTpv.substr(kTpv.find('/', 1));
  const std::string h5 =
      write_h5(dir, "indexed.h5", [&](Writer& out) { log.write_tables(out, tpv_indexed); });
  LogSummary summary;
  read_grid(h5, default_config(), &summary);
  EXPECT_EQ(summary.columns_used.at("lat_deg"), tpv_indexed + "/location/lat");
  EXPECT_EQ(summary.fixes, 49);
  EXPECT_EQ(summary.fixes_rejected_gps_mode, 1);

  // Rows of another marshalling scheme (not protobuf = 1) are left out, as pyjaia does.
  log.tpv_scheme[20] = log.tpv_scheme[21] = 2;
  read_grid(write_h5(dir, "scheme.h5", [&](Writer& out) { log.write_tables(out); }),
            default_config(), &summary);
  EXPECT_EQ(summary.fixes + summary.fixes_rejected_gps_mode, 48);
}

TEST(Hdf5, ImuHeadingIsMagneticAndTakesTheDeclination) {
  ScratchDir dir;
  const SmallLog log;
  const double declination = -7.5;
  const std::string h5 = write_h5(dir, "imu.h5", [&](Writer& out) {
    log.write_tables(out);
    out.write(kImu + "/_utime_", times(100, 100000, 50000));
    std::vector<double> magnetic;
    for (const double h : log.heading) magnetic.push_back(h - declination);
    out.write(kImu + "/euler_angles/heading", magnetic);
  });
  Config config = default_config();
  const auto node = read_grid(h5, config);
  config.hdf5.heading = Hdf5Heading::kImu;
  config.hdf5.magnetic_declination_deg = declination;
  LogSummary summary;
  const auto imu = read_grid(h5, config, &summary);
  EXPECT_EQ(summary.columns_used.at("heading_deg"), kImu + "/euler_angles/heading");
  ASSERT_EQ(node.size(), imu.size());
  // (h - d) + d differs from h by rounding only: 1e-12 rad is far below any heading noise.
  for (std::size_t k = 0; k < node.size(); ++k)
    EXPECT_NEAR(node[k].heading_meas_rad, imu[k].heading_meas_rad, 1e-12) << k;
  // A declination with the (true) NodeStatus heading does nothing: a warning says so.
  config.hdf5.heading = Hdf5Heading::kNodeStatus;
  const auto unused = read_grid(h5, config, &summary);
  ASSERT_EQ(unused.size(), node.size());
  EXPECT_EQ(unused.back().heading_meas_rad, node.back().heading_meas_rad);
  bool warned = false;
  for (const std::string& warning : summary.warnings)
    warned =
        warned || warning.find("hdf5.magnetic_declination_deg is not used") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Hdf5, ConfiguredPathsOverrideTheLayout) {
  ScratchDir dir;
  const SmallLog log;
  const std::string h5 = write_h5(dir, "moved.h5", [&](Writer& out) {
    log.write_tables(out);
    out.write("/my::nav/my.Nav/_utime_", times(100, 100000, 50000));
    out.write("/my::nav/my.Nav/yaw_deg", log.heading);
  });
  Config config = default_config();
  config.hdf5.paths["heading_deg"] = "/my::nav/my.Nav/yaw_deg";
  LogSummary summary;
  read_grid(h5, config, &summary);
  EXPECT_EQ(summary.columns_used.at("heading_deg"), "/my::nav/my.Nav/yaw_deg");
  config.hdf5.paths["sog_mps"] = "/my::nav/my.Nav/speed";  // named, so required
  try {
    read_grid(h5, config);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/my::nav/my.Nav/speed: missing dataset for sog_mps"),
              std::string::npos)
        << error.what();
  }
}

TEST(Hdf5, ConfigurationBlockIsCheckedAndReadsBack) {
  auto error_of = [](const char* text) {
    try {
      parse_config(nlohmann::json::parse(text), "config.json");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"hdf5": {"heading": "imu"}})")
                .find("config.json: key 'hdf5.magnetic_declination_deg': the IMU heading is "
                      "magnetic"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"hdf5": {"paths": {"latitude": "/a/b/c"}}})")
                .find("key 'hdf5.paths.latitude': unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"hdf5": {"heading": "compass"}})").find("key 'hdf5.heading'"),
            std::string::npos);
  const Config config =
      parse_config(nlohmann::json::parse(
                       R"({"hdf5": {"heading": "imu", "magnetic_declination_deg": -7.5,
                       "paths": {"sog_mps": "/g/t/speed"}}})"),
                   "config.json");
  EXPECT_EQ(config.hdf5.heading, Hdf5Heading::kImu);
  EXPECT_EQ(config.hdf5.paths.at("sog_mps"), "/g/t/speed");
  EXPECT_EQ(to_json(parse_config(to_json(config), "effective.json")), to_json(config));
}

/// The bytes of a file written by the test, to damage a copy of.
std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_error(const std::string& path, const std::string& expected) {
  try {
    read_grid(path, default_config());
    FAIL() << "expected an InputError for " << path;
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // the message starts with the file
    EXPECT_NE(what.find(expected), std::string::npos) << what;
  }
}

TEST(Hdf5Errors, NameTheFileAndTheDataset) {
  ScratchDir dir;
  const SmallLog log;
  expect_error(dir.write("text.h5", "time_s,lat_deg\n0,1\n"), "not an HDF5 file");
  expect_error(dir.write("damaged.h5", std::string("\x89HDF\r\n\x1a\n", 8) + "not a superblock"),
               "cannot open as HDF5");
  expect_error(write_h5(dir, "no_node.h5",
                        [&](Writer& out) {
                          out.write(kTpv + "/_utime_", times(50, 200000));
                          out.write(kTpv + "/location/lat", log.lat);
                          out.write(kTpv + "/location/lon", log.lon);
                        }),
               kNode + "/pose/heading: missing table: no group '" + kNode + "' for heading_deg");
  expect_error(write_h5(dir, "no_lon.h5",
                        [&](Writer& out) {
                          out.write(kTpv + "/_utime_", times(50, 200000));
                          out.write(kTpv + "/location/lat", log.lat);
                          out.write(kNode + "/_utime_", times(100, 100000, 50000));
                          out.write(kNode + "/pose/heading", log.heading);
                        }),
               kTpv + "/location/lon: missing dataset for lon_deg");
  expect_error(
      write_h5(dir, "short.h5",
               [&](Writer& out) {
                 out.write(kTpv + "/_utime_", times(50, 200000));
                 out.write(kTpv + "/location/lat", log.lat);
                 out.write(kTpv + "/location/lon",
                           std::vector<double>(log.lon.begin(), log.lon.end() - 1));
                 out.write(kNode + "/_utime_", times(100, 100000, 50000));
                 out.write(kNode + "/pose/heading", log.heading);
               }),
      kTpv + "/location/lon: mismatched lengths: 49 rows, but " + kTpv + "/_utime_ has 50");
  expect_error(write_h5(dir, "unsorted.h5",
                        [&](Writer& out) {
                          std::vector<std::uint64_t> t = times(50, 200000);
                          std::swap(t[7], t[8]);
                          out.write(kTpv + "/_utime_", t);
                          out.write(kTpv + "/location/lat", log.lat);
                          out.write(kTpv + "/location/lon", log.lon);
                          out.write(kNode + "/_utime_", times(100, 100000, 50000));
                          out.write(kNode + "/pose/heading", log.heading);
                        }),
               kTpv + "/_utime_: times not sorted: row 8");
  expect_error(write_h5(dir, "no_time.h5",
                        [&](Writer& out) {
                          out.write(kTpv + "/location/lat", log.lat);
                          out.write(kTpv + "/location/lon", log.lon);
                        }),
               kTpv + "/_utime_: missing dataset");
  expect_error(write_h5(dir, "strings.h5",
                        [&](Writer& out) {
                          log.write_tables(out);
                          out.write_strings(kTpv + "/track", std::vector<std::string>(50, "n/a"));
                        }),
               kTpv +
                   "/track: expected a 1-D numeric dataset (one number per message), got "
                   "rank 2");
  // A float _utime_ that is not a time is named, not cast (it has no int64 value).
  for (const double bad : {std::nan(""), HUGE_VAL, 1e30}) {
    expect_error(write_h5(dir, "bad_utime.h5",
                          [&](Writer& out) {
                            std::vector<double> t(50);
                            for (std::size_t i = 0; i < t.size(); ++i)
                              t[i] = 1.7e15 + 2e5 * static_cast<double>(i);
                            t[3] = bad;
                            out.write(kTpv + "/_utime_", t);
                            out.write(kTpv + "/location/lat", log.lat);
                            out.write(kTpv + "/location/lon", log.lon);
                            out.write(kNode + "/_utime_", times(100, 100000, 50000));
                            out.write(kNode + "/pose/heading", log.heading);
                          }),
                 kTpv + "/_utime_: row 3: ");
  }
}

// Memory is set by the data a file holds, never by the length a dataset declares: a dataset
// declaring 2^27 rows with no stored bytes is refused before anything that size is allocated
// (the test runs under the sanitizers' and ctest's limits: reading it would take 1 GiB per
// column), and so is a length that disagrees with the table's times, before any is read.
TEST(Hdf5Errors, ADatasetDeclaringMoreThanTheFileHoldsIsRefusedBeforeItIsRead) {
  ScratchDir dir;
  const SmallLog log;
  const std::uint64_t declared = std::uint64_t{1} << 27;
  expect_error(write_h5(dir, "declares_more.h5",
                        [&](Writer& out) {
                          log.write_tables(out);
                          out.declare_unwritten(kTpv + "/speed", declared);
                        }),
               kTpv +
                   "/speed: declares 134217728 rows (1073741824 bytes) but the file stores "
                   "only 0 bytes of it: a damaged or truncated dataset");
  expect_error(write_h5(dir, "time_declares_more.h5",
                        [&](Writer& out) {
                          out.declare_unwritten(kTpv + "/_utime_", declared);
                          out.write(kTpv + "/location/lat", log.lat);
                          out.write(kTpv + "/location/lon", log.lon);
                          out.write(kNode + "/_utime_", times(100, 100000, 50000));
                          out.write(kNode + "/pose/heading", log.heading);
                        }),
               kTpv + "/_utime_: declares 134217728 rows");
}

// A vehicle log without NodeStatus but with an IMU table: the message names the way out.
TEST(Hdf5, MissingNodeStatusSuggestsTheImuHeading) {
  ScratchDir dir;
  const SmallLog log;
  const std::string h5 = write_h5(dir, "no_node.h5", [&](Writer& out) {
    out.write(kTpv + "/_utime_", times(50, 200000));
    out.write(kTpv + "/location/lat", log.lat);
    out.write(kTpv + "/location/lon", log.lon);
    out.write(kImu + "/_utime_", times(100, 100000, 50000));
    out.write(kImu + "/euler_angles/heading", log.heading);
  });
  try {
    read_grid(h5, default_config());
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("missing table: no group '" + kNode + "' for heading_deg"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("the file has an IMU table: read its magnetic heading with "
                           "\"hdf5\": {\"heading\": \"imu\", \"magnetic_declination_deg\": D}"),
              std::string::npos)
        << message;
  }
}

// The CSV layout keys are not silently ignored for an .h5.
TEST(Hdf5, CsvLayoutKeysAreSaidToBeUnused) {
  ScratchDir dir;
  const SmallLog log;
  const std::string h5 = write_h5(dir, "bot.h5", [&](Writer& out) { log.write_tables(out); });
  Config config = default_config();
  config.units["heading_deg"] = "rad";
  config.commands.throttle = PwmCommand{"ch3"};
  LogSummary summary;
  read_grid(h5, config, &summary);
  std::string warnings;
  for (const std::string& w : summary.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("bot.h5: config 'units', 'commands' apply to CSV logs only: not used "
                          "for this hdf5 log"),
            std::string::npos)
      << warnings;
}

// A group's link names live in a local heap; libhdf5 1.10 copies a name up to its NUL byte
// without a bound, so a heap whose data ends inside a name (damaged, or its address or size
// changed) would be read past. The reader refuses such a file before libhdf5 opens it, whichever
// heap it is (the root group's, a message group's) and however its names were damaged.
TEST(Hdf5Errors, AGroupNameHeapWithoutItsLastNulIsRefusedBeforeLibhdf5ReadsIt) {
  ScratchDir dir;
  const SmallLog log;
  const std::string good = write_h5(dir, "good.h5", [&](Writer& out) { log.write_tables(out); });
  const std::string bytes = file_bytes(good);
  // The local heaps: "HEAP", version 0, 3 reserved bytes, then the data segment's size, the
  // first free block's offset and the segment's address, 8 bytes each (the writer's default).
  struct Heap {
    std::size_t header, size, address;
  };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return static_cast<std::size_t>(v);
  };
  std::vector<Heap> heaps;
  for (std::size_t at = bytes.find("HEAP"); at != std::string::npos;
       at = bytes.find("HEAP", at + 1))
    if (bytes.compare(at + 4, 4, std::string(4, '\0')) == 0)
      heaps.push_back({at, u64(at + 8), u64(at + 24)});
  ASSERT_GE(heaps.size(), 3u);        // the root group and at least two message groups below it
  read_grid(good, default_config());  // the undamaged file reads
  for (const std::size_t which : {std::size_t{0}, heaps.size() - 1}) {
    const Heap& heap = heaps[which];
    // Names without their NUL bytes: every byte after the empty name at offset 0 made 'A'.
    std::string names = bytes;
    std::fill(names.begin() + static_cast<long>(heap.address + 8),
              names.begin() + static_cast<long>(heap.address + heap.size), 'A');
    expect_error(
        dir.write("names.h5", names),
        "names.h5: byte " + std::to_string(heap.header) +
            ": a damaged HDF5 file: the local heap of a group's link names (data at byte " +
            std::to_string(heap.address) + ", " + std::to_string(heap.size) +
            " bytes) ends inside a name");
    // The heap's address moved onto the latitudes' raw doubles: 50 values near 42 (0x40 their
    // last byte), more than any heap of this file holds, so the segment ends inside a double.
    const double first_lat = log.lat[0];
    const std::size_t lats = bytes.find(std::string(reinterpret_cast<const char*>(&first_lat), 8));
    ASSERT_NE(lats, std::string::npos);
    ASSERT_LE(heap.size, 8 * log.lat.size());
    std::string moved = bytes;
    for (int i = 0; i < 8; ++i)
      moved[heap.header + 24 + static_cast<std::size_t>(i)] =
          static_cast<char>((lats >> (8 * i)) & 0xff);
    ASSERT_NE(moved[lats + heap.size - 1], '\0');
    expect_error(dir.write("moved.h5", moved), "moved.h5: byte " + std::to_string(heap.header));
    // The heap's size made 720 MB (what the fuzzer found): libhdf5 would allocate that much
    // before it saw the segment run past the end of a file of a few kB.
    std::string grown = bytes;
    const std::uint64_t declared = 754975072;
    for (int i = 0; i < 8; ++i)
      grown[heap.header + 8 + static_cast<std::size_t>(i)] =
          static_cast<char>((declared >> (8 * i)) & 0xff);
    expect_error(dir.write("grown.h5", grown),
                 "grown.h5: byte " + std::to_string(heap.header) +
                     ": a damaged HDF5 file: the local heap of a group's link names declares "
                     "754975072 bytes of data at byte " +
                     std::to_string(heap.address) + ", past the end of the file (" +
                     std::to_string(bytes.size()) + " bytes)");
    // libhdf5 does not check the three reserved bytes after the version (CI's fuzzer set one),
    // nor the segment's address before it allocates the declared size.
    std::string reserved = grown;
    reserved[heap.header + 5] = '\x07';
    expect_error(dir.write("reserved.h5", reserved),
                 "reserved.h5: byte " + std::to_string(heap.header) +
                     ": a damaged HDF5 file: the local heap of a group's link names declares "
                     "754975072 bytes of data at byte " +
                     std::to_string(heap.address));
    std::string nowhere = grown;
    for (int i = 0; i < 8; ++i) nowhere[heap.header + 24 + static_cast<std::size_t>(i)] = '\xff';
    expect_error(dir.write("nowhere.h5", nowhere),
                 "nowhere.h5: byte " + std::to_string(heap.header) +
                     ": a damaged HDF5 file: the local heap of a group's link names declares "
                     "754975072 bytes of data, more than the whole file (" +
                     std::to_string(bytes.size()) + " bytes)");
  }
}

// libhdf5 1.10 follows the addresses of old-style groups (a symbol table message's B-tree and
// name heap, a symbol table entry's object header and cached copies) without checking that they
// lie in the file: a name heap's address made all ones crashed it (fuzz_hdf5). The reader walks
// those structures first and refuses such a file, naming the byte that holds the address.
TEST(Hdf5Errors, AGroupAddressOutsideTheFileIsRefusedBeforeLibhdf5FollowsIt) {
  ScratchDir dir;
  const SmallLog log;
  const std::string good = write_h5(dir, "good.h5", [&](Writer& out) { log.write_tables(out); });
  const std::string bytes = file_bytes(good);
  auto u64_bytes = [](std::uint64_t v) {
    std::string out(8, '\0');
    for (int i = 0; i < 8; ++i) out[static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
    return out;
  };
  // The last local heap's address, as the group's symbol table message (and the cached copy in
  // its entry) hold it: after the B-tree's address, 8 bytes each (the writer's default sizes).
  const std::size_t heap = bytes.rfind("HEAP");
  ASSERT_NE(heap, std::string::npos);
  std::vector<std::size_t> holders;
  for (std::size_t at = bytes.find(u64_bytes(heap)); at != std::string::npos;
       at = bytes.find(u64_bytes(heap), at + 1))
    holders.push_back(at);
  ASSERT_GE(holders.size(), 1u);
  for (const std::uint64_t address : {~std::uint64_t{0}, std::uint64_t{bytes.size()}}) {
    std::string damaged = bytes;
    for (const std::size_t at : holders) damaged.replace(at, 8, u64_bytes(address));
    const std::string what = address == ~std::uint64_t{0} ? " (undefined)" : "";
    expect_error(dir.write("heap.h5", damaged), "at address " + std::to_string(address) + what +
                                                    ", outside the file (" +
                                                    std::to_string(bytes.size()) + " bytes)");
  }
  read_grid(good, default_config());  // the undamaged file reads
}

// The first dataset's version-1 object header in a file the writer made: version 1, a reserved
// 0, its message count, a reference count of 1, its size and 4 bytes of padding; its first
// message a dataspace (type 1, 24 bytes). npos if there is none.
std::size_t first_dataset_header(const std::string& bytes) {
  const std::string dataspace("\x01\x00\x18\x00", 4);
  for (std::size_t at = bytes.find(dataspace); at != std::string::npos;
       at = bytes.find(dataspace, at + 1))
    if (at >= 16 && bytes[at - 16] == '\x01' && bytes[at - 15] == '\0' &&
        bytes.compare(at - 12, 4, std::string("\x01\x00\x00\x00", 4)) == 0)
      return at - 16;
  return std::string::npos;
}

// Two more ways libhdf5 1.10 allocates what a damaged file declares (fuzz_hdf5): it decodes a
// continuation message's address and length whatever size the message declares (0: from the
// bytes after it) and allocates the length before it checks the address; and it builds a
// group-name heap's free list without looking for a cycle, allocating a node per turn.
TEST(Hdf5Errors, AShortContinuationAndALoopingFreeListAreRefusedBeforeLibhdf5Allocates) {
  ScratchDir dir;
  const SmallLog log;
  const std::string good = write_h5(dir, "good.h5", [&](Writer& out) { log.write_tables(out); });
  const std::string bytes = file_bytes(good);
  auto put_u64 = [](std::string& to, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i)
      to[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
  };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  const std::size_t header = first_dataset_header(bytes);
  ASSERT_NE(header, std::string::npos);
  // That message made a continuation of declared size 0, the bytes after its header holding a
  // 4 GB chunk beyond the end of the file.
  std::string continuation = bytes;
  continuation[header + 16] = '\x10';
  continuation[header + 18] = '\0';
  const std::uint64_t beyond = bytes.size() + 4096;
  put_u64(continuation, header + 24, beyond);
  put_u64(continuation, header + 32, std::uint64_t{1} << 32);
  expect_error(dir.write("continuation.h5", continuation),
               "continuation.h5: byte " + std::to_string(header + 24) +
                   ": a damaged HDF5 file: an object header's continuation at address " +
                   std::to_string(beyond) + ", outside the file (" + std::to_string(bytes.size()) +
                   " bytes)");
  // The last group-name heap with one free block whose "next" is itself.
  const std::size_t heap = bytes.rfind("HEAP");
  ASSERT_NE(heap, std::string::npos);
  const std::uint64_t size = u64(heap + 8), segment = u64(heap + 24);
  ASSERT_GE(size, 24u);
  std::string looping = bytes;
  put_u64(looping, heap + 16, 8);      // the first free block at offset 8
  put_u64(looping, segment + 8, 8);    // its next: itself
  put_u64(looping, segment + 16, 16);  // its size
  expect_error(dir.write("looping.h5", looping),
               "looping.h5: byte " + std::to_string(heap) +
                   ": a damaged HDF5 file: the free list of the local heap of a group's link "
                   "names (data at byte " +
                   std::to_string(segment) + ") loops");
}

// libhdf5 counts addresses from the superblock whatever the superblock's base field holds
// (H5F__super_read replaces a base that differs, and shortens the end of the file by the
// difference), so the walk does too: a fuzzed base of 251 had moved it off the structures
// libhdf5 read, which allocated a 4 GB continuation (test/fuzz/corpus/hdf5/oom-9da259a3…). And
// libhdf5 allocates an object header's first chunk at its declared size before it reads it.
TEST(Hdf5Errors, AFuzzedBaseAddressOrAFirstChunkPastTheEndIsRefusedBeforeLibhdf5Allocates) {
  ScratchDir dir;
  const SmallLog log;
  const std::string good = write_h5(dir, "good.h5", [&](Writer& out) { log.write_tables(out); });
  const std::string bytes = file_bytes(good);
  auto put = [](std::string& to, std::size_t at, std::uint64_t v, int size) {
    for (int i = 0; i < size; ++i)
      to[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
  };
  ASSERT_EQ(bytes[8], '\0');  // superblock version 0: the base address at byte 24
  std::string based = bytes;
  put(based, 24, 251, 8);
  const std::size_t header = first_dataset_header(bytes);
  ASSERT_NE(header, std::string::npos);
  std::string continuation = based;  // a continuation of 4 GB outside the file, the base 251
  continuation[header + 16] = '\x10';
  continuation[header + 18] = '\0';
  const std::uint64_t beyond = bytes.size() + 4096;
  put(continuation, header + 24, beyond, 8);
  put(continuation, header + 32, std::uint64_t{1} << 32, 8);
  expect_error(dir.write("continuation.h5", continuation),
               "continuation.h5: byte " + std::to_string(header + 24) +
                   ": a damaged HDF5 file: an object header's continuation at address " +
                   std::to_string(beyond) + ", outside the file (" + std::to_string(bytes.size()) +
                   " bytes)");
  // The header's own size: 4 GB of messages, version 1, and a version-2 header ("OHDR", an
  // 8-byte size) in its place; either way the chunk starts 8 bytes after the size.
  const auto expect_refused = [&](const std::string& name, const std::string& damaged,
                                  std::size_t size_at, std::uint64_t size) {
    expect_error(dir.write(name, damaged),
                 name + ": byte " + std::to_string(size_at) +
                     ": a damaged HDF5 file: an object header declares " + std::to_string(size) +
                     " bytes of messages at byte " + std::to_string(size_at + 8) +
                     ", past the end of the file (" + std::to_string(bytes.size()) + " bytes)");
  };
  std::string first_chunk = bytes;
  put(first_chunk, header + 8, 0xFFFFFF00u, 4);
  expect_refused("first_chunk.h5", first_chunk, header + 8, 0xFFFFFF00u);
  std::string version2 = bytes;
  version2.replace(header, 6, std::string("OHDR\x02\x03", 6));
  put(version2, header + 6, std::uint64_t{1} << 32, 8);
  expect_refused("version2.h5", version2, header + 6, std::uint64_t{1} << 32);
}

// The superblock's driver information block (its address at byte 48 of a version-0 superblock
// with 8-byte offsets, normally undefined): libhdf5 reads its 16-byte header, then allocates the
// size it declares before reading on (a fuzzed file declared 512 MB: oom-83943122…).
TEST(Hdf5Errors, ADriverInformationBlockOutsideTheFileOrLargerThanItIsRefused) {
  ScratchDir dir;
  const SmallLog log;
  const std::string bytes =
      file_bytes(write_h5(dir, "good.h5", [&](Writer& out) { log.write_tables(out); }));
  ASSERT_EQ(bytes[8], '\0');
  ASSERT_EQ(bytes.substr(48, 8), std::string(8, '\xff'));  // undefined in every file we write
  auto put = [](std::string& to, std::size_t at, std::uint64_t v, int size) {
    for (int i = 0; i < size; ++i)
      to[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
  };
  std::string outside = bytes;
  put(outside, 48, bytes.size() + 100, 8);
  expect_error(dir.write("outside.h5", outside),
               "outside.h5: byte 48: a damaged HDF5 file: the driver information block at "
               "address " +
                   std::to_string(bytes.size() + 100) + ", outside the file (" +
                   std::to_string(bytes.size()) + " bytes)");
  // A block appended to the file: version 0, its size, the driver's name, 8 bytes of it.
  std::string appended = bytes;
  put(appended, 48, bytes.size(), 8);
  appended += std::string(16, '\0') + std::string(8, 'x');
  put(appended, bytes.size() + 4, 536870912, 4);
  appended.replace(bytes.size() + 8, 8, "NCSAmult");
  const std::string total = std::to_string(appended.size());
  expect_error(dir.write("declares_more.h5", appended),
               "declares_more.h5: byte 48: a damaged HDF5 file: the driver information block at "
               "byte " +
                   std::to_string(bytes.size()) +
                   " declares 536870912 bytes, past the end of the file (" + total + " bytes)");
}

// A compact dataset keeps its rows in its object header, and libhdf5 1.10 copies the declared
// rows from however many the layout message stores: from a null pointer when it stores none (a
// fuzzed file crashed `replay` so, test/fuzz/corpus/hdf5/crash-422a55a5…), past the end of the
// buffer when it stores fewer. An intact compact dataset reads as a contiguous one does.
TEST(Hdf5Errors, ACompactDatasetStoringFewerBytesThanItsRowsIsRefusedBeforeLibhdf5CopiesThem) {
  ScratchDir dir;
  const SmallLog log;
  Config config = default_config();
  const std::string contiguous =
      write_h5(dir, "contiguous.h5", [&](Writer& out) { log.write_tables(out); });
  const std::string compact =
      write_h5(dir, "compact.h5", [&](Writer& out) { log.write_tables(out, kTpv, true); });
  expect_same_grid(read_grid(compact, config), read_grid(contiguous, config));

  // The layout message, version 3: version, class 0 (compact), the stored size (2 bytes), then
  // the rows themselves, the first of which is lon[0].
  const std::string bytes = file_bytes(compact);
  const std::size_t declared = 8 * log.lon.size();
  std::string message = {'\x03', '\0', static_cast<char>(declared & 0xFF),
                         static_cast<char>(declared >> 8)};
  message.append(reinterpret_cast<const char*>(&log.lon[0]), 8);
  const std::size_t layout = bytes.find(message);
  ASSERT_NE(layout, std::string::npos);
  ASSERT_EQ(bytes.find(message, layout + 1), std::string::npos);
  for (const std::size_t stored : {std::size_t{0}, std::size_t{8}, declared - 8}) {
    std::string damaged = bytes;
    damaged[layout + 2] = static_cast<char>(stored & 0xFF);
    damaged[layout + 3] = static_cast<char>(stored >> 8);
    expect_error(dir.write("stores_" + std::to_string(stored) + ".h5", damaged),
                 kTpv +
                     "/location/lon: declares 50 rows (400 bytes) in compact storage that "
                     "holds " +
                     std::to_string(stored) + " bytes: a damaged dataset");
  }
}

}  // namespace
}  // namespace jaia_aie::test
