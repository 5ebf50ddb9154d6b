#!/bin/sh
# Configuration chains through the built command (issue 27). Arguments: JAIA_AIE WORK_DIR.
set -u
binary=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# The effective configuration round-trips through -c, byte for byte.
"$binary" model --effective-config >"$work/effective.json" || fail "model --effective-config"
"$binary" model --effective-config -c "$work/effective.json" >"$work/again.json" 2>"$work/stderr" ||
  fail "-c effective.json was refused: $(cat "$work/stderr")"
cmp -s "$work/effective.json" "$work/again.json" || fail "the effective configuration changed"
[ -s "$work/stderr" ] && fail "one file gave warnings: $(cat "$work/stderr")"

# An identified model followed by a complete configuration: the override is named.
printf '{"surge": {"model": {"a": 0.5, "b": 1.2}}}\n' >"$work/surge_model.json"
"$binary" model -c "$work/surge_model.json" -c "$work/effective.json" >/dev/null 2>"$work/stderr" ||
  fail "two files were refused"
grep -q "^jaia-aie: warning: $work/effective.json: key 'surge.model.a' = 0.66397 overrides 0.5 from $work/surge_model.json" \
  "$work/stderr" || fail "no warning for surge.model.a: $(cat "$work/stderr")"
grep -q "key 'surge.model.b' = 1.0 overrides 1.2" "$work/stderr" ||
  fail "no warning for surge.model.b: $(cat "$work/stderr")"

# The same value set twice, or another key, is no warning.
printf '{"surge": {"model": {"a": 0.5}}, "step_s": 0.546}\n' >"$work/same.json"
"$binary" model -c "$work/surge_model.json" -c "$work/same.json" >/dev/null 2>"$work/stderr" ||
  fail "same values were refused"
[ -s "$work/stderr" ] && fail "same values gave warnings: $(cat "$work/stderr")"

[ "$failures" -eq 0 ] || exit 1
echo "config chain: all checks passed"
