#pragma once
// The firmware tests' one failure count (no GoogleTest: it needs exceptions enabled in its own
// headers' users).
#include <cstdio>

namespace firmware_test {

inline int failures = 0;

inline void check(bool condition, const char* what) {
  if (condition) return;
  std::printf("FAILED: %s\n", what);
  ++failures;
}

}  // namespace firmware_test
