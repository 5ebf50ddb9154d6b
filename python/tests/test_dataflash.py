"""The DataFlash reader against pymavlink's DFReader, the field's own reader: the fixes, times,
headings and commands `jaia-aie convert` reads from a .bin equal what pymavlink decodes from it
(docs/formats.md, "ArduPilot DataFlash")."""
import json
import pathlib

import numpy as np
import pandas as pd
import pytest

from dataflash_writer import boat_log

DFReader = pytest.importorskip("pymavlink.DFReader")

ROOT = pathlib.Path(__file__).resolve().parents[2]
ARDUSUB = ROOT.parent / "shared" / "realdata" / "autopilot" / "ardusub_real_small.BIN"

# pymavlink's times are float seconds since 1970 (~1.8e9 s, a double's spacing there 2.4e-7 s)
# made from a float timebase: within 1 µs of the exact integer microseconds the tool writes.
TIME_TOLERANCE_US = 1.0


def pymavlink_read(path):
    """{"gps": [...], "att": [...], "rcou": [...], "params": {...}} as pymavlink decodes them."""
    log = DFReader.DFReader_binary(str(path))
    out = {"gps": [], "att": [], "rcou": []}
    while True:
        m = log.recv_match(type=["GPS", "ATT", "RCOU"])
        if m is None:
            break
        kind = m.get_type()
        if kind == "GPS" and getattr(m, "I", 0) == 0:
            out["gps"].append((m._timestamp, m.Lat, m.Lng, m.Spd, m.GCrs, m.HDop, m.Status))
        elif kind == "ATT":
            out["att"].append((m._timestamp, m.Yaw))
        elif kind == "RCOU":
            out["rcou"].append((m._timestamp, [getattr(m, f"C{i}") for i in range(1, 15)]))
    out["params"] = dict(log.params)
    return out


def convert(cli, path, tmp_path):
    out = tmp_path / (pathlib.Path(path).stem + "_native.csv")
    cli("convert", path, "-o", out, "-q")
    return pd.read_csv(out, dtype={"time_us": "int64"})


def percent(params, channel, pwm):
    """ArduPilot's angle-output scaling (docs/formats.md): ±100 % about the trim, each side by
    its own span, negated when the channel is reversed."""
    trim = params.get(f"SERVO{channel}_TRIM", 1500)
    span = (params.get(f"SERVO{channel}_MAX", 1900) - trim if pwm >= trim
            else trim - params.get(f"SERVO{channel}_MIN", 1100))
    value = max(-100.0, min(100.0, 100.0 * (pwm - trim) / span))
    return -value if params.get(f"SERVO{channel}_REVERSED", 0) else value


def assert_times(native_us, reference_s):
    assert len(native_us) == len(reference_s)
    assert np.max(np.abs(native_us.to_numpy() - np.asarray(reference_s) * 1e6)) <= TIME_TOLERANCE_US


@pytest.mark.parametrize("att_format", ["QccccCCCCB", "QffffffffB"])
def test_convert_equals_pymavlink_on_a_boat(cli, tmp_path, att_format):
    path = tmp_path / "boat.bin"
    path.write_bytes(boat_log(att_format))
    ref = pymavlink_read(path)
    native = convert(cli, path, tmp_path)

    fixes = native[native.lat_deg.notna()]
    assert len(ref["gps"]) == 300  # 5 Hz for 60 s, instance 0 only
    assert_times(fixes.time_us, [g[0] for g in ref["gps"]])
    # The same decoded doubles, written in shortest round-trip form: equal bit for bit.
    assert fixes.lat_deg.tolist() == [g[1] for g in ref["gps"]]
    assert fixes.lon_deg.tolist() == [g[2] for g in ref["gps"]]
    assert fixes.sog_mps.tolist() == [g[3] for g in ref["gps"]]
    assert fixes.cog_deg.tolist() == [g[4] for g in ref["gps"]]
    assert fixes.hdop.tolist() == [g[5] for g in ref["gps"]]
    assert fixes.gps_mode.tolist() == [min(g[6], 3) for g in ref["gps"]]

    headings = native[native.heading_deg.notna()]
    assert_times(headings.time_us, [a[0] for a in ref["att"]])
    assert headings.heading_deg.tolist() == [a[1] for a in ref["att"]]

    # Skid steer from the log's own SERVOn_FUNCTION (73 left, 74 right): throttle the mean,
    # rudder half the difference; the same formula on pymavlink's PWMs and parameters agrees
    # to rounding (1e-9 %: a few operations on numbers below 100).
    params = ref["params"]
    assert params["SERVO1_FUNCTION"] == 73 and params["SERVO3_FUNCTION"] == 74
    commands = native[native.throttle_pct.notna()]
    assert_times(commands.time_us, [r[0] for r in ref["rcou"]])
    left = np.array([percent(params, 1, r[1][0]) for r in ref["rcou"]])
    right = np.array([percent(params, 3, r[1][2]) for r in ref["rcou"]])
    np.testing.assert_allclose(commands.throttle_pct, 0.5 * (left + right), rtol=0, atol=1e-9)
    np.testing.assert_allclose(commands.rudder_pct, 0.5 * (left - right), rtol=0, atol=1e-9)
    # The fixture's left thruster pushes harder when sin(0.2 t) > 0: a clockwise turn, positive.
    assert (commands.rudder_pct.to_numpy()[1:15] > 0).all()

    # Rows in time order although each GPS message is stamped before the ATT ahead of it.
    assert native.time_us.is_monotonic_increasing


