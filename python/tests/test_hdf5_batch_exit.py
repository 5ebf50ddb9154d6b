"""A batch that hit a damaged .h5 printed "HDF5: infinite loop closing library" at exit (issue 28):
the failed open left its error records on a worker thread's HDF5 error stack, which libhdf5
cannot release at exit. The reader now clears its thread's stack whichever way it returns."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

SHIPPED = Path(__file__).resolve().parents[2] / "data" / "bot_turns.h5"

BATCH = """
import json, sys
import jaia_aie.batch as batch
table = batch.replay(sys.argv[1:], errors="record")
print(json.dumps(table["error"].fillna("").tolist()))
"""


@pytest.mark.parametrize("cut_bytes", [150_000, 2_000])  # inside the data; inside the metadata
def test_a_batch_over_a_truncated_h5_exits_without_an_hdf5_message(tmp_path, cut_bytes):
    pytest.importorskip("distributed")
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(SHIPPED.read_bytes()[:cut_bytes])
    done = subprocess.run([sys.executable, "-c", BATCH, str(SHIPPED), str(truncated)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    errors = json.loads(done.stdout.strip().splitlines()[-1])  # each log's error text
    assert errors[0] == ""  # the good log replayed
    assert errors[1].startswith(f"{truncated}: ")  # the truncated one recorded, named
    assert "HDF5" not in done.stderr, done.stderr
