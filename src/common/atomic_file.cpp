#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/checksum.hpp"
#include "common/errors.hpp"
#include "common/signals.hpp"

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

void require_regular_file_or_absent(const std::string& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode)) return;
  throw InputError(path + ": refusing to replace " + kind_of(info.st_mode) +
                   " (outputs are written to regular files only; remove it or choose another "
                   "path)");
}

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)),
      temporary_path_(path_ + ".tmp-" + std::to_string(static_cast<long>(::getpid()))) {
  require_regular_file_or_absent(path_);
  ::unlink(temporary_path_.c_str());  // a stale one (or a link planted there) is not followed
  signal_slot_ = register_temporary_path(temporary_path_);
  stream_.open(temporary_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!stream_) {
    const int error = errno;
    unregister_temporary_path(signal_slot_);
    throw InputError(path_ + ": cannot open for writing: " + std::strerror(error));
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    stream_.close();
    std::remove(temporary_path_.c_str());
  }
  unregister_temporary_path(signal_slot_);
}

void AtomicOutputFile::commit() {
  stream_.flush();
  const bool write_ok = static_cast<bool>(stream_);
  stream_.close();
  if (!write_ok || stream_.fail()) {
    throw InputError(path_ + ": write failed (disk full or file system error)");
  }
  const FileFingerprint fingerprint = fingerprint_file(temporary_path_);
  if (!sync_path(temporary_path_, 0))
    throw InputError(path_ + ": cannot sync the finished file to disk: " + std::strerror(errno));
  require_regular_file_or_absent(path_);  // again: something may have appeared meanwhile
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_ +
                     ": cannot rename the finished file into place: " + std::strerror(errno));
  }
  committed_ = true;
  unregister_temporary_path(signal_slot_);
  signal_slot_ = -1;
  bytes_ = fingerprint.bytes;
  xxh3_64_ = fingerprint.xxh3_64;
  sync_path(directory_of(path_), O_DIRECTORY);  // the rename itself; best effort
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicOutputFile file(path);
  file.stream() << contents;
  file.commit();
}

}  // namespace jaia_aie
