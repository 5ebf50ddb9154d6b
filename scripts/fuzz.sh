#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds the libFuzzer targets (clang, ASan + UBSan), runs every
# regression input of test/fuzz/corpus/<target>/ through its target, then fuzzes each target for
# SECONDS (default 60), as many targets at a time as there are cores (JAIA_JOBS). Fails on any
# finding (crash, sanitizer report, uncaught exception, > 1 s for one input, > 512 MB); each
# finding's input is copied into test/fuzz/corpus/<target>/ to become a regression input.
# docs/testing.md, "Fuzzing".
#   JAIA_FUZZ_TARGETS="config scenario"  only these targets (log_reader nmea config scenario
#                                        csv_table ulog dataflash hdf5)
#   JAIA_FUZZ_KEEP_GOING=1               fork mode: record every finding and go on (long runs)
#   JAIA_FUZZ_BUILD=DIR                  an existing clang build configured with
#                                        -DJAIA_AIE_FUZZ=ON (scripts/test.sh passes its sanitizer
#                                        build); default build/fuzz, configured here
#   JAIA_FUZZ_WORK=DIR                   the growing corpora and logs (default build/fuzz/work)
#   JAIA_FUZZ_WITHIN=S                   end within about S s of wall time: each target fuzzes
#                                        for less than SECONDS if need be, never under 5 s
#                                        (scripts/test.sh: what its time budget leaves)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
  echo "jaia-aie fuzz: SECONDS is '$seconds': expected a whole number of seconds" >&2
  exit 2
fi
if [ -n "${JAIA_FUZZ_WITHIN:-}" ] && ! [[ "$JAIA_FUZZ_WITHIN" =~ ^-?[0-9]+$ ]]; then
  echo "jaia-aie fuzz: JAIA_FUZZ_WITHIN=$JAIA_FUZZ_WITHIN: expected a whole number of seconds" >&2
  exit 2
fi
jaia_install_packages
fuzz_dir="${JAIA_FUZZ_BUILD:-$JAIA_ROOT/build/fuzz}"
work="${JAIA_FUZZ_WORK:-$JAIA_ROOT/build/fuzz/work}"
read -r -a targets <<<"${JAIA_FUZZ_TARGETS:-log_reader nmea config scenario csv_table ulog dataflash hdf5}"

if [ -z "${JAIA_FUZZ_BUILD:-}" ]; then
  CC=clang CXX=clang++ jaia_configure "$fuzz_dir" -DCMAKE_BUILD_TYPE=Debug \
    "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DJAIA_AIE_FUZZ=ON -DJAIA_AIE_BUILD_TESTS=OFF \
    -DJAIA_AIE_BUILD_BENCHMARKS=OFF
elif ! grep -q "^JAIA_AIE_FUZZ:BOOL=ON" "$fuzz_dir/CMakeCache.txt" 2>/dev/null; then
  echo "jaia-aie fuzz: JAIA_FUZZ_BUILD=$fuzz_dir is not a build configured with -DJAIA_AIE_FUZZ=ON" >&2
  exit 1
fi
jaia_build "$fuzz_dir" --target jaia_aie_fuzzers

