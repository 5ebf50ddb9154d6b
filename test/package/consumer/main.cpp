// The unpacked package's CMake files give a consumer the packaged headers and, through them,
// Eigen. One header that needs Eigen is enough for that: every public header is compiled with
// the system's compiler and strict warnings by the install_consumer test, against the same files
// (run_package_test.cmake checks that the package's headers are the sources').
#include <jaia_aie/presets.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto surge = jaia_aie::surge_preset<double>();
  // The paper's surge model over its 0.546 s step: e = exp(-a T) = exp(-0.66397 × 0.546).
  const double e = surge.model().A()(1, 1);
  const bool ok = std::fabs(e - std::exp(-0.66397 * 0.546)) < 1e-12;
  std::printf(ok ? "consumer ok\n" : "consumer FAILED\n");
  return ok ? 0 : 1;
}
