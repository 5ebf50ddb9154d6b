#pragma once
// A minimal HDF5 writer for the layout goby_log_tool writes (log/hdf5_layout.hpp): 1-D datasets
// at absolute paths, the groups created on the way. For the fixture generator and the tests; the
// files are deterministic (no object timestamps), so a regenerated sample is byte for byte the
// same. No HDF5 type appears here.
#include <cstdint>
#include <string>
#include <vector>

namespace jaia_aie::log::hdf5 {

class Writer {
 public:
  /// Creates (truncates) `path`; throws InputError if it cannot.
  explicit Writer(const std::string& path);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void write(const std::string& dataset, const std::vector<double>& values);
  void write(const std::string& dataset, const std::vector<std::int32_t>& values);
  void write(const std::string& dataset, const std::vector<std::uint64_t>& values);
  /// A 2-D dataset of fixed-width strings, as goby writes a string field.
  void write_strings(const std::string& dataset, const std::vector<std::string>& values);
  /// A float64 dataset that declares `rows` rows but has none written (its storage never
  /// allocated): the tests' file that declares far more than it holds.
  void declare_unwritten(const std::string& dataset, std::uint64_t rows);
  /// A float64 dataset stored in its object header (HDF5's compact layout, which writers may
  /// choose for small datasets) instead of a contiguous block.
  void write_compact(const std::string& dataset, const std::vector<double>& values);
  /// Flushes and closes (also done by the destructor, which cannot report errors).
  void close();

 private:
  void ensure_groups(const std::string& dataset);
  void write_raw(const std::string& dataset, std::int64_t memory_type, std::int64_t file_type,
                 const void* data, std::size_t count, std::uint64_t declared_rows = 0,
                 bool compact = false);
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
};

}  // namespace jaia_aie::log::hdf5
