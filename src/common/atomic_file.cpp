#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <string>
#include <vector>

#include "common/checksum.hpp"
#include "common/errors.hpp"
#include "common/signals.hpp"
#include "common/temporary_file.hpp"

namespace jaia_aie {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a named pipe";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "something that is not a regular file";
}

/// fsync of the file or directory at `path` (opened read-only, which Linux allows).
bool sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: the file system cannot sync
  ::close(fd);
  return ok;
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

/// A std::streambuf over a file descriptor that checksums every byte it writes, in order.
class AtomicOutputFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer() override { close(); }

  /// Writes what is buffered; false (errno set) if a write failed.
  bool flush() { return drain(); }
  /// fsync; false (errno set) if it failed.
  bool sync_to_disk() { return ::fsync(fd_) == 0 || errno == EINVAL; }  // EINVAL: cannot sync
  /// Closes the descriptor; false (errno set) if close reports a delayed write error.
  bool close() {
    if (fd_ < 0) return true;
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t checksum() const { return hash_.digest(); }
  /// The errno of the write that failed (0: none did).
  int write_error() const { return write_error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  std::streamsize xsputn(const char* data, std::streamsize count) override {
    const auto size = static_cast<std::size_t>(count);
    if (size < buffer_.size() / 4) return std::streambuf::xsputn(data, count);
    // Large pieces (the writers' 256 kB texts) go straight to the file, after what is buffered.
    if (!drain() || !write_all(data, size)) return 0;
    return count;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const auto size = static_cast<std::size_t>(pptr() - pbase());
    if (size > 0 && !write_all(pbase(), size)) return false;
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }
  bool write_all(const char* data, std::size_t size) {
    if (fd_ < 0 || write_error_ != 0) return false;
    hash_.update(data, size);
    bytes_ += size;
    while (size > 0) {
      const ssize_t written = ::write(fd_, data, size);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {  // a short write was retried: this one says why
        write_error_ = written < 0 ? errno : EIO;
        return false;
      }
      data += written;
      size -= static_cast<std::size_t>(written);
    }
    start_writeback();
    return true;
  }
  /// Every 8 MiB, asks the kernel to start writing the new part to disk without waiting for
  /// it, so that commit()'s fsync finds little left to do (on a 200 MB estimates.csv it waited
  /// 0.1 s). Best effort: fsync still reports any error.
  void start_writeback() {
#ifdef SYNC_FILE_RANGE_WRITE
    constexpr std::uint64_t kWritebackBytes = std::uint64_t{8} << 20;
    if (bytes_ - written_back_ < kWritebackBytes) return;
    ::sync_file_range(fd_, static_cast<off_t>(written_back_),
                      static_cast<off_t>(bytes_ - written_back_), SYNC_FILE_RANGE_WRITE);
    written_back_ = bytes_;
#endif
  }

  int fd_;
  std::vector<char> buffer_;
  Xxh3Stream hash_;
  std::uint64_t bytes_ = 0, written_back_ = 0;
  int write_error_ = 0;
};

void require_regular_file_or_absent(const std::string& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode)) return;
  throw InputError(path + ": refusing to replace " + kind_of(info.st_mode) +
                   " (outputs are written to regular files only; remove it or choose another "
                   "path)");
}

namespace {

/// Removes "<path>.tmp-<pid>" files whose process is gone: what a run killed by SIGKILL (which
/// no handler sees) left behind. A live process's temporary file, another run writing the same
/// output now, is kept.
void sweep_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const std::string prefix = target.filename().string() + ".tmp-";
  std::error_code error;
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    std::error_code ignored;
    if (fs::is_regular_file(fs::symlink_status(it->path(), ignored)))
      fs::remove(it->path(), ignored);
  }
}

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)),
      temporary_path_(path_ + ".tmp-" + std::to_string(static_cast<long>(::getpid()))),
      stream_(nullptr) {
  require_regular_file_or_absent(path_);
  sweep_stale_temporaries(path_);
  ::unlink(temporary_path_.c_str());  // a stale one (or a link planted there) is not followed
  signal_slot_ = register_temporary_path(temporary_path_);
  const int fd =
      ::open(temporary_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    unregister_temporary_path(signal_slot_);
    const std::string directory = directory_of(path_);
    struct stat info {};
    if (error == ENOENT && ::stat(directory.c_str(), &info) != 0)
      throw InputError(path_ + ": cannot open for writing: the directory " + directory +
                       " does not exist");
    throw InputError(path_ +
                     ": cannot open for writing: " + describe_write_error(error, directory));
  }
  buffer_ = std::make_unique<Buffer>(fd);
  stream_.rdbuf(buffer_.get());
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    buffer_->close();
    std::remove(temporary_path_.c_str());
  }
  unregister_temporary_path(signal_slot_);
}

void AtomicOutputFile::commit() {
  stream_.flush();
  if (!stream_ || !buffer_->flush()) {
    buffer_->close();
    throw_write_failure();
  }
  if (!buffer_->sync_to_disk())
    throw InputError(path_ + ": cannot sync the finished file to disk: " + std::strerror(errno));
  if (!buffer_->close())  // NFS and others report a delayed write error here
    throw InputError(path_ + ": write failed: " + describe_write_error(errno, directory_of(path_)));
  require_regular_file_or_absent(path_);  // again: something may have appeared meanwhile
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_ +
                     ": cannot rename the finished file into place: " + std::strerror(errno));
  }
  committed_ = true;
  unregister_temporary_path(signal_slot_);
  signal_slot_ = -1;
  bytes_ = buffer_->bytes();
  xxh3_64_ = buffer_->checksum();
  sync_path(directory_of(path_), O_DIRECTORY);  // the rename itself; best effort
}

void AtomicOutputFile::throw_write_failure() const {
  const int error = buffer_->write_error() != 0 ? buffer_->write_error() : EIO;
  throw InputError(path_ + ": write failed: " + describe_write_error(error, directory_of(path_)));
}

void check_output_path(const std::string& path) {
  const AtomicOutputFile probe(path);  // its temporary file is created, then removed
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicOutputFile file(path);
  file.stream() << contents;
  file.commit();
}

}  // namespace jaia_aie
