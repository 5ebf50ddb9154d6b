#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build, and replay the shipped sample log.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

jaia_install_packages
build="$JAIA_RELEASE_DIR"
echo "==> Building jaia-aie in $build"
jaia_configure "$build" "${JAIA_RELEASE_ARGS[@]}"
jaia_build "$build" --target jaia-aie

log="$JAIA_ROOT/data/lake_turns.csv"
out="$JAIA_ROOT/out/lake_turns"
echo "==> Replaying $log"
"$build/apps/jaia-aie" replay "$log" -o "$out" --trace
echo
echo "==> Errors against the simulator's ground truth (jaia-aie evaluate)"
"$build/apps/jaia-aie" evaluate "$log"

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "==> Figures"
  /usr/bin/python3 "$JAIA_ROOT/scripts/plot.py" "$out"
fi
echo
echo "Results are in $out:"
echo "  estimates.csv   one row per grid step (measured, AIE, KF, augmented KF, navigation filter and smoother)"
echo "  summary.json    configuration, models, counts, innovation RMS, errors against truth"
echo "  track.geojson   measured and estimated tracks for any map viewer"
ls "$out"/*.png >/dev/null 2>&1 && echo "  *.png           figures"
exit 0
