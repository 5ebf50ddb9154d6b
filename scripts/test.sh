#!/usr/bin/env bash
# Quick start, step 2: install what is missing, build with warnings as errors, and run the whole
# test suite through ctest: once optimised (-O2), once under AddressSanitizer and
# UndefinedBehaviorSanitizer.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

jaia_install_packages

release="$JAIA_ROOT/build/release"
echo "==> Optimised build ($release)"
jaia_configure "$release" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJAIA_AIE_WERROR=ON
jaia_build "$release"
echo "==> Tests (optimised)"
ctest --test-dir "$release" --output-on-failure --parallel "$JAIA_JOBS" --timeout 900

sanitize="$JAIA_ROOT/build/sanitize"
echo "==> Sanitizer build ($sanitize)"
jaia_configure "$sanitize" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" \
  -DJAIA_AIE_WERROR=ON -DJAIA_AIE_SANITIZE=ON -DJAIA_AIE_BUILD_BENCHMARKS=OFF
jaia_build "$sanitize"
echo "==> Tests (AddressSanitizer + UndefinedBehaviorSanitizer)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$sanitize" --output-on-failure --parallel "$JAIA_JOBS" --timeout 1800
