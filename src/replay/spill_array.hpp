#pragma once
// An append-only array of plain records whose older part lives in an anonymous temporary file
// once it outgrows a fixed in-memory chunk, so that memory does not grow with a log's length
// (the approach of the resampler's step spill, log/resampler.cpp). The file is an anonymous
// temporary file (common/temporary_file.hpp): nothing is left behind even after a crash.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "common/errors.hpp"
#include "common/temporary_file.hpp"

namespace jaia_aie {

template <class T>
class SpillArray {
  static_assert(std::is_trivially_copyable_v<T>, "records are spilled as raw bytes");

 public:
  /// `chunk`: records kept in memory (the write buffer, and the read cache, each this long).
  explicit SpillArray(std::size_t chunk = 1024) : chunk_(chunk == 0 ? 1 : chunk) {
    tail_.reserve(chunk_);
  }
  SpillArray(const SpillArray&) = delete;
  SpillArray& operator=(const SpillArray&) = delete;
  ~SpillArray() {
    if (fd_ >= 0) ::close(fd_);
  }

  std::int64_t size() const { return in_file_ + static_cast<std::int64_t>(tail_.size()); }
  bool spilled() const { return in_file_ > 0; }

  void push_back(const T& value) {
    if (tail_.size() == chunk_) flush();
    tail_.push_back(value);
  }

  /// Record i (0 <= i < size()). Sequential reads in either direction cost one file read per
  /// chunk.
  const T& operator[](std::int64_t i) {
    if (i >= in_file_) return tail_[static_cast<std::size_t>(i - in_file_)];
    if (!(i >= cache_first_ && i < cache_first_ + static_cast<std::int64_t>(cache_.size())))
      load(i);
    return cache_[static_cast<std::size_t>(i - cache_first_)];
  }

  /// Empties the array (the file is truncated, not removed).
  void clear() {
    tail_.clear();
    cache_.clear();
    in_file_ = 0;
    cache_first_ = 0;
    if (fd_ >= 0 && ::ftruncate(fd_, 0) != 0)
      throw InputError(std::string("cannot truncate a temporary file: ") + std::strerror(errno));
  }

 private:
  void open() { fd_ = anonymous_temporary_descriptor("a spilled replay array"); }
  void flush() {
    if (fd_ < 0) open();
    const std::size_t bytes = tail_.size() * sizeof(T);
    const auto offset = static_cast<off_t>(in_file_) * static_cast<off_t>(sizeof(T));
    // A short write is retried: the retry reports why (a full disk, a file size limit).
    for (std::size_t done = 0; done < bytes;) {
      const ssize_t n = ::pwrite(fd_, reinterpret_cast<const char*>(tail_.data()) + done,
                                 bytes - done, offset + static_cast<off_t>(done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw InputError(temporary_write_error("a spilled replay array", n < 0 ? errno : EIO));
      done += static_cast<std::size_t>(n);
    }
    in_file_ += static_cast<std::int64_t>(tail_.size());
    tail_.clear();
  }
  void load(std::int64_t i) {
    const auto chunk = static_cast<std::int64_t>(chunk_);
    cache_first_ = i / chunk * chunk;
    const std::int64_t count = std::min(chunk, in_file_ - cache_first_);
    cache_.resize(static_cast<std::size_t>(count));
    const std::size_t bytes = static_cast<std::size_t>(count) * sizeof(T);
    const auto offset = static_cast<off_t>(cache_first_) * static_cast<off_t>(sizeof(T));
    if (::pread(fd_, cache_.data(), bytes, offset) != static_cast<ssize_t>(bytes))
      throw InputError("cannot read back a temporary file");
  }

  std::size_t chunk_;
  std::vector<T> tail_, cache_;
  std::int64_t in_file_ = 0, cache_first_ = 0;
  int fd_ = -1;
};

}  // namespace jaia_aie
