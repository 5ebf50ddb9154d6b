"""Text that is not UTF-8 (issue 28): a Latin-1 header and a log path with a 0xFF byte replay;
a batch keeps every good log's result when one log is bad."""
import os
import shutil

import pytest

import jaia_aie
from conftest import DATA


def latin1_log(directory):
    lines = (DATA / "lake_turns.csv").read_bytes().split(b"\n")
    lines[0] += b",water_temp_\xb0C"
    body = [line + b",12.5" if line else line for line in lines[1:]]
    path = directory / "latin1.csv"
    path.write_bytes(b"\n".join([lines[0]] + body))
    return path


def test_a_latin1_column_header_is_ignored_as_any_other(tmp_path):
    estimates, summary = jaia_aie.replay(latin1_log(tmp_path), warnings=False)
    reference, _ = jaia_aie.replay(DATA / "lake_turns.csv", warnings=False)
    assert estimates.equals(reference)
    assert any(name.startswith("water_temp_") for name in summary["input"]["columns_ignored"])


def test_a_path_that_is_not_utf8_is_read_and_named(tmp_path):
    name = os.fsdecode(b"lake_\xff.csv")  # surrogate-escaped, as os.listdir would give it
    path = os.path.join(os.fsdecode(bytes(tmp_path)), name)
    shutil.copy(DATA / "lake_turns.csv", path)
    estimates, summary = jaia_aie.replay(path, warnings=False)
    assert len(estimates) > 1000
    assert summary["input"]["file"].endswith("lake_\\udcff.csv")
    # A bad log under such a name: the InputError names it too.
    with open(path, "w") as f:
        f.write("time_s,lat_deg\n0,1\n")
    with pytest.raises(jaia_aie.InputError, match=r"lake_\\udcff\.csv:1: missing required column"):
        jaia_aie.replay(path, warnings=False)


def test_one_bad_log_does_not_lose_the_batch(tmp_path):
    pytest.importorskip("dask.distributed")
    bad = tmp_path / "bad.csv"
    bad.write_bytes(b"time_s,lat_\xb0\n0,1\n")
    table = jaia_aie.batch.replay({"good": DATA / "lake_turns.csv", "latin1": latin1_log(tmp_path),
                                   "bad": bad}, errors="record")
    assert table.loc["good", "grid.steps"] == table.loc["latin1", "grid.steps"] > 1000
    assert "missing required column" in table.loc["bad", "error"]
