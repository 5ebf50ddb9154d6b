#pragma once
// The HDF5 log reader's entry points (the layout: log/hdf5_layout.hpp, docs/hdf5.md). No HDF5
// type appears here: the library is an implementation detail of hdf5_source.cpp.
#include <memory>
#include <string>

#include "config/config.hpp"
#include "log/row_source.hpp"

namespace jaia_aie::log {

/// The rows of the HDF5 log at `path`: the canonical columns at config.hdf5's dataset paths,
/// merged in time order. Throws InputError "FILE: DATASET: what" on a bad file.
std::unique_ptr<RowSource> open_hdf5_source(const std::string& path, const Config& config);

}  // namespace jaia_aie::log
