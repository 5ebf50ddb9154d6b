"""The scripts that use the pipeline through this package (its tangent plane, angle difference
and grid rule) rather than copies of them: scripts/navigation_floor.py (docs/evaluation.md, "The
position floor, measured"), its oracle against the batch GLS solution (--self-test) and one short
log end to end through the command; scripts/navigation_heading_ablation.py on one log;
scripts/real_logs.py's heading part, scripts/surge_measurements.py and scripts/blueboat_recipe.py
on ../shared/realdata when it is there (each skips without it); and the clear error
of each without the package. The first two were ctests while the script used the standard
library only; they run here, where the package is."""
import re
import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPT = ROOT / "scripts" / "navigation_floor.py"
ABLATION = ROOT / "scripts" / "navigation_heading_ablation.py"
REAL_LOGS = ROOT / "scripts" / "real_logs.py"
SURGE_MEASUREMENTS = ROOT / "scripts" / "surge_measurements.py"
BLUEBOAT_RECIPE = ROOT / "scripts" / "blueboat_recipe.py"
REALDATA = ROOT.parent / "shared" / "realdata"


def run_script(*args, interpreter=(sys.executable,), script=SCRIPT):
    return subprocess.run([*interpreter, str(script), *map(str, args)], capture_output=True,
                          text=True, timeout=120)


def test_oracle_equals_the_batch_solution():
    done = run_script("--self-test")
    assert done.returncode == 0, done.stderr
    assert "self-test passed" in done.stdout


def test_one_log_end_to_end(cli_path):
    done = run_script("--jaia-aie", cli_path, "--missions", "straight", "--seeds", "7")
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("| straight |") == 5  # one row in each of the five tables
    checks = re.search(r"differs from `evaluate`'s `meas` by at most (\S+) %; the heading RMS "
                       r"from estimates.csv differs from evaluate's by at most (\S+) %", done.stdout)
    assert checks, done.stdout
    # The script puts the fixes and the truth on replay's grid with the package's plane and rule,
    # so its raw and heading RMS are evaluate's to round-off (4e-10 % and 4e-13 % seen; its own
    # flat-earth plane was 5e-4 % off): 1e-6 % leaves room for the round-off alone.
    assert float(checks.group(1)) < 1e-6 and float(checks.group(2)) < 1e-6


def test_heading_ablation_on_one_log(cli_path):
    # It takes the decomposition from navigation_floor.py and the grid rule from the package.
    done = run_script("--jaia-aie", cli_path, "--seeds", "61", "--missions", "straight",
                      script=ABLATION)
    assert done.returncode == 0, done.stderr
    assert "| default | straight |" in done.stdout
    assert "warning" not in done.stdout  # its heading RMS is replay's to 1e-6


def test_real_logs_heading_part(cli_path, tmp_path):
    consumer_copies = sorted((REALDATA / "rtk-usv").glob("*_consumer.nmea"))
    if not consumer_copies:
        pytest.skip(f"{REALDATA}/rtk-usv is absent (the real logs are kept outside the repository)")
    # One run (a second of work, not seven): a folder of links to it and its truth.
    (tmp_path / "rtk-usv").mkdir()
    copy = consumer_copies[0]
    for path in (copy, copy.with_name(copy.name.replace("_consumer.nmea", "_truth.csv"))):
        (tmp_path / "rtk-usv" / path.name).symlink_to(path)
    done = run_script("--jaia-aie", cli_path, "--realdata", tmp_path, "--heading-only",
                      script=REAL_LOGS)
    assert done.returncode == 0, done.stderr
    rows = [line for line in done.stdout.splitlines() if "_consumer.nmea |" in line]
    assert len(rows) == 1 and "not measured" not in rows[0], done.stdout


def test_surge_measurements_on_one_run(cli_path, tmp_path):
    done = run_script("--realdata", tmp_path / "absent", script=SURGE_MEASUREMENTS)
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr
    truths = sorted((REALDATA / "rtk-usv").glob("*_truth.csv"))
    if not truths:
        pytest.skip(f"{REALDATA}/rtk-usv is absent (the real logs are kept outside the repository)")
    (tmp_path / "rtk-usv").mkdir()
    stamp = truths[0].name.removesuffix("_truth.csv")
    for name in (f"{stamp}_truth.csv", f"{stamp}_consumer.nmea", f"{stamp}.nmea"):
        (tmp_path / "rtk-usv" / name).symlink_to(REALDATA / "rtk-usv" / name)
    done = run_script("--jaia-aie", cli_path, "--realdata", tmp_path, script=SURGE_MEASUREMENTS)
    assert done.returncode == 0, done.stderr
    rows = [line.split(" | ") for line in done.stdout.splitlines() if ".nmea |" in line]
    assert len(rows) == 2, done.stdout  # the consumer copy and the log as logged
    for row in rows:  # the truth's RMS and six filter RMS, each a number
        assert all(float(cell.strip(" |")) >= 0.0 for cell in row[1:]), row


