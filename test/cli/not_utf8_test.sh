#!/bin/sh
# Text that is not UTF-8 (issue 28): a log name, an output directory and an ignored column
# header with Latin-1 / 0xFF bytes replay with exit 0 and a complete, valid summary.json whose
# strings carry U+FFFD for the bad bytes. Arguments: JAIA_AIE DATA_DIR WORK_DIR.
set -u
binary=$1
data=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
valid_json() {
  python3 -c 'import json, sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$1" ||
    fail "$1 is not valid UTF-8 JSON"
}

ff=$(printf '\377')
deg=$(printf '\260')
cp "$data/lake_turns.csv" "$work/lake_$ff.csv"
"$binary" replay -q "$work/lake_$ff.csv" -o "$work/out_a" 2>"$work/stderr" ||
  fail "a log name with 0xFF: $(cat "$work/stderr")"
[ -f "$work/out_a/summary.json" ] && valid_json "$work/out_a/summary.json"
grep -q 'lake_\\ufffd.csv\|lake_�.csv' "$work/out_a/summary.json" ||
  fail "summary.json does not name the log with U+FFFD"

"$binary" replay -q "$data/lake_turns.csv" -o "$work/out_$ff" 2>"$work/stderr" ||
  fail "an output directory with 0xFF: $(cat "$work/stderr")"
[ -f "$work/out_$ff/summary.json" ] && valid_json "$work/out_$ff/summary.json"

{
  head -n 1 "$data/lake_turns.csv" | sed "s/\$/,water_temp_${deg}C/"
  tail -n +2 "$data/lake_turns.csv" | sed 's/$/,12.5/'
} >"$work/latin1_header.csv"
"$binary" replay -q "$work/latin1_header.csv" -o "$work/out_b" 2>"$work/stderr" ||
  fail "a Latin-1 column header: $(cat "$work/stderr")"
[ -f "$work/out_b/summary.json" ] && valid_json "$work/out_b/summary.json"
# The ignored column changes nothing else.
cmp -s "$work/out_b/estimates.csv" "$work/out_a/estimates.csv" ||
  fail "an ignored column changed the estimates"

[ "$failures" -eq 0 ] || exit 1
echo "not UTF-8: all checks passed"
