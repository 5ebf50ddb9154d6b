// libFuzzer target: the ArduPilot DataFlash reader (log/dataflash_*) through the one log reader,
// rows handed on as `jaia-aie convert` takes them, and `jaia-aie info`'s listing of the file
// (log/log_info). An input that does not begin as DataFlash
// does (A3 95 80: an FMT message) gets that prefix, so every mutation reaches the decoder.
// Bad input must be an InputError; anything else is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/log_info.hpp"
#include "log/log_reader.hpp"

namespace {

struct DataFlashMemoryFile {
  int fd = ::memfd_create("jaia-aie-fuzz-dataflash", 0);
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
  static const DataFlashMemoryFile file;
  static const jaia_aie::Config config = jaia_aie::default_config();
  static const jaia_aie::LogReadOptions options = [] {
    jaia_aie::LogReadOptions o;
    o.warnings = false;
    o.allow_no_grid = true;
    o.on_row = [](const std::array<double, jaia_aie::log::kFieldCount>&) {};  // as convert
    return o;
  }();
  static const std::string kPrefix("\xA3\x95\x80", 3);
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.compare(0, kPrefix.size(), kPrefix) != 0) bytes = kPrefix + bytes;
  file.write(bytes);
  try {
    (void)jaia_aie::log::dataflash_listing(file.path, config);
  } catch (const jaia_aie::InputError&) {
  }
  try {
    jaia_aie::read_log_grid(
        file.path, config, [](const jaia_aie::GridStep&) {}, options);
  } catch (const jaia_aie::InputError&) {
    // Bad input, reported as such.
  }
  return 0;
}