def test_replay_of_the_boat_log_tracks_its_fixes(cli, tmp_path):
    path = tmp_path / "boat.bin"
    path.write_bytes(boat_log())
    out = tmp_path / "replay"
    cli("replay", path, "-o", out, "-q")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["input"]["format"] == "dataflash"
    assert summary["input"]["fixes"] == 295  # the first second's 5 fixes have status 1
    assert summary["input"]["fixes_rejected_gps_mode"] == 5
    assert summary["input"]["format_counts"] == {}
    # The fixes are exact (noise-free) and the boat turns steadily at 1.5 m/s: the smoothed track
    # stays on them to a fraction of the metre-level fix error the filter assumes (0.2 m seen).
    estimates = pd.read_csv(out / "estimates.csv")
    at_fix = estimates.north_meas_m.notna()
    off = np.hypot(estimates.north_smooth_m[at_fix] - estimates.north_meas_m[at_fix],
                   estimates.east_smooth_m[at_fix] - estimates.east_meas_m[at_fix])
    assert len(off) > 100 and off.max() < 0.5
    # Python reads it through the same reader.
    import jaia_aie
    from_python, python_summary = jaia_aie.replay(str(path))
    assert python_summary["input"]["format"] == "dataflash" and len(from_python) == len(estimates)


def test_a_damaged_copy_reads_the_rest(cli, tmp_path):
    """Bytes overwritten in the middle and a cut end: counted, warned, the rest still read."""
    data = bytearray(boat_log())
    middle = len(data) // 2
    data[middle:middle + 200] = b"\x00" * 200
    damaged = tmp_path / "damaged.bin"
    damaged.write_bytes(bytes(data[:-30]))
    done = cli("convert", damaged, "-o", tmp_path / "damaged.csv")
    assert "skipped to the next A3 95" in done.stderr and "truncated" in done.stderr
    intact = convert(cli, _write(tmp_path / "intact.bin", boat_log()), tmp_path)
    damaged_rows = pd.read_csv(tmp_path / "damaged.csv")
    assert 0 < len(intact) - len(damaged_rows) < 20  # 200 bytes hold ~6 messages, the cut one


def _write(path, data):
    path.write_bytes(data)
    return path


@pytest.mark.skipif(not ARDUSUB.exists(), reason="../shared/realdata is not present")
def test_real_ardusub_log_headings_equal_pymavlink(cli, tmp_path):
    """A real ArduSub 4.1 log (ATT in int16 centidegrees, no GPS): the headings and their times
    equal pymavlink's; with no fix and no throttle or steering output, no fix and no commands
    (replay cannot run on it: it needs fixes)."""
    ref = pymavlink_read(ARDUSUB)
    native = convert(cli, ARDUSUB, tmp_path)
    assert len(ref["gps"]) == 0 and "lat_deg" in native.columns and native.lat_deg.isna().all()
    assert "throttle_pct" not in native.columns  # ArduSub's outputs are motors (33..38)
    headings = native[native.heading_deg.notna()]
    assert len(headings) == len(ref["att"]) > 100
    assert_times(headings.time_us, [a[0] for a in ref["att"]])
    assert headings.heading_deg.tolist() == [a[1] for a in ref["att"]]
    done = cli("replay", ARDUSUB, "-o", tmp_path / "replay", "-q", check=False)
    assert done.returncode == 1 and "no usable fix" in done.stderr

    # Its outputs, read as commands by naming two motor channels in the configuration: the
    # percentages follow pymavlink's PWMs and the log's own SERVOn_MIN/MAX/TRIM.
    config = tmp_path / "channels.json"
    config.write_text(json.dumps({"dataflash": {"channels": {"throttle": 1, "steering": 2}}}))
    out = tmp_path / "ardusub_commands.csv"
    cli("convert", ARDUSUB, "-c", config, "-o", out, "-q")
    commands = pd.read_csv(out, dtype={"time_us": "int64"})
    commands = commands[commands.throttle_pct.notna() | commands.rudder_pct.notna()]
    live = [r for r in ref["rcou"] if r[1][0] > 0 or r[1][1] > 0]
    assert len(commands) == len(live) > 100
    assert_times(commands.time_us, [r[0] for r in live])
    np.testing.assert_allclose(commands.throttle_pct,
                               [percent(ref["params"], 1, r[1][0]) for r in live], atol=1e-9)
    np.testing.assert_allclose(commands.rudder_pct,
                               [percent(ref["params"], 2, r[1][1]) for r in live], atol=1e-9)


@pytest.mark.parametrize("log", ["boat.bin", "bot_turns.h5"])
def test_a_converted_log_replays_as_the_log_itself(cli, tmp_path, log):
    """convert writes what the reader read: replaying its native CSV gives the same estimates,
    byte for byte, as replaying the log (a DataFlash log, and the shipped HDF5 log)."""
    path = _write(tmp_path / log, boat_log()) if log.endswith(".bin") else ROOT / "data" / log
    native = tmp_path / "native.csv"
    cli("convert", path, "-o", native, "-q")
    cli("replay", path, "-o", tmp_path / "from_log", "-q")
    cli("replay", native, "-o", tmp_path / "from_native", "-q")
    assert ((tmp_path / "from_log" / "estimates.csv").read_bytes() ==
            (tmp_path / "from_native" / "estimates.csv").read_bytes())
