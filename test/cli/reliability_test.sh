#!/bin/sh
# Regressions of issue 11 (reliability) through the built command, one class per CASE:
#   reliability_test.sh JAIA_AIE WORK_DIR DATA_DIR CASE
# Each case failed before its fix (a crash, a hang, exit 0 on lost output, a replaced pipe...).
# Hangs are caught by `timeout`; runaway memory by `ulimit -v`.
set -u
jaia=$1
work=$2/$4
data=$3
case_name=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

fail() {
  echo "FAIL [$case_name]: $*" >&2
  exit 1
}

# A sanitizer build reserves terabytes of address space: no memory limit for it (its
# instrumentation calls __asan_* / __tsan_*, whether the runtime is linked statically or not).
memory_limit_kb=2000000
sanitized=false
if grep -qa '__asan_\|__tsan_' "$jaia"; then memory_limit_kb=unlimited sanitized=true; fi

# run EXPECTED_CODE command...: runs with a time and memory limit, stderr in ./stderr.
run() {
  expected=$1
  shift
  (ulimit -v "$memory_limit_kb" 2>/dev/null; timeout 60 "$@") >stdout 2>stderr
  code=$?
  [ "$code" -eq "$expected" ] || fail "expected exit $expected, got $code: $* ($(head -c 400 stderr))"
}

expect_stderr() {
  grep -q -- "$1" stderr || fail "stderr lacks '$1': $(head -c 400 stderr)"
}

# A copy of data/lake_turns.csv with the time of data row N replaced by T.
with_time() {
  awk -v n="$1" -v t="$2" 'BEGIN { FS = OFS = "," } NR == n + 1 { $1 = t } { print }' \
    "$data/lake_turns.csv"
}

