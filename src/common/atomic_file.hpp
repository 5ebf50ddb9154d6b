#pragma once
// Output files that appear only when complete: written to a temporary name in the same
// directory, synced to disk and renamed on commit(), so a failed or interrupted run never leaves
// a file that looks finished. Outputs go to regular files only: an existing symbolic link, named
// pipe, device or directory at the path is refused, never replaced. The temporary file is
// removed on SIGINT/SIGTERM/SIGHUP too (common/signals.hpp). The checksum is taken of the bytes
// as they are written, so the file is never read back.
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

namespace jaia_aie {

/// Throws InputError "PATH: refusing to replace a symbolic link (...)" when something other
/// than a regular file exists at `path`.
void require_regular_file_or_absent(const std::string& path);

class AtomicOutputFile {
 public:
  /// Opens "<path>.tmp-<pid>" for writing; throws InputError if it cannot or if `path` exists
  /// and is not a regular file. Removes first any "<path>.tmp-<pid>" whose process is gone
  /// (left by a run killed with SIGKILL).
  explicit AtomicOutputFile(std::string path);
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicOutputFile();

  std::ostream& stream() { return stream_; }
  /// Flushes, checks for write errors, records size and checksum, fsyncs and renames to the
  /// final path (then fsyncs the directory); throws InputError on failure.
  void commit();
  const std::string& path() const { return path_; }
  /// Throws InputError "PATH: write failed: why", a full file system or a file size limit named
  /// with the directory: for a caller whose stream() has failed.
  [[noreturn]] void throw_write_failure() const;
  /// After commit(): the file's size in bytes and its XXH3-64 (common/checksum.hpp).
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t xxh3_64() const { return xxh3_64_; }

 private:
  class Buffer;  // the stream's buffer: writes to the file descriptor, hashing what it writes
  std::string path_;
  std::string temporary_path_;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
  int signal_slot_ = -1;
  bool committed_ = false;
  std::uint64_t bytes_ = 0, xxh3_64_ = 0;
};

/// Checks, before a long computation, that an output can be written at `path` (its directory
/// exists and takes a new file, and nothing but a regular file is there) by creating and removing
/// its temporary file; throws InputError naming the path and the reason otherwise.
void check_output_path(const std::string& path);

/// Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace jaia_aie