def test_blueboat_recipe_on_two_runs(cli_path, tmp_path):
    done = run_script("--realdata", tmp_path / "absent", script=BLUEBOAT_RECIPE)
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr
    runs = sorted((REALDATA / "blueboat").glob("blueboat_*.csv"))
    if len(runs) < 2:
        pytest.skip(f"{REALDATA}/blueboat is absent (the real logs are kept outside the repository)")
    (tmp_path / "blueboat").mkdir()
    for run in runs[:2]:  # the two shortest names: each run is tuned twice
        (tmp_path / "blueboat" / run.name).symlink_to(run)
    done = run_script("--jaia-aie", cli_path, "--realdata", tmp_path, script=BLUEBOAT_RECIPE)
    assert done.returncode == 0, done.stderr
    rows = [line.split(" | ") for line in done.stdout.splitlines() if ".csv |" in line]
    assert len(rows) == 2, done.stdout
    for row in rows:  # own models, then the other run's model: median / lowest / below 0
        own_surge, other_surge, own_heading = (cell.strip(" |") for cell in row[1:4])
        assert -1.0 <= float(own_surge) <= 1.0 and -1.0 <= float(own_heading) <= 1.0, row
        median, lowest, below = other_surge.split(" / ")
        assert median == lowest and below in ("0", "1"), row  # one other run
    assert "Own models, over 2 runs" in done.stdout, done.stdout


def test_real_logs_takes_under_way_from_the_truths_own_speed():
    """"Under way" (the heading goal's subset) is the truth's speed over ground, its positions'
    centred difference, whatever filter is measured: a track at 1.2 m/s north-east, then 0.3,
    gives those speeds to round-off (the plane is the package's, 1e-6 m/s at these distances),
    NaN at the ends and where the truth is missing."""
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import real_logs
    finally:
        sys.path.pop(0)
    import jaia_aie
    plane = jaia_aie.TangentPlane(22.57, 114.53)
    times = [0.546 * k for k in range(40)]
    speeds = [1.2 if k < 20 else 0.3 for k in range(40)]
    positions, along = [], 0.0
    for k, t in enumerate(times):
        along += speeds[k - 1] * 0.546 if k > 0 else 0.0
        positions.append(tuple(map(float, plane.reverse(along / 2 ** 0.5, along / 2 ** 0.5))))
    positions[30] = (float("nan"), float("nan"))
    got = real_logs.truth_speeds(positions, times)
    # NaN where a window's end is missing (the ends; 28 and 32 reach the missing 30).
    assert all(v != v for v in got[:2] + got[-2:] + [got[28], got[32]])
    assert all(abs(v - 1.2) < 1e-6 for v in got[2:18])
    assert all(abs(v - 0.3) < 1e-6 for v in got[23:28] + [got[29], got[31]])
    assert 0.3 < got[19] < 1.2  # the change inside the window


def test_without_the_package_a_clear_error():
    # -S -E: no site-packages and no PYTHONPATH, as a system Python without jaia_aie.
    for script in (SCRIPT, ABLATION):
        done = run_script("--help", interpreter=(sys.executable, "-S", "-E"), script=script)
        assert done.returncode != 0
        assert "needs the Python package jaia_aie" in done.stderr, done.stderr
    # real_logs.py skips without the real logs before it needs the package.
    done = run_script("--realdata", ROOT / "no-such-folder", interpreter=(sys.executable, "-S",
                                                                           "-E"), script=REAL_LOGS)
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr
    if REALDATA.is_dir():
        done = run_script("--realdata", REALDATA, "--heading-only",
                          interpreter=(sys.executable, "-S", "-E"), script=REAL_LOGS)
        assert done.returncode != 0
        assert "needs the Python package jaia_aie" in done.stderr, done.stderr