case "$case_name" in
  deep_json)
    # 100,000 nested arrays overflowed the stack; now a located error.
    awk 'BEGIN { printf "{\"step_s\": "; for (i = 0; i < 100000; i++) printf "["
                 for (i = 0; i < 100000; i++) printf "]"; print "}" }' >deep.json
    run 1 "$jaia" model -c deep.json
    expect_stderr "deep.json:1:75: JSON nested deeper than 64 levels"
    awk 'BEGIN { printf "{\"vehicle\": "; for (i = 0; i < 100000; i++) printf "{\"a\":"
                 print "1" }' >deep_scenario.json
    run 1 "$jaia" simulate -c deep_scenario.json -o sim.csv
    expect_stderr "deep_scenario.json:1:"
    ;;
  json_overflow)
    # 1e999 was an internal error (exit 3) without a position.
    printf '{\n  "step_s": 1e999\n}\n' >big.json
    run 1 "$jaia" model -c big.json
    expect_stderr "big.json:2:13: number 1e999 is too large"
    printf '{"gps": {"rate_hz": -1e400}}' >big_scenario.json
    run 1 "$jaia" simulate -c big_scenario.json -o sim.csv
    expect_stderr "big_scenario.json:1:21: number -1e400 is too large"
    ;;
  time_jump)
    # One corrupt time mid-log ran until killed, filling /tmp; the next row is the error.
    with_time 3000 1e12 >jump.csv
    run 1 "$jaia" replay jump.csv -o out -q
    expect_stderr "jump.csv:3002:1: time goes backwards: "
    run 1 "$jaia" evaluate jump.csv -q
    expect_stderr "jump.csv:3002:1: time goes backwards"
    run 1 "$jaia" identify log jump.csv --channel surge
    expect_stderr "jump.csv:3002:1: time goes backwards"
    ;;
  long_span)
    # A log paused for 10^6 s: the gap costs nothing, is counted and warned about.
    awk 'BEGIN { FS = OFS = "," } NR > 5001 { $1 = sprintf("%.6f", $1 + 1000000) } { print }' \
      "$data/lake_turns.csv" >span.csv
    run 0 "$jaia" replay span.csv -o out
    expect_stderr "1 gap(s) longer than max_gap_s = 2 s between rows"
    grep -q '"gaps": 1,' out/summary.json || fail "summary.json does not count the gap"
    run 0 "$jaia" evaluate span.csv -q
    ;;
  temporary_dir)
    # Scratch files go to $TMPDIR (they went to /tmp whatever it said).
    TMPDIR=$work/missing run 1 "$jaia" replay "$data/straight_run.csv" -o out -q
    expect_stderr "cannot create a temporary file for the track in $work/missing"
    ;;
  step_bounds)
    # step_s = 1e-9 grew memory without bound; integration_step_s = 1e-12 ran for ever.
    for step in 1e-9 5e-324 1e9; do
      printf '{"step_s": %s}' "$step" >step.json
      run 1 "$jaia" replay "$data/straight_run.csv" -c step.json -o out -q
      expect_stderr "step.json: key 'step_s': expected a number from 0.001 to 60 (seconds)"
    done
    printf '{"integration_step_s": 1e-12}' >sim_step.json
    run 1 "$jaia" simulate -c sim_step.json -o sim.csv
    expect_stderr "key 'integration_step_s': expected a number from 1e-4 to 0.05"
    printf '{"gps": {"rate_hz": 1e-9}}' >rate.json
    run 1 "$jaia" simulate -c rate.json -o sim.csv
    expect_stderr "key 'gps.rate_hz': expected a number from 0.01 to 1000"
    ;;
  sim_divergence)
    # These wrote empty truth cells or inf positions with exit 0.
    for scenario in '{"vehicle": {"surge_mass_kg": 1e-300}}' \
      '{"environment": {"disturbance_surge_std_n": 1e200}}' \
      '{"gps": {"quantization_deg": 5e-324}}'; do
      printf '%s' "$scenario" >scenario.json
      run 1 "$jaia" simulate -c scenario.json -o sim.csv
      expect_stderr "scenario.json: key '"
      [ ! -e sim.csv ] || fail "a log was written for $scenario"
    done
    # Within every range but unstable: the divergence check stops it.
    printf '%s' '{"vehicle": {"yaw_inertia_kg_m2": 0.001, "yaw_linear_drag_n_m_s": 0,
      "yaw_quadratic_drag_n_m_s2": 0}, "actuators": {"rudder_torque_n_m_per_speed2": 1000}}' \
      >unstable.json
    run 1 "$jaia" simulate -c unstable.json -o sim.csv
    expect_stderr "the vehicle's state diverged at t = "
    [ ! -e sim.csv ] || fail "a log was written for a diverging run"
    ;;
  log_ranges)
    # Implausible log values were accepted: now FILE:LINE:COL errors (heading: a counted warning).
    printf 'time_s,lat_deg,lon_deg,heading_deg,sog_mps,throttle_pct\n0,35,-82,10,1,40\n1,35,-82,10,1e308,40\n' >sog.csv
    printf '{"surge": {"measurement": "sog"}}' >sog.json
    run 1 "$jaia" replay sog.csv -c sog.json -o out -q
    expect_stderr "sog.csv:3:13: column 'sog_mps': 1e+308 is outside the plausible range 0..100 m/s"
    printf 'time_s,lat_deg,lon_deg,heading_deg,throttle_pct\n0,35,-82,10,40\n1,35,-82,10,1e308\n' >throttle.csv
    run 1 "$jaia" replay throttle.csv -o out -q
    expect_stderr "throttle.csv:3:13: column 'throttle_pct': 1e+308 is outside the plausible range -100..100 %"
    printf 'time_s,lat_deg,lon_deg,heading_deg\n0,35,-82,10\n1e300,35,-82,10\n' >time.csv
    run 1 "$jaia" replay time.csv -o out -q
    expect_stderr "time.csv:3:1: column 'time_s': 1e+300 is outside the plausible range"
    printf 'time_s,lat_deg,lon_deg,heading_deg\n0,35,-82,10\n1,35,-82,1e15\n2,35,-82,10\n' >heading.csv
    run 0 "$jaia" replay heading.csv -o out
    expect_stderr "heading.csv:3:10: 1 value(s) of heading_deg outside -360..720 deg"
    grep -q 'value(s) of heading_deg outside' out/summary.json || fail "summary.json lacks the warning"
    { printf 'time_s,lat_deg,lon_deg,heading_deg\n0,35,-82,10\n1,35,-82,'
      awk 'BEGIN { for (i = 0; i < 1100000; i++) printf "1"; print "" }'; } >long.csv
    run 1 "$jaia" replay long.csv -o out -q
    expect_stderr "long.csv:3: line of 1100009 bytes: longer than the 1048576 a log line may have"
    ;;
  runaway_model)
    # A model that cannot be right (identify's rank-deficient b): warned about and counted. The
    # AIE's divergence monitor now restarts the estimator (input_reset) before |u| runs away.
    printf '{"surge": {"model": {"a": 0.66, "b": -25381375978.65}}}' >model.json
    run 0 "$jaia" replay "$data/lake_turns.csv" -c model.json -o out
    expect_stderr "jaia-aie: warning: aie surge: input_reset on [0-9]* of 1099 steps"
    grep -q '"input_reset": [1-9]' out/summary.json || fail "summary.json does not count it"
    ;;
  lost_stdout)
    # Output that could not be written exited 0.
    [ -w /dev/full ] || exit 77
    run 1 sh -c "'$jaia' model >/dev/full"
    expect_stderr "standard output: write failed"
    run 1 sh -c "'$jaia' evaluate '$data/straight_run.csv' --json -q >/dev/full"
    expect_stderr "standard output: write failed"
    run 1 sh -c "'$jaia' replay '$data/straight_run.csv' --stdout -o out -q >/dev/full"
    expect_stderr "standard output: write failed"
    ;;
  not_regular)
    # -o on a named pipe or a symbolic link replaced it with a regular file.
    mkfifo pipe.csv || exit 77
    ln -s target.csv link.csv
    run 1 "$jaia" simulate --duration 5 -o pipe.csv
    expect_stderr "pipe.csv: refusing to replace a named pipe"
    [ -p pipe.csv ] || fail "the named pipe was replaced"
    run 1 "$jaia" simulate --duration 5 -o link.csv
    expect_stderr "link.csv: refusing to replace a symbolic link"
    [ -L link.csv ] && [ ! -e target.csv ] || fail "the symbolic link was replaced or followed"
    mkdir out
    ln -s ../target.csv out/estimates.csv
    run 1 "$jaia" replay "$data/straight_run.csv" -o out -q
    expect_stderr "estimates.csv: refusing to replace a symbolic link"
    [ -L out/estimates.csv ] && [ ! -e out/summary.json ] || fail "replay replaced the link"
    ;;
  signal_cleanup)
    # SIGTERM or SIGINT while the outputs are being written left *.tmp-PID files behind. The
    # replay reads a pipe that stays open, so it is caught mid-run; `env --default-signal`
    # undoes the SIGINT that sh ignores in background jobs.
    env --default-signal=INT true 2>/dev/null || exit 77
    mkfifo in.csv || exit 77
    for signal_name in INT TERM; do
      rm -rf out
      env --default-signal=INT "$jaia" replay - -o out -q <in.csv 2>stderr &
      pid=$!
      exec 3>in.csv
      head -n 100 "$data/lake_turns.csv" >&3
      i=0
      while [ -z "$(ls out 2>/dev/null | grep 'tmp-')" ] && [ $i -lt 100 ]; do
        sleep 0.1
        i=$((i + 1))
      done
      [ -n "$(ls out | grep 'tmp-')" ] || fail "no temporary file appeared"
      kill -"$signal_name" "$pid"
      wait "$pid"
      code=$?
      exec 3>&-
      expected=143
      [ "$signal_name" = INT ] && expected=130
      [ "$code" -eq "$expected" ] || fail "expected death by SIG$signal_name ($expected), got $code"
      [ -z "$(ls out)" ] || fail "SIG$signal_name left behind: $(ls out)"
    done
    # SIGKILL reaches no handler, so its temporary files stay; the next run into the same
    # directory sweeps them (their process is gone) and leaves only complete outputs.
    rm -rf out
    "$jaia" replay - -o out -q <in.csv 2>stderr &
    pid=$!
    exec 3>in.csv
    head -n 100 "$data/lake_turns.csv" >&3
    i=0
    while [ -z "$(ls out 2>/dev/null | grep 'tmp-')" ] && [ $i -lt 100 ]; do
      sleep 0.1
      i=$((i + 1))
    done
    kill -KILL "$pid"
    wait "$pid"
    exec 3>&-
    [ -n "$(ls out | grep 'tmp-')" ] || fail "SIGKILL left no temporary file (nothing to sweep)"
    run 0 "$jaia" replay "$data/straight_run.csv" -o out -q
    [ -z "$(ls out | grep 'tmp-')" ] || fail "the next run did not sweep: $(ls out)"
    ;;
  file_set)
    # summary.json, written last, names each sibling with its size and checksum.
    run 0 "$jaia" replay "$data/straight_run.csv" -o out -q
    for name in estimates.csv track.geojson; do
      bytes=$(wc -c <out/$name | tr -d ' ')
      tr -d ' \n' <out/summary.json | grep -q "{\"bytes\":$bytes,\"name\":\"$name\",\"xxh3_64\":\"[0-9a-f]\{16\}\"}" ||
        fail "summary.json does not record $name with $bytes bytes"
      # The checksum is the one xxHash's own command prints (package xxhash; scripts/common.sh).
      if command -v xxhsum >/dev/null; then
        sum=$(xxhsum -H3 out/$name | sed 's/.* = //')
        tr -d ' \n' <out/summary.json | grep -q "\"name\":\"$name\",\"xxh3_64\":\"$sum\"" ||
          fail "summary.json's checksum of $name is not xxhsum -H3's ($sum)"
      fi
    done
    # --stdout over that directory: the old estimates.csv is not of the new set.
    run 0 "$jaia" replay "$data/straight_run.csv" -o out -q --stdout
    [ ! -e out/estimates.csv ] || fail "a stale estimates.csv was left beside the new summary"
    tr -d ' \n' <out/summary.json | grep -q '"files":\[{"bytes":[0-9]*,"name":"track.geojson","xxh3_64":"[0-9a-f]*"}\]' ||
      fail "summary.json lists a file it did not write"
    ;;
  out_of_memory)
    # std::bad_alloc was an internal error (exit 3); memory is the environment: exit 1, said so.
    [ "$memory_limit_kb" = unlimited ] && exit 77
    # tune holds the log's grid in memory: 600 s at step_s = 0.001 are 600,000 steps, several
    # hundred MB, and the command starts in under 100 MB of address space. (A huge JSON document
    # is no honest case: nlohmann's destructor allocates, so unwinding may terminate.)
    printf '{"step_s": 0.001}' >fine.json
    memory_limit_kb=250000
    run 1 "$jaia" tune "$data/lake_turns.csv" -c fine.json -o tuned.json -q
    expect_stderr "jaia-aie: error: out of memory while running 'tune'"
    [ ! -e tuned.json ] || fail "a configuration was written"
    ;;
  disk_full)
    # A full file system (issue 28): the message names the output or scratch directory and says
    # it is full. A 64 kB tmpfs mounted in a user namespace (unshare) gives a real ENOSPC; a file
    # size limit (ulimit -f, SIGXFSZ ignored) gives EFBIG, said as such.
    unshare -r -m true 2>/dev/null || exit 77
    mkdir -p small
    run 1 unshare -r -m sh -c "mount -t tmpfs -o size=64k tmpfs '$work/small' &&
      exec '$jaia' replay '$data/lake_turns.csv' -o '$work/small/out' -q"
    expect_stderr "small/out/estimates.csv: write failed: the file system of $work/small/out is full (No space left on device)"
    # Scratch files ($TMPDIR) full while the outputs have room.
    run 1 unshare -r -m sh -c "mount -t tmpfs -o size=16k tmpfs '$work/small' &&
      TMPDIR='$work/small' exec '$jaia' replay '$data/lake_turns.csv' -o '$work/out' -q"
    expect_stderr "jaia-aie: error: cannot write "  # a spilled array or a track spool
    expect_stderr " in $work/small: the file system of $work/small is full (No space left on device); set TMPDIR to a directory with room"
    run 1 sh -c "trap '' XFSZ; ulimit -f 64; exec '$jaia' replay '$data/lake_turns.csv' -o limited -q"
    expect_stderr "the process's file size limit (ulimit -f) was reached in .* (File too large)"
    ;;
  tune_output)
    # tune -o was checked only after the minutes of tuning (issue 28): a path that cannot be
    # written is refused first, named with the reason; nothing is tuned (nothing of a tuning
    # printed, at once).
    mkdir -p a_directory && : >a_file
    for output in missing/tuned.json a_directory a_file/tuned.json; do
      start=$(date +%s)
      run 1 "$jaia" tune "$data/lake_turns.csv" -o "$output"
      [ $(($(date +%s) - start)) -le 5 ] || fail "tune -o $output was refused only after tuning"
      expect_stderr "jaia-aie: error: $output: "
      # What tune prints once it has tuned (its progress goes to a terminal only).
      ! grep -q "heading offset" stderr || fail "tune -o $output tuned before refusing"
    done
    run 1 "$jaia" tune "$data/lake_turns.csv" -o missing/tuned.json
    expect_stderr "missing/tuned.json: cannot open for writing: the directory missing does not exist"
    run 1 "$jaia" tune "$data/lake_turns.csv" -o a_directory
    expect_stderr "a_directory: refusing to replace a directory"
    run 1 "$jaia" tune "$data/lake_turns.csv" -o a_file/tuned.json
    expect_stderr "a_file/tuned.json: cannot open for writing: Not a directory (in a_file)"
    [ -z "$(ls a_directory)" ] || fail "a temporary file was left in a_directory"
    # A path that can be written: tuned, said on stderr, and no carriage-return progress lines
    # in a log that is not a terminal (they overwrite each other only on a terminal). The
    # progress starts after a second; this tune takes ~2 s optimised. Not under the sanitizers,
    # where it takes 25 s and checks no memory the refusals above do not.
    if ! $sanitized; then
      run 0 "$jaia" tune "$data/lake_turns.csv" -o tuned.json
      expect_stderr "heading offset"
      ! grep -q "$(printf '\r')" stderr || fail "tune wrote progress lines to a non-terminal"
    fi
    ;;
  *)
    fail "unknown case"
    ;;
esac
exit 0
