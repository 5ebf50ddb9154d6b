#!/usr/bin/env bash
# Runs replay (plain, --stdout, and --trace --every-sample), evaluate (plain, --json, --withhold,
# --compare-measurements) and tune on every shipped log and the golden replay's log, into OUT_DIR.
# A refactoring that must not change a number runs this with the binary built before and after
# the change into two directories and compares them: `diff -r BEFORE AFTER` must print nothing.
#   scripts/output_fingerprint.sh build/release/apps/jaia-aie /tmp/after
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 JAIA_AIE_BINARY OUT_DIR" >&2
  exit 2
fi
tool=$(realpath "$1")
out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
out=$(realpath "$out")
# summary.json records the log and output paths as given: the logs by their absolute paths (the
# same for both runs), the outputs relative to OUT_DIR.
cd "$out"

# Each command's stderr and exit status are kept beside its outputs: a log a command refuses
# (tank_step.csv is an identification log, not a vehicle log) is compared by its message.
run() {
  local dir=$1
  shift
  mkdir -p "$dir"
  local status=0
  "$tool" "$@" >"$dir/stdout" 2>"$dir/stderr" || status=$?
  echo "$status" >"$dir/exit_status"
}

logs=("$root"/data/*.csv "$root"/data/*.h5 "$root"/test/replay/data/golden_log.csv)
for log in "${logs[@]}"; do
  name=$(basename "$log" | tr . _)
  run "$name/replay" replay "$log" -q -o "$name/replay"
  run "$name/replay_trace" replay "$log" -q --trace --every-sample -o "$name/replay_trace"
  run "$name/replay_stdout" replay "$log" -q --stdout -o "$name/replay_stdout"
  run "$name/evaluate" evaluate "$log" -q
  run "$name/evaluate_json" evaluate "$log" -q --json
  run "$name/evaluate_compare" evaluate "$log" -q --compare-measurements --json
  run "$name/evaluate_withhold" evaluate "$log" -q --withhold
done
# tune: the logs long enough to tune (straight_run and yaw_ramp: their refusals).
for log in "$root"/data/{straight_run.csv,yaw_ramp.csv,bot_turns.h5,lake_turns.csv}; do
  name=$(basename "$log" | tr . _)
  run "$name/tune" tune "$log" -q --json -o "$name/tune/tuned.json"
  sed -i '/"wall_time_s"/d' "$name/tune/stdout"  # the one number that differs run to run
done
echo "$out: $(find "$out" -type f | wc -l) files"
