#!/bin/sh
# Every subcommand that reads a log says in its --help which formats its LOG may be: the formats
# the reader recognises (docs/formats.md, "Recognition by content"). Argument: JAIA_AIE.
set -u
binary=$1
failures=0
for command in replay evaluate tune info convert "identify log"; do
  # shellcheck disable=SC2086 # "identify log" is two words
  help=$("$binary" $command --help) || { echo "FAIL: $command --help exits non-zero"; exit 1; }
  log_line=$(printf '%s\n' "$help" | grep '^  LOG ')
  for format in CSV HDF5 "NMEA 0183" ULog DataFlash stdin; do
    case "$log_line" in
      *"$format"*) ;;
      *) echo "FAIL: $command --help: LOG does not name $format: $log_line"
         failures=$((failures + 1)) ;;
    esac
  done
done
[ "$failures" -eq 0 ] && echo "log help: all checks passed"
exit "$failures"
