// libFuzzer target: the HDF5 reader (log/hdf5_source.*) through the one log reader, rows handed
// on as `jaia-aie convert` takes them. Each input is written to a file named *.h5, so an input
// without the signature at byte 0 (a user block) is still read as HDF5. An input with no NodeStatus
// table is read with the IMU heading (and a declination), the configuration such a log needs. Bad
// input must be an InputError; anything else is a finding, and so is an HDF5 identifier left open
// after an input (a leaked file, dataset, type or space: libhdf5 then reports "infinite loop
// closing library" at exit, and the next H5Fopen of the same file would share its state), or
// error records left on the thread's HDF5 error stack (the same message when the thread is one
// of Python batch's workers: docs/hdf5.md, "Damaged files").
// libhdf5 itself is not instrumented: only crashes, hangs and memory inside it are seen.
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "log/log_reader.hpp"

namespace {

/// The file each input is written to: HDF5 opens files by name and resolves the name's real path,
/// so an in-memory file (memfd) will not do; a file in $TMPDIR (default /tmp), rewritten in place.
class Hdf5InputFile {
 public:
  Hdf5InputFile() {
    const char* tmp = std::getenv("TMPDIR");
    path_ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/jaia-aie-fuzz-hdf5-" +
            std::to_string(::getpid()) + ".h5";
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd_ < 0) std::abort();
  }
  ~Hdf5InputFile() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  Hdf5InputFile(const Hdf5InputFile&) = delete;
  Hdf5InputFile& operator=(const Hdf5InputFile&) = delete;

  const std::string& path() const { return path_; }

  void write(const std::uint8_t* data, std::size_t size) const {
    if (::ftruncate(fd_, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Hdf5InputFile file;
  static const jaia_aie::Config node_status = jaia_aie::default_config();
  static const jaia_aie::Config imu = [] {
    jaia_aie::Config c = jaia_aie::default_config();
    c.hdf5.heading = jaia_aie::Hdf5Heading::kImu;
    c.hdf5.magnetic_declination_deg = -7.5;
    return c;
  }();
  static const jaia_aie::LogReadOptions options = [] {
    jaia_aie::LogReadOptions o;
    o.warnings = false;
    o.allow_no_grid = true;
    o.on_row = [](const std::array<double, jaia_aie::log::kFieldCount>&) {};  // as convert
    return o;
  }();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const jaia_aie::Config& config =
      bytes.find("NodeStatus") == std::string_view::npos ? imu : node_status;
  file.write(data, size);
  try {
    jaia_aie::read_log_grid(
        file.path(), config, [](const jaia_aie::GridStep&) {}, options);
  } catch (const jaia_aie::InputError&) {
    // Bad input, reported as such: the expected outcome for most mutations.
  }
  const ssize_t open_ids = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  const ssize_t errors = H5Eget_num(H5E_DEFAULT);
  if (open_ids != 0 || errors != 0) {
    std::fprintf(stderr,
                 "fuzz_hdf5: after the input, %zd HDF5 identifier(s) open and %zd error record(s) "
                 "on the thread's error stack\n",
                 open_ids, errors);
    std::abort();
  }
  return 0;
}
