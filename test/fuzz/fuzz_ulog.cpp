// libFuzzer target: the PX4 ULog reader (log/ulog_source.hpp) through read_log_grid, with the
// built-in configuration. Every input is given the ULog magic (its first 7 bytes are replaced)
// so that the mutations exercise the message stream rather than format recognition. Each input
// goes through an in-memory file (memfd). Bad input must be an InputError; anything else is a
// finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/log_reader.hpp"

namespace {

struct ULogMemoryFile {
  int fd = ::memfd_create("jaia-aie-fuzz-ulog", 0);
  std::string path = "/proc/self/fd/" + std::to_string(fd);

  void write(const std::string& bytes) const {
    if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n =
          ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ULogMemoryFile file;
  static const jaia_aie::Config config = jaia_aie::default_config();
  static const jaia_aie::LogReadOptions options = [] {
    jaia_aie::LogReadOptions o;
    o.warnings = false;
    return o;
  }();
  static const char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
  std::string bytes(reinterpret_cast<const char*>(data), size);
  std::memcpy(bytes.data(), kMagic, std::min(size, sizeof kMagic));
  file.write(bytes);
  std::int64_t steps = 0;
  try {
    jaia_aie::read_log_grid(
        file.path, config, [&steps](const jaia_aie::GridStep&) { ++steps; }, options);
  } catch (const jaia_aie::InputError&) {
    // Bad input, reported as such: the expected outcome for most mutations.
  }
  return 0;
}
