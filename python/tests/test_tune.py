"""jaia_aie.tune gives what `jaia-aie tune` writes and prints, to the last bit.

The command writes what it chose (a fragment for after its -c files, docs/tuning.md); Python
returns the complete tuned configuration, which is the command's -c files and its fragment
together: `model --effective-config -c BASE -c TUNED`."""
import json

import pytest

import jaia_aie
from jaia_aie import _core
from jaia_aie._csv import read_csv_exact
from conftest import DATA

LAKE = DATA / "lake_turns.csv"  # 600 s: 1098 surge and heading steps (tune needs 200)


def cli_tune(cli, tmp_path, *flags, base=None):
    """(the tuned configuration: -c BASE -c the file -o wrote, as text; what --json printed,
    without the wall time)."""
    out = tmp_path / "tuned.json"
    bases = ["-c", base] if base else []
    printed = json.loads(cli("tune", LAKE, *bases, "-o", out, "--json", "-q", *flags).stdout)
    printed.pop("wall_time_s")
    return cli("model", "--effective-config", *bases, "-c", out).stdout, printed


@pytest.fixture(scope="module")
def default_tune(cli, tmp_path_factory):
    return cli_tune(cli, tmp_path_factory.mktemp("tune"))


def test_tune_equals_the_command(default_tune):
    written, printed = default_tune
    result = jaia_aie.tune(LAKE, warnings=False)
    assert result.pop("config") == json.loads(written)
    assert isinstance(result.pop("wall_time_s"), float)
    assert result == printed
    # The configuration's text byte for byte, as the command writes it (dump(2) and a newline).
    text = _core.tune(str(LAKE), jaia_aie.Config(None), "", False, None, False)
    assert text["config"] + "\n" == written


def test_tune_with_options_equals_the_command(cli, tmp_path):
    base = {"step_s": 0.5, "surge": {"aie": {"ne": 2}, "measurement": "gps_difference"}}
    path = tmp_path / "base.json"
    path.write_text(json.dumps(base))
    # Each option changes the result: --lead the scored predictions, --keep-measurement the surge
    # measurement the base names (else sog, which the log has).
    written, printed = cli_tune(cli, tmp_path, "--channels", "surge", "--lead", "3",
                                "--keep-measurement", base=path)
    result = jaia_aie.tune(LAKE, base, ["surge"], keep_measurement=True, lead=3, warnings=False)
    assert result.pop("config") == json.loads(written)
    result.pop("wall_time_s")
    assert result == printed
    assert list(result["channels"]) == ["surge"]
    assert result["surge_measurement"] == "gps_difference"


def test_tune_of_a_dataframe_equals_the_tune_of_its_file(default_tune):
    written, printed = default_tune
    result = jaia_aie.tune(read_csv_exact(LAKE), warnings=False)
    assert result.pop("config") == json.loads(written)
    result.pop("wall_time_s")
    assert result == printed
    # The tuned configuration is one the other functions accept.
    estimates, summary = jaia_aie.replay(LAKE, json.loads(written), warnings=False)
    assert summary["config"]["surge"]["measurement"] == "sog"


def test_tune_errors_carry_the_commands_messages(cli, tmp_path):
    short = DATA / "straight_run.csv"  # 27 surge steps
    done = cli("tune", short, "-o", tmp_path / "t.json", "-q", check=False)
    assert done.returncode == 1
    with pytest.raises(jaia_aie.InputError) as error:
        jaia_aie.tune(short)
    assert str(error.value) == done.stderr.strip().removeprefix("jaia-aie: error: ")
    assert "tune needs at least 60" in str(error.value)
    frame = read_csv_exact(short)
    with pytest.raises(jaia_aie.InputError, match=r"^<DataFrame>: only 27 grid steps"):
        jaia_aie.tune(frame)
    with pytest.raises(jaia_aie.InputError,
                       match="channels: 'wind': expected surge, heading, nav"):
        jaia_aie.tune(LAKE, channels=["surge", "wind"])
    with pytest.raises(jaia_aie.InputError, match="lead: expected 1 ... 20, got 0"):
        jaia_aie.tune(LAKE, lead=0)
    with pytest.raises(jaia_aie.InputError, match="<config>: key 'step_s'"):
        jaia_aie.tune(LAKE, {"step_s": 0})


def test_version_is_the_projects():
    import re

    cmake = (DATA.parent / "CMakeLists.txt").read_text()
    version = re.search(r"project\(\s*jaia_aie\s+VERSION\s+([0-9.]+)", cmake).group(1)
    assert jaia_aie.__version__ == version
    from importlib.metadata import version as installed

    assert installed("jaia-aie") == version


def test_out_of_memory_is_a_memory_error(tmp_path):
    # The command exits 1 for this (test/cli/reliability_test.sh, out_of_memory): the tuner holds
    # the grid in memory, 600,000 steps at step_s = 0.001, far more than 150 MB above what the
    # interpreter already maps. A child process, so that the limit binds nothing else.
    import subprocess
    import sys

    script = f"""
import resource, jaia_aie
vm = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
resource.setrlimit(resource.RLIMIT_AS, (vm + 150 * 2**20, resource.RLIM_INFINITY))
try:
    jaia_aie.tune({str(LAKE)!r}, {{"step_s": 0.001}}, warnings=False)
except MemoryError:
    print("MemoryError")
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "MemoryError"
