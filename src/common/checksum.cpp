#include "common/checksum.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "common/errors.hpp"

#define XXH_INLINE_ALL  // header-only: no run-time library to depend on
#include <xxhash.h>

namespace jaia_aie {

std::uint64_t xxh3_64(const void* data, std::size_t size) { return XXH3_64bits(data, size); }

std::string checksum_hex(std::uint64_t value) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) out[static_cast<std::size_t>(i)] = kDigits[value & 15];
  return out;
}

FileFingerprint fingerprint_file(const std::string& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) throw InputError(path + ": cannot read back: " + std::strerror(errno));
  XXH3_state_t state;
  XXH3_INITSTATE(&state);
  XXH3_64bits_reset(&state);
  FileFingerprint out;
  std::vector<char> chunk(std::size_t{1} << 20);
  std::size_t got = 0;
  while ((got = std::fread(chunk.data(), 1, chunk.size(), file.get())) > 0) {
    XXH3_64bits_update(&state, chunk.data(), got);
    out.bytes += got;
  }
  if (std::ferror(file.get())) throw InputError(path + ": read error while checksumming");
  out.xxh3_64 = XXH3_64bits_digest(&state);
  return out;
}

}  // namespace jaia_aie
