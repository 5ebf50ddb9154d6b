// libFuzzer target: the NMEA 0183 reader (log/nmea_source, log/nmea_sentence). Each input is read
// three times through an in-memory file (memfd): by the NMEA row source directly, whatever its
// first bytes look like, by `jaia-aie info`'s sentence listing (log/log_info), and through
// read_log_grid as a user's log would be (recognised by content, then the grid). Bad input must be
// an InputError; anything else is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/log_format.hpp"
#include "log/log_info.hpp"
#include "log/log_reader.hpp"
#include "log/nmea_source.hpp"

namespace {

struct NmeaMemoryFile {
  int fd = ::memfd_create("jaia-aie-fuzz-nmea", 0);
  std::string path = "/proc/self/fd/" + std::to_string(fd);

  void write(const std::uint8_t* data, std::size_t size) const {
    if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const NmeaMemoryFile file;
  static const jaia_aie::Config config = [] {
    jaia_aie::Config c = jaia_aie::default_config();
    c.hdf5.magnetic_declination_deg = -3.4;  // so that HDM and HDG reach the heading too
    return c;
  }();
  static const jaia_aie::LogReadOptions options = [] {
    jaia_aie::LogReadOptions o;
    o.warnings = false;
    return o;
  }();
  file.write(data, size);
  try {
    jaia_aie::log::LogInput input(file.path);
    const auto source = jaia_aie::log::open_nmea_source(input, config);
    std::vector<double> cells;
    while (source->next(cells)) {
      if (cells.size() != source->column_names().size()) std::abort();
    }
  } catch (const jaia_aie::InputError&) {
    // Bad input, reported as such.
  }
  try {
    (void)jaia_aie::log::nmea_listing(file.path);
  } catch (const jaia_aie::InputError&) {
  }
  std::int64_t steps = 0;
  try {
    jaia_aie::read_log_grid(
        file.path, config, [&steps](const jaia_aie::GridStep&) { ++steps; }, options);
  } catch (const jaia_aie::InputError&) {
  }
  return 0;
}
