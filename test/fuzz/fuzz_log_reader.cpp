// libFuzzer target: the streaming log reader (native CSV and Jaia Data Vision export names) with
// the built-in configuration, or, for a log whose first line names "thr_left", a foreign-CSV
// configuration (units, skid-steer commands, drop_repeated_fixes). The reader takes a path, so each
// input goes through an in-memory file (memfd) opened by name. Bad input must be an InputError;
// anything else is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/log_reader.hpp"

namespace {

struct MemoryFile {
  int fd = ::memfd_create("jaia-aie-fuzz-log", 0);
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
  static const MemoryFile file;
  static const jaia_aie::Config plain = jaia_aie::default_config();
  static const jaia_aie::Config foreign = [] {
    jaia_aie::Config c = jaia_aie::default_config();
    c.units = {{"time_s", "ms"}, {"heading_deg", "rad"}, {"sog_mps", "knots"}};
    c.commands.skid_steer =
        jaia_aie::SkidSteer{"thr_left", "thr_right", 1510.0, 400.0, true, false, true};
    c.drop_repeated_fixes = true;
    return c;
  }();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const bool skid = text.substr(0, text.find('\n')).find("thr_left") != std::string_view::npos;
  const jaia_aie::Config& config = skid ? foreign : plain;
  static const jaia_aie::LogReadOptions options = [] {
    jaia_aie::LogReadOptions o;
    o.warnings = false;
    return o;
  }();
  file.write(data, size);
  std::int64_t steps = 0;
  try {
    jaia_aie::read_log_grid(
        file.path, config, [&steps](const jaia_aie::GridStep&) { ++steps; }, options);
  } catch (const jaia_aie::InputError&) {
    // Bad input, reported as such: the expected outcome for most mutations.
  }
  return 0;
}
