#pragma once
// Output files that appear only when complete: written to a temporary name in the same
// directory and renamed on commit(), so a failed run never leaves a file that looks finished.
#include <fstream>
#include <string>

namespace jaia_aie {

class AtomicOutputFile {
 public:
  /// Opens "<path>.tmp-<pid>" for writing; throws InputError if it cannot.
  explicit AtomicOutputFile(std::string path);
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicOutputFile();

  std::ostream& stream() { return stream_; }
  /// Flushes, checks for write errors and renames to the final path; throws InputError on failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace jaia_aie
