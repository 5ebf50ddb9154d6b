#!/usr/bin/env bash
# The Python package's stage of scripts/test.sh (docs/python.md): a virtual environment in
# build/python-venv, `pip install ".[test]"` (scikit-build-core compiles the extension module
# and only the libraries it links), then pytest. The tests compare with the command given as
# the first argument (default: the optimised build's). pytest's exit status 5 (no test ran)
# fails this stage like any other non-zero status.
#   scripts/python_test.sh [CLI]            build the package in its own build/python/ directory
#   scripts/python_test.sh --prepare        only create the environment and install what the
#                                           build and the tests need (scripts/test.sh runs this
#                                           in the background while it compiles)
#   JAIA_PYTHON_BUILD_DIR=DIR               build the extension in DIR, an existing build of this
#                                           project configured with
#                                           -DCMAKE_POSITION_INDEPENDENT_CODE=ON: only the module
#                                           is compiled, against that build's libraries
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

venv="$JAIA_ROOT/build/python-venv"
python="$venv/bin/python"

# The build requirements and the dependencies with the test extra, read from pyproject.toml
# (their one home).
requirements() {
  "$python" - "$JAIA_ROOT/pyproject.toml" <<'PY'
import sys, tomllib
with open(sys.argv[1], "rb") as f:
    project = tomllib.load(f)
names = project["build-system"]["requires"] + project["project"]["dependencies"]
names += project["project"]["optional-dependencies"]["test"]
print("\n".join(names))
PY
}

prepare() {
  [ -x "$python" ] || /usr/bin/python3 -m venv "$venv"
  mapfile -t needed < <(requirements)
  "$python" -m pip install --quiet --disable-pip-version-check "${needed[@]}"
}

if [ "${1:-}" = "--prepare" ]; then
  prepare
  exit 0
fi

cli="${1:-$JAIA_RELEASE_DIR/apps/jaia-aie}"
prepare
# As many compile jobs as the other builds (Ninja's default is cores + 2).
export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-$JAIA_JOBS}"
settings=()
if [ -n "${JAIA_PYTHON_BUILD_DIR:-}" ]; then
  # pyproject.toml turns the tests and benchmarks off for a build of its own; in a shared build
  # they stay as they are, so that the next build of the tests compiles nothing again.
  settings=(--config-settings "build-dir=$JAIA_PYTHON_BUILD_DIR")
  for option in JAIA_AIE_BUILD_TESTS JAIA_AIE_BUILD_BENCHMARKS; do
    value=$(sed -n "s/^$option:BOOL=//p" "$JAIA_PYTHON_BUILD_DIR/CMakeCache.txt")
    settings+=(--config-settings "cmake.define.$option=${value:-ON}")
  done
fi
start=$SECONDS
# No build isolation: the build requirements are in the environment already (prepare).
"$python" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps \
  "${settings[@]}" "$JAIA_ROOT"
echo "    (pip install: $((SECONDS - start)) s)"
cd "$JAIA_ROOT"
JAIA_AIE_CLI="$cli" "$python" -m pytest -q -p no:cacheprovider python/tests