# seed_sources TARGET: the repository's inputs of that kind (read, never written).
seed_sources() {
  local root="$JAIA_ROOT"
  case "$1" in
  log_reader) ls "$root"/data/*.csv "$root"/test/log/data/*.csv "$root"/test/replay/data/*log*.csv \
    "$root"/test/replay/data/bad_truth.csv ;;
  nmea) ;; # its seeds only (test/fuzz/seeds/nmea): the repository holds no other NMEA log
  config) ls "$root"/test/replay/data/*.json ;;
  scenario) ls "$root"/data/scenarios/*.json ;;
  csv_table) ls "$root"/data/tank_step.csv "$root"/data/yaw_ramp.csv "$root"/test/identify/data/*.csv ;;
  ulog) ;;  # test/log/data's ULog fixtures exceed -max_len: the seeds are 2 s copies of them
  # Binary logs written by the tests' own writer (none committed).
  dataflash) python3 "$root/python/tests/dataflash_writer.py" "$work/dataflash/generated" ;;
  hdf5) hdf5_seeds "$work/hdf5/generated" ;;
  esac
  ls -d "$root/test/fuzz/seeds/$1"/* "$root/test/fuzz/corpus/$1"/* 2>/dev/null || true
}

# hdf5_seeds DIR: the first rows of two shipped simulated logs in goby_log_tool's HDF5 layout,
# written by the fixture generator (apps/h5_fixture.cpp; ~33 kB each, none committed); prints
# their paths.
hdf5_seeds() {
  local dir="$1" log
  mkdir -p "$dir"
  for log in lake_turns straight_run; do
    head -n 40 "$JAIA_ROOT/data/$log.csv" >"$dir/$log.csv"
    "$fuzz_dir/apps/jaia-aie-h5-fixture" "$dir/$log.csv" "$dir/$log.h5" >/dev/null
    echo "$dir/$log.h5"
  done
}

dictionary() {
  case "$1" in log_reader) echo log.dict ;; *) echo "$1.dict" ;; esac
}

# libFuzzer's limits: one input > 1 s is a hang, > 512 MB resident an out-of-memory.
limits=(-timeout=1 -rss_limit_mb=512 -max_len=16384)

# target_limits TARGET: the limits, with room for an HDF5 file (the smallest goby-layout log with
# every table is ~33 kB: object headers, B-trees and heaps for each of its ~30 datasets).
target_limits() {
  if [ "$1" = hdf5 ]; then echo "${limits[@]/-max_len=16384/-max_len=65536}"; else echo "${limits[@]}"; fi
}

# target_env TARGET: the sanitizer options of the target. libhdf5 (not instrumented) allocates
# sizes a damaged file declares and handles a failed allocation as a read error, as it does under
# glibc, whose malloc returns NULL for a size it cannot map: ASan is told to return NULL too
# instead of aborting. An allocation that succeeds is still bounded by -rss_limit_mb (libFuzzer's
# malloc limit). Leaks of memory libhdf5 allocates are its own (test/fuzz/hdf5.supp).
target_env() {
  if [ "$1" = hdf5 ]; then
    echo "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1" \
      "LSAN_OPTIONS=${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$JAIA_ROOT/test/fuzz/hdf5.supp"
  else
    echo "ASAN_OPTIONS=${ASAN_OPTIONS:-}"
  fi
}

# fuzz_target TARGET: the regression inputs, then SECONDS of fuzzing. Writes
# $work/TARGET/report (one line) and, for each failure, a line to $work/TARGET/failed.
fuzz_target() {
  local target="$1" binary regressions inputs mode log status findings known finding coverage runs
  local -a own_limits sanitizer
  binary="$fuzz_dir/test/fuzz/fuzz_$target"
  read -r -a own_limits <<<"$(target_limits "$target")"
  read -r -a sanitizer <<<"$(target_env "$target")"
  regressions="$JAIA_ROOT/test/fuzz/corpus/$target"
  mkdir -p "$work/$target"
  rm -f "$work/$target/failed" "$work/$target/report"
  mapfile -t inputs < <(find "$regressions" -type f 2>/dev/null | sort)
  if [ ${#inputs[@]} -gt 0 ] && ! env "${sanitizer[@]}" "$binary" "${own_limits[@]}" "${inputs[@]}" >"$work/$target/regressions.log" 2>&1; then
    grep -E "Running:|ERROR|SUMMARY|what\(\)" "$work/$target/regressions.log" | tail -n 8 || true
    echo "$target (a regression input)" >>"$work/$target/failed"
  fi

  # Seeds: the first lines of each source file (the large logs would slow every execution);
  # binary seeds (ULog) whole.
  rm -rf "$work/$target/seeds" "$work/$target/artifacts"
  mkdir -p "$work/$target/seeds" "$work/$target/corpus" "$work/$target/artifacts"
  while read -r source; do
    if [ "$target" = ulog ] || [ "$target" = dataflash ] || [ "$target" = hdf5 ]; then  # binary: whole
      cp "$source" "$work/$target/seeds/"
    else
      head -n 48 "$source" >"$work/$target/seeds/$(basename "$source")"
    fi
  done < <(seed_sources "$target")
  mode=()
  [ "${JAIA_FUZZ_KEEP_GOING:-0}" = 1 ] && mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  log="$work/$target/fuzz.log"
  status=0
  env "${sanitizer[@]}" "$binary" "${own_limits[@]}" "${mode[@]}" -max_total_time="$seconds" -print_final_stats=1 \
    -dict="$JAIA_ROOT/test/fuzz/$(dictionary "$target")" -artifact_prefix="$work/$target/artifacts/" \
    "$work/$target/corpus" "$work/$target/seeds" >"$log" 2>&1 || status=$?
  findings=("$work/$target/artifacts"/*)
  if [ "$status" -ne 0 ] || [ -e "${findings[0]}" ]; then
    grep -E "ERROR|SUMMARY|terminate|what\(\)|==[0-9]+==" "$log" | head -n 20 || tail -n 30 "$log"
    mkdir -p "$regressions"
    # libFuzzer names a finding after its SHA-1: a known regression input is not copied again.
    known=$(find "$regressions" -type f -exec sha1sum {} + | cut -d' ' -f1)
    for finding in "${findings[@]}"; do
      [ -e "$finding" ] || continue
      grep -q "${finding##*-}" <<<"$known" && echo "    finding: a known regression input" && continue
      cp "$finding" "$regressions/" && echo "    finding: test/fuzz/corpus/$target/$(basename "$finding")"
    done
    echo "$target (fuzzing: exit $status, log $log)" >>"$work/$target/failed"
  fi
  # The last status line: "#RUNS ... cov: N ft: M" (fork mode prints no stat:: lines).
  coverage=$(grep -Eo "cov: [0-9]+ ft: [0-9]+" "$log" | tail -n 1 || true)
  runs=$(grep -Eo "^#[0-9]+" "$log" | tail -n 1 || true)
  echo "fuzz_$target: ${seconds} s, ${runs:-#?} runs, corpus $(find "$work/$target/corpus" -type f | wc -l) inputs, ${coverage:-no coverage line}" >"$work/$target/report"
}

# Within JAIA_FUZZ_WITHIN: the targets run in rounds of JAIA_JOBS, each round its fuzzing time
# plus ~1.5 s for the regression inputs, the seeds and the start. 5 s is the floor: on one
# machine the edges covered at 5 s were 86-100 % of those at 30 s, within 6 % of those at 10 s
# (docs/testing.md, "CI duration").
if [ -n "${JAIA_FUZZ_WITHIN:-}" ]; then
  rounds=$(((${#targets[@]} + JAIA_JOBS - 1) / JAIA_JOBS))
  fit=$((JAIA_FUZZ_WITHIN / rounds - 2))
  floor=$((seconds < 5 ? seconds : 5))
  [ "$fit" -lt "$seconds" ] && seconds=$((fit > floor ? fit : floor))
fi

# Several targets at a time (each libFuzzer process is single-threaded); their output goes to
# their logs, so nothing interleaves.
echo "==> Fuzzing ${targets[*]}: the regression inputs, then $seconds s each, $JAIA_JOBS at a time"
running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$JAIA_JOBS" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_target "$target" &
  running=$((running + 1))
done
wait
failed=()
for target in "${targets[@]}"; do
  cat "$work/$target/report" 2>/dev/null || echo "fuzz_$target: no report"
  [ -s "$work/$target/failed" ] && mapfile -t -O ${#failed[@]} failed <"$work/$target/failed"
  [ -e "$work/$target/report" ] || failed+=("$target (no report)")
done
if [ ${#failed[@]} -gt 0 ]; then
  printf 'jaia-aie fuzz: FINDINGS in %s\n' "${failed[@]}" >&2
  exit 1
fi
echo "No finding."
