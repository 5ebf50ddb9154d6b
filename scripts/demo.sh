#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build, and replay the shipped sample log.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

jaia_install_packages
build="$JAIA_RELEASE_DIR"
echo "==> Building jaia-aie in $build"
jaia_configure "$build" "${JAIA_RELEASE_ARGS[@]}"
jaia_build "$build" --target jaia-aie

# Paths relative to the repository's root: summary.json and the report show them as given, the
# same on every checkout (docs/images/report.png is this report).
cd "$JAIA_ROOT"
log=data/lake_turns.csv
out=out/lake_turns
echo "==> Replaying $log"
"$build/apps/jaia-aie" replay "$log" -o "$out" --trace
echo
echo "==> Errors against the simulator's ground truth (jaia-aie evaluate)"
"$build/apps/jaia-aie" evaluate "$log"

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "==> Figures"
  /usr/bin/python3 "$JAIA_ROOT/scripts/plot.py" "$out"
fi

# The interactive report (docs/report.md) needs bokeh and pandas: a venv of the pyproject.toml
# `report` extra (its one home) from PyPI, which `jaia-aie report` then finds by itself.
echo "==> Report (jaia-aie report)"
venv="$JAIA_ROOT/build/report-venv"
report=""
if [ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv "$venv"; then
  mapfile -t needed < <("$venv/bin/python" - "$JAIA_ROOT/pyproject.toml" <<'PY'
import sys, tomllib
with open(sys.argv[1], "rb") as f:
    print("\n".join(tomllib.load(f)["project"]["optional-dependencies"]["report"]))
PY
  )
  if "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${needed[@]}" &&
    "$build/apps/jaia-aie" report "$out"; then
    report="$out/report.html"
  fi
fi
[ -n "$report" ] || echo "    (no report: see above; it needs ${needed[*]:-bokeh pandas} in $venv, from PyPI)"
echo
echo "Results are in $JAIA_ROOT/$out:"
echo "  estimates.csv   one row per grid step (measured, AIE, KF, augmented KF, navigation filter and smoother)"
echo "  summary.json    configuration, models, counts, innovation RMS, errors against truth"
echo "  track.geojson   measured and estimated tracks for any map viewer"
ls "$out"/*.png >/dev/null 2>&1 && echo "  *.png           figures"
if [ -n "$report" ]; then
  echo "  report.html     the interactive report: open it in a browser (works offline)"
  echo
  echo "Report: $JAIA_ROOT/$report"
fi
exit 0
