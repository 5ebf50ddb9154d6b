#pragma once
// The checksum that summary.json records for each file of a replay's set (docs/outputs.md):
// 64-bit XXH3 (xxHash 0.8, seed 0, Debian's libxxhash-dev, header-only), written as 16
// lowercase hexadecimal digits; `xxhsum -H3 FILE` prints the same. Not cryptographic: it tells
// a complete set from a mixed one, at memory speed (FNV-1a, before it, took ~1.3 ns a byte).
#include <cstddef>
#include <cstdint>
#include <string>

namespace jaia_aie {

/// XXH3-64 of `size` bytes at `data`.
std::uint64_t xxh3_64(const void* data, std::size_t size);

/// 16 lowercase hexadecimal digits.
std::string checksum_hex(std::uint64_t value);

/// Size in bytes and XXH3-64 checksum of a file's contents.
struct FileFingerprint {
  std::uint64_t bytes = 0;
  std::uint64_t xxh3_64 = 0;
};

/// Reads the file at `path`; throws InputError if it cannot.
FileFingerprint fingerprint_file(const std::string& path);

}  // namespace jaia_aie
