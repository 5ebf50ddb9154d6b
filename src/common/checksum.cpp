#include "common/checksum.hpp"

#include <new>

#define XXH_INLINE_ALL  // header-only: no run-time library to depend on
#include <xxhash.h>

namespace jaia_aie {

namespace {
static_assert(sizeof(XXH3_state_t) <= sizeof(unsigned char[640]) && alignof(XXH3_state_t) <= 64,
              "Xxh3Stream's storage holds an XXH3_state_t");
XXH3_state_t* as_state(unsigned char* storage) {
  return std::launder(reinterpret_cast<XXH3_state_t*>(storage));
}
const XXH3_state_t* as_state(const unsigned char* storage) {
  return std::launder(reinterpret_cast<const XXH3_state_t*>(storage));
}
}  // namespace

std::uint64_t xxh3_64(const void* data, std::size_t size) { return XXH3_64bits(data, size); }

Xxh3Stream::Xxh3Stream() {
  XXH3_state_t* state = new (state_) XXH3_state_t;
  XXH3_INITSTATE(state);
  XXH3_64bits_reset(state);
}

void Xxh3Stream::update(const void* data, std::size_t size) {
  XXH3_64bits_update(as_state(state_), data, size);
}

std::uint64_t Xxh3Stream::digest() const { return XXH3_64bits_digest(as_state(state_)); }

std::string checksum_hex(std::uint64_t value) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) out[static_cast<std::size_t>(i)] = kDigits[value & 15];
  return out;
}

}  // namespace jaia_aie
