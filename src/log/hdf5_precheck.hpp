#pragma once
// Checks an HDF5 file's bytes before libhdf5 parses them, for damage that libhdf5 1.10 does not
// detect itself and on which it would read outside its buffers (docs/hdf5.md, "Damaged files").
// No HDF5 type appears here; the checks read the file with plain I/O, a block at a time.
#include <cstdint>
#include <string>

namespace jaia_aie::log::hdf5 {

/// The byte offset of the HDF5 superblock (its signature at 0 or, after a user block, at 512,
/// 1024, 2048, ... up to 1 MiB), or -1 when `path` is not a regular file with that signature.
std::int64_t find_superblock(const std::string& path);

/// Throws InputError "PATH: byte N: what" when an address libhdf5 follows from the root through
/// old-style groups (object headers and their continuations, symbol table messages, B-tree nodes,
/// symbol table nodes and entries) lies outside the file or is undefined: libhdf5 1.10 reads it
/// without that check; and when the superblock's driver information block lies outside the file
/// or declares more than it holds (libhdf5 allocates that first). Other structures (version 2
/// superblocks and object headers) are left to libhdf5.
void check_group_addresses(const std::string& path, std::int64_t superblock);

/// Throws InputError "PATH: byte N: what" when a local heap (the names of an old-style group's
/// links) has a data segment inside the file whose last name is not terminated: libhdf5 copies
/// a link's name up to its NUL byte and would read past the heap. A heap whose unterminated tail
/// is free space (never a name) passes. Throws too when a heap's data segment begins in the file
/// and is declared to run past its end: libhdf5 would first allocate the declared size.
void check_local_heaps(const std::string& path, std::int64_t superblock);

}  // namespace jaia_aie::log::hdf5
