#include "log/hdf5_writer.hpp"

#include <hdf5.h>

#include <algorithm>

#include "common/errors.hpp"

namespace jaia_aie::log::hdf5 {

namespace {

/// A creation property list without object timestamps (deterministic files).
hid_t untimed(hid_t property_class) {
  const hid_t list = H5Pcreate(property_class);
  H5Pset_obj_track_times(list, 0);
  return list;
}

}  // namespace

Writer::Writer(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot create the HDF5 file");
}

Writer::~Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

void Writer::close() {
  if (file_ >= 0 && H5Fclose(file_) < 0) {
    file_ = -1;
    throw InputError(path_ + ": cannot write the HDF5 file");
  }
  file_ = -1;
}

void Writer::ensure_groups(const std::string& dataset) {
  for (std::size_t slash = dataset.find('/', 1); slash != std::string::npos;
       slash = dataset.find('/', slash + 1)) {
    const std::string group = dataset.substr(0, slash);
    if (H5Lexists(file_, group.c_str(), H5P_DEFAULT) > 0) continue;
    const hid_t gcpl = untimed(H5P_GROUP_CREATE);
    const hid_t id = H5Gcreate2(file_, group.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    if (id < 0) throw InputError(path_ + ": " + group + ": cannot create the group");
    H5Gclose(id);
  }
}

void Writer::write_raw(const std::string& dataset, std::int64_t memory_type, std::int64_t file_type,
                       const void* data, std::size_t count, std::uint64_t declared_rows,
                       bool compact) {
  ensure_groups(dataset);
  const hsize_t dims[1] = {declared_rows > 0 ? declared_rows : count};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t dcpl = untimed(H5P_DATASET_CREATE);
  if (compact) H5Pset_layout(dcpl, H5D_COMPACT);
  const hid_t set =
      H5Dcreate2(file_, dataset.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  const bool ok = set >= 0 && (count == 0 || H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL,
                                                      H5P_DEFAULT, data) >= 0);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!ok) throw InputError(path_ + ": " + dataset + ": cannot write the dataset");
}

void Writer::declare_unwritten(const std::string& dataset, std::uint64_t rows) {
  write_raw(dataset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, nullptr, 0, rows);
}

void Writer::write_compact(const std::string& dataset, const std::vector<double>& values) {
  write_raw(dataset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, values.data(), values.size(), 0, true);
}

void Writer::write(const std::string& dataset, const std::vector<double>& values) {
  write_raw(dataset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, values.data(), values.size());
}

void Writer::write(const std::string& dataset, const std::vector<std::int32_t>& values) {
  write_raw(dataset, H5T_NATIVE_INT32, H5T_STD_I32LE, values.data(), values.size());
}

void Writer::write(const std::string& dataset, const std::vector<std::uint64_t>& values) {
  write_raw(dataset, H5T_NATIVE_UINT64, H5T_STD_U64LE, values.data(), values.size());
}

void Writer::write_strings(const std::string& dataset, const std::vector<std::string>& values) {
  ensure_groups(dataset);
  std::size_t width = 1;
  for (const std::string& value : values) width = std::max(width, value.size());
  std::vector<char> chars(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::copy(values[i].begin(), values[i].end(), chars.begin() + static_cast<long>(i * width));
  const hsize_t dims[2] = {values.size(), width};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t dcpl = untimed(H5P_DATASET_CREATE);
  const hid_t set =
      H5Dcreate2(file_, dataset.c_str(), H5T_NATIVE_CHAR, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  const bool ok = set >= 0 && (chars.empty() || H5Dwrite(set, H5T_NATIVE_CHAR, H5S_ALL, H5S_ALL,
                                                         H5P_DEFAULT, chars.data()) >= 0);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!ok) throw InputError(path_ + ": " + dataset + ": cannot write the dataset");
}

}  // namespace jaia_aie::log::hdf5
