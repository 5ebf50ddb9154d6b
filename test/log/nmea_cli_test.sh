#!/bin/sh
# The NMEA 0183 reader through the built CLI (docs/formats.md, "NMEA 0183"): a simulated log
# written as GGA/RMC/HDT sentences (checksums computed here in awk, independently of the reader)
# replays from standard input exactly as from the file, `identify log` and `tune --channels nav`
# read it, bad lines are counted in summary.json and warned once, and a log with no usable fix
# exits 1 naming the file and line.
# usage: nmea_cli_test.sh JAIA_AIE WORK_DIR DATA_DIR
set -u
binary=$1
work=$2
data=$3
failures=0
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

# CSV (time_s, lat_deg, lon_deg, sog_mps, cog_deg, hdop, gps_mode, heading_deg, ...) -> NMEA:
# a fix row is GGA + RMC at 10:00:00 + time_s on 7 Dec 2024, a heading row an HDT after it.
to_nmea() {
  awk -F, '
    function xor(a, b,   r, bit) {
      r = 0
      for (bit = 1; a > 0 || b > 0; bit *= 2) {
        if ((a % 2) != (b % 2)) r += bit
        a = int(a / 2); b = int(b / 2)
      }
      return r
    }
    function emit(body,   i, sum) {
      sum = 0
      for (i = 1; i <= length(body); i++) sum = xor(sum, ord[substr(body, i, 1)])
      printf "$%s*%02X\r\n", body, sum
    }
    function coord(v, digits, pos, neg,   a, d) {
      a = v < 0 ? -v : v
      d = int(a)
      return sprintf("%0" digits "d%011.8f,%s", d, (a - d) * 60, v < 0 ? neg : pos)
    }
    function hms(t,   c) {
      c = int((36000 + t) * 100 + 0.5)
      return sprintf("%02d%02d%02d.%02d", int(c / 360000), int(c / 6000) % 60, int(c / 100) % 60, c % 100)
    }
    BEGIN { for (i = 32; i < 127; i++) ord[sprintf("%c", i)] = i }
    NR == 1 { next }
    $2 != "" {
      emit("GPGGA," hms($1) "," coord($2, 2, "N", "S") "," coord($3, 3, "E", "W") ",1,09," $6 ",3.4,M,-1.3,M,,")
      emit("GPRMC," hms($1) ",A," coord($2, 2, "N", "S") "," coord($3, 3, "E", "W") "," \
           sprintf("%.3f", $4 * 3600 / 1852) "," sprintf("%.2f", $5) ",071224,,,A")
    }
    $8 != "" { emit("HCHDT," sprintf("%.2f", $8) ",T") }
  '
}

expect 0 "$binary" simulate -c "$data/scenarios/bot_turns.json" -o "$work/bot_turns.csv"
to_nmea <"$work/bot_turns.csv" >"$work/bot_turns.nmea"

expect 0 "$binary" replay -q "$work/bot_turns.nmea" -o "$work/file"
expect 0 sh -c "\"$binary\" replay -q - -o \"$work/stdin\" <\"$work/bot_turns.nmea\""
cmp -s "$work/file/estimates.csv" "$work/stdin/estimates.csv" ||
  fail "replay: NMEA from standard input and from the file give different estimates.csv"
grep -q '"format": "nmea"' "$work/stdin/summary.json" || fail "summary.json: format not nmea"
grep -q '"file": "<stdin>"' "$work/stdin/summary.json" || fail "summary.json: file not <stdin>"
grep -q '"bad_checksum": 0' "$work/stdin/summary.json" || fail "summary.json: no bad_checksum count"

# NMEA carries no commands: identify reads the log and says what it lacks; tune fits the filter.
expect 1 "$binary" identify log --channel heading "$work/bot_turns.nmea"
grep -q "bot_turns.nmea:1: missing column 'rudder_pct'" "$work/stderr" ||
  fail "identify log: unexpected message: $(cat "$work/stderr")"
expect 0 "$binary" tune -q --channels nav "$work/bot_turns.nmea" -o "$work/tuned.json"

# A corrupted checksum and a line of garbage: skipped, counted, one warning naming the first.
sed -e '40s/\*../*00/' -e '41s/.*/not a sentence/' "$work/bot_turns.nmea" >"$work/bad.nmea"
expect 0 "$binary" replay "$work/bad.nmea" -o "$work/bad"
grep -q "warning: $work/bad.nmea: 2 bad NMEA line(s) skipped (1 checksum, 0 malformed, 1 not a sentence); the first: line 40: checksum \*00" "$work/stderr" ||
  fail "bad lines: unexpected warning: $(cat "$work/stderr")"
grep -q '"bad_checksum": 1' "$work/bad/summary.json" || fail "summary.json: bad_checksum not 1"

# Headings only: exit 1, "FILE:LINE: no usable fix ...", no output left.
grep HDT "$work/bot_turns.nmea" >"$work/headings.nmea"
lines=$(wc -l <"$work/headings.nmea" | tr -d ' ')
expect 1 "$binary" replay -q "$work/headings.nmea" -o "$work/none"
grep -q "^jaia-aie: error: $work/headings.nmea:$lines: no usable fix in the NMEA log" "$work/stderr" ||
  fail "no fix: unexpected message: $(cat "$work/stderr")"
[ -e "$work/none/estimates.csv" ] && fail "an output was left behind for a log without a fix"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "nmea_cli: all checks passed"
