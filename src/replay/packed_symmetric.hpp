#pragma once
// A symmetric N×N matrix (column-major) as its lower triangle, column by column: what the spilled
// replay arrays keep of an exactly symmetric covariance (the filters symmetrise theirs exactly),
// N (N + 1) / 2 numbers instead of N², without loss.
namespace jaia_aie {

template <int N>
inline constexpr int kPackedSymmetricSize = N*(N + 1) / 2;

template <int N>
void pack_lower(const double* full, double* lower) {
  for (int j = 0, n = 0; j < N; ++j)
    for (int i = j; i < N; ++i) lower[n++] = full[j * N + i];
}

template <int N>
void unpack_lower(const double* lower, double* full) {
  for (int j = 0, n = 0; j < N; ++j)
    for (int i = j; i < N; ++i, ++n) full[j * N + i] = full[i * N + j] = lower[n];
}

}  // namespace jaia_aie
