#!/usr/bin/env bash
# Quick start, step 2: install what is missing, check the formatting, build with warnings as
# errors, and run the whole test suite through ctest: once optimised (-O2), once under
# AddressSanitizer and UndefinedBehaviorSanitizer; the Python package against the optimised
# build's libraries; the docs' examples (scripts/docs_examples.py) with that build and package;
# then the libFuzzer targets (scripts/fuzz.sh), from the sanitizer build, for what is left of a
# 13-minute budget (JAIA_TEST_BUDGET_S=780).
# docs/testing.md, "What scripts/test.sh runs".
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

test_budget_s="${JAIA_TEST_BUDGET_S:-780}"
if ! [[ "$test_budget_s" =~ ^[0-9]+$ ]]; then
  echo "jaia-aie test: JAIA_TEST_BUDGET_S=$test_budget_s: expected a whole number of seconds" >&2
  exit 2
fi

# wait_for PID LOG WHAT: waits for a background job; if it failed, prints its log and stops.
wait_for() {
  wait "$1" && return 0
  cat "$2" >&2
  echo "jaia-aie test: $3 failed (its log above)" >&2
  exit 1
}

jaia_install_packages "${JAIA_PACKAGES[@]}"
# What only the tests need installs while the C++ compiles (apt's own lock: one install at a time).
mkdir -p "$JAIA_ROOT/build"
late_packages_log="$JAIA_ROOT/build/late-packages.log"
jaia_install_packages "${JAIA_LATE_PACKAGES[@]}" >"$late_packages_log" 2>&1 &
late_packages=$!

# The Python environment (PyPI downloads: network, not CPU) is made while the C++ compiles.
python_prepare_log="$JAIA_ROOT/build/python-prepare.log"
bash "$JAIA_ROOT/scripts/python_test.sh" --prepare >"$python_prepare_log" 2>&1 &
python_prepare=$!

jaia_stage "Formatting (clang-format --dry-run --Werror)"
if git -C "$JAIA_ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t sources < <(git -C "$JAIA_ROOT" ls-files '*.hpp' '*.cpp' '*.h')
else
  mapfile -t sources < <(cd "$JAIA_ROOT" && find include src apps test benchmark python/src \
    -name '*.hpp' -o -name '*.cpp' -o -name '*.h')
fi
(cd "$JAIA_ROOT" && clang-format --dry-run --Werror "${sources[@]}")

jaia_stage "Optimised build ($JAIA_RELEASE_DIR)"
jaia_configure "$JAIA_RELEASE_DIR" "${JAIA_RELEASE_ARGS[@]}"
jaia_build "$JAIA_RELEASE_DIR"

# The sanitizer build starts now, in the background at the lowest priority (nice 19): while the
# optimised build's tests, the Python stage and the docs' examples run it takes only the CPU they
# leave idle (one core while a long test, the extension module's one translation unit or a
# serial step runs alone), and both cores once they end. ninja itself, so that a failing stage
# stops it (ninja stops its compilers on SIGTERM). docs/testing.md, "CI duration".
jaia_configure "$JAIA_SANITIZE_DIR" "${JAIA_SANITIZE_ARGS[@]}"
sanitize_build_log="$JAIA_ROOT/build/sanitize-build.log"
nice -n 19 ninja -C "$JAIA_SANITIZE_DIR" -j "$JAIA_JOBS" >"$sanitize_build_log" 2>&1 &
sanitize_build=$!
trap 'kill "$sanitize_build" 2>/dev/null || true' EXIT

jaia_stage "Tests (optimised)"
wait_for "$late_packages" "$late_packages_log" "installing ${JAIA_LATE_PACKAGES[*]}"
ctest --test-dir "$JAIA_RELEASE_DIR" --output-on-failure --parallel "$JAIA_JOBS" --timeout 900

jaia_stage "Python package (build/python-venv: pip install into the optimised build, pytest)"
wait_for "$python_prepare" "$python_prepare_log" "preparing the Python environment"
JAIA_PYTHON_BUILD_DIR="$JAIA_RELEASE_DIR" \
  bash "$JAIA_ROOT/scripts/python_test.sh" "$JAIA_RELEASE_DIR/apps/jaia-aie"
jaia_stage "Docs examples (scripts/docs_examples.py: README.md, docs/*.md, data/README.md)"
"$JAIA_ROOT/build/python-venv/bin/python" "$JAIA_ROOT/scripts/docs_examples.py" \
  --jaia-aie "$JAIA_RELEASE_DIR/apps/jaia-aie" --python "$JAIA_ROOT/build/python-venv/bin/python"

jaia_stage "Sanitizer and fuzzing build ($JAIA_SANITIZE_DIR: the rest of it)"
wait_for "$sanitize_build" "$sanitize_build_log" "the sanitizer build"
trap - EXIT
tail -n 1 "$sanitize_build_log"
jaia_build "$JAIA_SANITIZE_DIR" # nothing left to do: says so
jaia_stage "Tests (AddressSanitizer + UndefinedBehaviorSanitizer)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$JAIA_SANITIZE_DIR" --output-on-failure --parallel "$JAIA_JOBS" --timeout 1800
# Fuzzing takes what is left of a budget of 13 minutes for the whole run (JAIA_TEST_BUDGET_S):
# 30 s per target where the machine leaves the time, down to 5 s on a slow one: two minutes
# inside CI's 15 for a CI machine slower than this one (docs/testing.md, "CI duration").
jaia_stage "Fuzzing (scripts/fuzz.sh: the regression inputs, then up to 30 s per target)"
JAIA_FUZZ_BUILD="$JAIA_SANITIZE_DIR" JAIA_FUZZ_WITHIN=$((test_budget_s - SECONDS)) \
  "$JAIA_ROOT/scripts/fuzz.sh" 30
jaia_stage ""
echo "All checks passed in $SECONDS s ($(jaia_cpu_seconds) s of CPU, user + system)."
