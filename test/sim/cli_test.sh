#!/bin/sh
# CLI test of `jaia-aie simulate`: exit codes, no file left behind on failure, determinism,
# and the shipped samples in data/ regenerate byte for byte.
# usage: cli_test.sh JAIA_AIE_BINARY WORK_DIR DATA_DIR
set -u
binary=$1
work=$2
data=$3
failures=0
if [ ! -x "$binary" ]; then
  echo "FAIL: $binary is not an executable (build the jaia-aie target)"
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect STATUS COMMAND...: runs the command, checks its exit status.
expect() {
  wanted=$1
  shift
  "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  if [ "$status" -ne "$wanted" ]; then
    fail "'$*' exited $status, expected $wanted; stderr: $(cat "$work/stderr")"
  fi
}

# nothing_left NAME: neither the output nor a temporary file of it exists.
nothing_left() {
  if [ -e "$work/$1" ] || ls "$work" | grep -q "^$1\.tmp-"; then
    fail "a file was left behind for $1: $(ls "$work")"
  fi
}

# Success, determinism, seeds.
expect 0 "$binary" simulate --mission straight -o "$work/a.csv"
expect 0 "$binary" simulate --mission straight -o "$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" || fail "two runs with the same seed differ"
head -n 1 "$work/a.csv" | grep -q '^time_s,lat_deg,lon_deg,sog_mps,cog_deg,hdop,gps_mode,heading_deg,throttle_pct,rudder_pct,true_lat_deg,true_lon_deg,true_heading_deg,true_speed_mps,true_thrust_n,true_yaw_torque_nm$' ||
  fail "unexpected header: $(head -n 1 "$work/a.csv")"
expect 0 "$binary" simulate --mission straight --seed 2 -o "$work/c.csv"
cmp -s "$work/a.csv" "$work/c.csv" && fail "different seeds gave the same log"
expect 0 "$binary" simulate --mission straight --duration 3 --time-us -o "$work/us.csv"
head -n 1 "$work/us.csv" | grep -q '^time_us,' || fail "--time-us did not write time_us"
ls "$work" | grep -q '\.tmp-' && fail "temporary files left after success: $(ls "$work")"

# Bad command-line values: exit 1, nothing written.
expect 1 "$binary" simulate --seed -1 -o "$work/bad_seed.csv"
nothing_left bad_seed.csv
expect 1 "$binary" simulate --seed 12x -o "$work/bad_seed.csv"
nothing_left bad_seed.csv
expect 1 "$binary" simulate --duration 0 -o "$work/bad_duration.csv"
nothing_left bad_duration.csv
expect 1 "$binary" simulate --duration abc -o "$work/bad_duration.csv"
nothing_left bad_duration.csv
expect 1 "$binary" simulate --mission loop -o "$work/bad_mission.csv"
grep -q "unknown mission 'loop'" "$work/stderr" || fail "no message for an unknown mission"
nothing_left bad_mission.csv

# Bad scenarios: exit 1 with the key path or location, nothing written.
printf '{"gps": {"rate_hz": -1}}' >"$work/bad_value.json"
expect 1 "$binary" simulate -c "$work/bad_value.json" -o "$work/bad_value.csv"
grep -q "bad_value.json: key 'gps.rate_hz': expected a number from 0.01 to 1000, got -1" "$work/stderr" ||
  fail "bad value message: $(cat "$work/stderr")"
nothing_left bad_value.csv
printf '{"gps": {"rate_hz": 5}, "colour": 1}' >"$work/unknown.json"
expect 1 "$binary" simulate -c "$work/unknown.json" -o "$work/unknown.csv"
grep -q "unknown.json: key 'colour': unknown key" "$work/stderr" || fail "unknown key message"
nothing_left unknown.csv
printf '{\n  "seed": 3,\n  "gps": {,}\n}\n' >"$work/syntax.json"
expect 1 "$binary" simulate -c "$work/syntax.json" -o "$work/syntax.csv"
grep -q "syntax.json:3:[0-9]*: invalid JSON: syntax error" "$work/stderr" ||
  fail "syntax error message: $(cat "$work/stderr")"
nothing_left syntax.csv
expect 1 "$binary" simulate -c "$work/missing.json" -o "$work/missing.csv"
nothing_left missing.csv

# Unwritable output: exit 1. Usage errors (no -o): exit 2.
expect 1 "$binary" simulate --mission straight -o "$work/no/such/dir/out.csv"
expect 2 "$binary" simulate --mission straight

# The scenario file's seed is overridden by --seed.
printf '{"mission": "straight", "seed": 2}' >"$work/seed2.json"
expect 0 "$binary" simulate -c "$work/seed2.json" -o "$work/seed2.csv"
cmp -s "$work/seed2.csv" "$work/c.csv" || fail "the scenario's seed was not used"
expect 0 "$binary" simulate -c "$work/seed2.json" --seed 1 -o "$work/seed1.csv"
cmp -s "$work/seed1.csv" "$work/a.csv" || fail "--seed did not override the scenario"

# The shipped samples: the commands of data/README.md.
if [ -d "$data/scenarios" ]; then
  for name in lake_turns straight_run tank_step yaw_ramp; do
    expect 0 "$binary" simulate -c "$data/scenarios/$name.json" -o "$work/$name.csv"
    cmp -s "$work/$name.csv" "$data/$name.csv" ||
      fail "data/$name.csv is not what data/scenarios/$name.json generates"
  done
fi

# The real-boat scenario (no shipped CSV): it runs, and its log has the fix-quality columns.
if [ -f "$data/scenarios/real_boat.json" ]; then
  expect 0 "$binary" simulate -c "$data/scenarios/real_boat.json" -o "$work/real_boat.csv"
  head -n 1 "$work/real_boat.csv" | grep -q ',gps_mode,gps_quality,fix_sd_m,heading_deg,' ||
    fail "real_boat.csv header: $(head -n 1 "$work/real_boat.csv")"
fi
# The legs mission needs its legs.
expect 1 "$binary" simulate --mission legs -o "$work/no_legs.csv"
grep -q "mission 'legs' needs mission_settings.legs" "$work/stderr" ||
  fail "no message for legs without legs: $(cat "$work/stderr")"
nothing_left no_legs.csv

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all simulate CLI checks passed"
