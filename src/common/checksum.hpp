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

/// XXH3-64 of bytes given in pieces: the value of xxh3_64 over their concatenation.
class Xxh3Stream {
 public:
  Xxh3Stream();
  void update(const void* data, std::size_t size);
  std::uint64_t digest() const;

 private:
  alignas(64) unsigned char state_[640];  // XXH3_state_t (checked in checksum.cpp)
};

/// 16 lowercase hexadecimal digits.
std::string checksum_hex(std::uint64_t value);

}  // namespace jaia_aie
