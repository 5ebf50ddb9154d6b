"""Shared fixtures: the repository's shipped logs and the jaia-aie command to compare with.

The command is $JAIA_AIE_CLI (scripts/test.sh sets it to the optimised build's), else the first
of build/release and build/dev that exists. If $JAIA_AIE_CLI names a missing file the tests
fail; without it and without a build the comparisons are skipped with the reason."""
import json
import os
import pathlib
import signal
import subprocess

import pandas as pd
import pytest

from jaia_aie._csv import read_csv_exact

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"
REPLAY_LOGS = ["lake_turns.csv", "straight_run.csv"]


def _find_cli():
    named = os.environ.get("JAIA_AIE_CLI")
    if named:
        if not os.access(named, os.X_OK):
            raise RuntimeError(f"JAIA_AIE_CLI={named}: not an executable")
        return named
    for build in ("release", "dev"):
        candidate = ROOT / "build" / build / "apps" / "jaia-aie"
        if os.access(candidate, os.X_OK):
            return str(candidate)
    return None


@pytest.fixture
def sigint_handled():
    """Python's own SIGINT handler for the test. A process started with SIGINT ignored (a
    background job of a non-interactive shell) has none, so a SIGINT would do nothing and
    _thread.interrupt_main() neither: the Ctrl-C tests would fail without testing anything."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.fixture(scope="session")
def cli_path():
    """The command's path (skipped as for cli when there is none)."""
    path = _find_cli()
    if path is None:
        pytest.skip("no jaia-aie command built (set JAIA_AIE_CLI or build build/release)")
    return path


@pytest.fixture(scope="session")
def cli(cli_path):
    def run(*args, check=True):
        done = subprocess.run([cli_path, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"jaia-aie {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def cli_replays(cli, tmp_path_factory):
    """{log name: (estimates DataFrame, summary dict)} from `jaia-aie replay -q`."""
    out = {}
    for name in REPLAY_LOGS:
        directory = tmp_path_factory.mktemp(name.replace(".csv", ""))
        cli("replay", DATA / name, "-o", directory, "-q")
        out[name] = (read_estimates(directory / "estimates.csv"),
                     json.loads((directory / "summary.json").read_text()))
    return out


def read_estimates(path):
    """estimates.csv as written: shortest round-trip numbers parse back to the same doubles."""
    return read_csv_exact(path)


def assert_bitwise_equal(actual: pd.DataFrame, expected: pd.DataFrame):
    """Same columns in the same order, same dtypes and every value bit for bit (NaN included:
    a missing cell on both sides)."""
    assert list(actual.columns) == list(expected.columns)
    for name in expected.columns:
        a, e = actual[name].to_numpy(), expected[name].to_numpy()
        assert a.dtype == e.dtype, name
        assert a.shape == e.shape, name
        if a.dtype.kind == "f":
            assert (a.view("u8") == e.view("u8")).all() or _same_with_nan(a, e), name
        else:
            assert (a == e).all(), name


def _same_with_nan(a, e):
    import numpy as np

    nan = np.isnan(e)
    return bool((np.isnan(a) == nan).all() and (a[~nan].view("u8") == e[~nan].view("u8")).all())
