# Shared set-up for scripts/demo.sh and scripts/test.sh: install what is missing, then build.
# Sourced, not run. Works on a fresh Debian 12 machine as root or with sudo.
set -euo pipefail

JAIA_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JAIA_JOBS="${JAIA_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Debian packages the build and the tests need (dpkg-dev and file: the Debian package's
# shared-library dependencies, scripts/package.sh; python3-dev and python3-venv: the Python
# package, scripts/python_test.sh; clang, libFuzzer and compiler-rt's sanitizer runtimes: the fuzz
# targets, scripts/fuzz.sh; xxhash: `xxhsum`, the reliability test's independent check of
# summary.json's checksums).
JAIA_PACKAGES=(build-essential cmake ninja-build pkg-config libeigen3-dev libceres-dev
  nlohmann-json3-dev libgtest-dev libcli11-dev libgeographiclib-dev libhdf5-dev
  libbenchmark-dev libnlopt-cxx-dev libxxhash-dev clang-format python3 dpkg-dev file
  python3-dev python3-venv clang libfuzzer-14-dev libclang-rt-14-dev xxhash)
# Those that nothing compiled needs, only what runs afterwards: matplotlib, for the figures
# (scripts/plot.py, the plot_script test); chromium and chromium-driver, for the report's browser
# test (python/tests/test_report_browser.py, docs/report.md). They bring 65 of the 137 packages a
# fresh machine here lacks, 34–40 s of installation alone (docs/testing.md, "CI duration"), so
# scripts/test.sh installs them while it compiles.
JAIA_LATE_PACKAGES=(python3-matplotlib chromium chromium-driver)

# jaia_install_packages [PACKAGE...]: installs those of the packages (by default all of both
# lists) that are missing.
jaia_install_packages() {
  local wanted=("$@") missing=()
  [ ${#wanted[@]} -gt 0 ] || wanted=("${JAIA_PACKAGES[@]}" "${JAIA_LATE_PACKAGES[@]}")
  for package in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$package")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "==> Installing missing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Both builds use clang: it compiles this template-heavy code base about twice as fast as GCC
# (docs/testing.md, "CI duration"), and libFuzzer needs it. GCC, Debian's default compiler, still
# compiles every public header with warnings as errors in the install_consumer test.
JAIA_CLANG=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)

# The optimised build that the demo, the tests, the benchmarks and the Python package share:
# -O2 without debug information (it makes the template-heavy tests compile markedly slower),
# position-independent so that the Python extension module links its libraries. Its tests are
# those of the optimised code itself, the golden replay, the tuner's and the command's
# (JAIA_AIE_TEST_SET=optimised): the sanitizer build compiles the others' test code at the same
# -O1 and runs it with more checks (docs/testing.md, "CI duration").
JAIA_RELEASE_DIR="$JAIA_ROOT/build/release"
JAIA_RELEASE_ARGS=("${JAIA_CLANG[@]}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG"
  -DJAIA_AIE_WERROR=ON -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DJAIA_AIE_TEST_SET=optimised)

# The sanitizer build, which also builds the fuzz targets: -O1 and line tables for the
# sanitizers' stack traces, no benchmarks.
JAIA_SANITIZE_DIR="$JAIA_ROOT/build/sanitize"
JAIA_SANITIZE_ARGS=("${JAIA_CLANG[@]}" -DCMAKE_BUILD_TYPE=Debug
  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" -DJAIA_AIE_WERROR=ON -DJAIA_AIE_SANITIZE=ON
  -DJAIA_AIE_FUZZ=ON -DJAIA_AIE_BUILD_BENCHMARKS=OFF)

# jaia_configure BUILD_DIR [cmake args...]
jaia_configure() {
  local build_dir="$1"
  shift
  cmake -S "$JAIA_ROOT" -B "$build_dir" -G Ninja "$@" >/dev/null
}

jaia_build() {
  local build_dir="$1"
  shift
  cmake --build "$build_dir" --parallel "$JAIA_JOBS" "$@"
}

# jaia_cpu_seconds: the CPU time (user + system) of this shell's finished children so far, in
# whole seconds: beside a wall time it tells a slower machine from more work.
jaia_cpu_seconds() {
  # Fields 16 and 17 of /proc/PID/stat: the reaped children's user and system time in clock ticks
  # ($$ is this shell even inside the command substitution, whose own children are none). Bash
  # reaps a background job as soon as it ends, whether or not `wait` has been called yet.
  awk -v tick="$(getconf CLK_TCK)" '{ printf "%d", ($16 + $17) / tick }' "/proc/$$/stat"
}

# jaia_stage NAME: prints a stage header and the wall and CPU time the previous stage took (a
# background job's CPU counts in the stage during which it ends).
JAIA_STAGE_NAME=""
JAIA_STAGE_START=$SECONDS
JAIA_STAGE_CPU=0
jaia_stage() {
  local cpu
  cpu=$(jaia_cpu_seconds)
  [ -n "$JAIA_STAGE_NAME" ] &&
    echo "    ($JAIA_STAGE_NAME: $((SECONDS - JAIA_STAGE_START)) s, $((cpu - JAIA_STAGE_CPU)) s of CPU)"
  JAIA_STAGE_NAME="$1"
  JAIA_STAGE_START=$SECONDS
  JAIA_STAGE_CPU=$cpu
  [ -n "$1" ] && echo "==> $1"
  return 0
}
