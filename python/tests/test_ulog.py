"""The ULog reader against pyulog (PX4's own reader, from PyPI) on files the tests write
(ulog_writer.py): the fixes, times, headings and commands the tool reads equal those pyulog
decodes, converted as docs/formats.md ("PX4 ULog") says."""
import json
import math

import numpy as np
import pandas as pd
import pytest
from pyulog import ULog

import ulog_writer

LAYOUTS = {  # layout -> (GPS topic, latitude field, its scale to degrees)
    "new": ("sensor_gps", "latitude_deg", "longitude_deg", 1.0),
    "old": ("vehicle_gps_position", "lat", "lon", 1e-7),
    # Their output roles from the log's parameters (ulog_writer.ROLE_PARAMETERS):
    "differential": ("sensor_gps", "latitude_deg", "longitude_deg", 1.0),
    "pwm_roles": ("vehicle_gps_position", "lat", "lon", 1e-7),
}


def px4_output_of(parameters, function):
    """The actuator_outputs index whose PWM_MAIN_FUNCn is `function` (PX4: motor n = 100 + n,
    servo n = 200 + n), from the parameters as pyulog reads them."""
    return next(n - 1 for n in range(1, 17) if parameters.get(f"PWM_MAIN_FUNC{n}") == function)


@pytest.fixture(scope="module", params=sorted(LAYOUTS))
def fixture(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("ulog") / f"{request.param}.ulg"
    ulog_writer.write_fixture(path, request.param)
    return request.param, path


def pyulog_expected(layout, path):
    """What the tool should read, from pyulog's decoding: time_us -> value per column."""
    log = ULog(str(path))
    gps_topic, lat_field, lon_field, scale = LAYOUTS[layout]
    gps = log.get_dataset(gps_topic, 0).data
    offset = int(np.median(gps["time_utc_usec"].astype(np.int64) - gps["timestamp"].astype(np.int64)))
    out = {"lat_deg": (gps["timestamp"], gps[lat_field] * scale),
           "lon_deg": (gps["timestamp"], gps[lon_field] * scale),
           "sog_mps": (gps["timestamp"], gps["vel_m_s"].astype(float))}
    att = log.get_dataset("vehicle_attitude", 0).data
    w, x, y, z = (att[f"q[{i}]"].astype(float) for i in range(4))
    yaw = np.degrees(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))) % 360.0
    out["heading_deg"] = (att["timestamp"], yaw)
    if layout == "differential":  # CA_AIRFRAME 6: motor 1 (control[0]) left, motor 2 right
        assert log.initial_parameters["CA_AIRFRAME"] == 6
        motors = log.get_dataset("actuator_motors", 0).data
        left, right = (100.0 * motors[f"control[{i}]"].astype(float) for i in (0, 1))
        out["throttle_pct"] = (motors["timestamp"], 0.5 * (left + right))
        out["rudder_pct"] = (motors["timestamp"], 0.5 * (left - right))
    elif layout == "new":
        motors = log.get_dataset("actuator_motors", 0).data
        servos = log.get_dataset("actuator_servos", 0).data
        out["throttle_pct"] = (motors["timestamp"], 100.0 * motors["control[0]"].astype(float))
        out["rudder_pct"] = (servos["timestamp"], 100.0 * servos["control[0]"].astype(float))
    else:
        outputs = log.get_dataset("actuator_outputs", 0).data
        roles = ((px4_output_of(log.initial_parameters, 101), px4_output_of(log.initial_parameters, 201))
                 if layout == "pwm_roles" else (0, 1))
        for name, channel in zip(("throttle_pct", "rudder_pct"), roles):
            pwm = outputs[f"output[{channel}]"].astype(float)
            out[name] = (outputs["timestamp"], 100.0 * (pwm - 1500.0) / 500.0)
    expected = {name: (t.astype(np.int64) + offset, v) for name, (t, v) in out.items()}
    return log, expected


# float32 fields (q, controls, PWM, speed) carry 2^-24 relative error and both readers widen
# them the same way, so the values agree to the double arithmetic's round-off (1e-9); int32
# positions are scaled by 1e-7 in both (1e-12 deg).
TOLERANCE = {"lat_deg": 1e-12, "lon_deg": 1e-12, "heading_deg": 1e-9, "sog_mps": 1e-9,
             "throttle_pct": 1e-9, "rudder_pct": 1e-9}


def test_the_writers_files_are_what_pyulog_reads(fixture):
    layout, path = fixture
    log = ULog(str(path))
    assert not log.file_corruption
    gps_topic = LAYOUTS[layout][0]
    assert [len(log.get_dataset(gps_topic, i).data["timestamp"]) for i in (0, 1)] == [148, 148]
    assert [d.duration for d in log.dropouts] == [400]
    assert [m.message for m in log.logged_messages] == ["a test warning"]
    lat = log.get_dataset(gps_topic, 0).data[LAYOUTS[layout][1]][-1] * LAYOUTS[layout][3]
    assert lat == pytest.approx(ulog_writer.truth(29.8)[0], abs=1e-7)


def test_info_agrees_with_pyulog(cli, fixture):
    layout, path = fixture
    log, expected = pyulog_expected(layout, path)
    info = json.loads(cli("info", path, "--json").stdout)
    assert info["format"] == "PX4 ULog"
    streams = {s["column"]: s for s in info["streams"]}
    for name, (times, values) in expected.items():
        s = streams[name]
        assert s["count"] == len(times), name
        assert (s["first_time_us"], s["last_time_us"]) == (times[0], times[-1]), name
        assert s["first"] == pytest.approx(values[0], abs=TOLERANCE[name]), name
        assert s["last"] == pytest.approx(values[-1], abs=TOLERANCE[name]), name
    topics = {(t["topic"], t["multi_id"]): t["messages"] for t in info["ulog"]["topics"]}
    assert topics == {(d.name, d.multi_id): len(d.data["timestamp"]) for d in log.data_list}
    assert info["ulog"]["dropouts"] == len(log.dropouts)
    assert info["ulog"]["dropout_ms"] == sum(d.duration for d in log.dropouts)
    assert info["ulog"]["info"]["sys_name"] == log.msg_info_dict["sys_name"]
    # The parameters the output roles come from, as pyulog reads them.
    assert info["ulog"]["output_parameters"] == {
        name: value for name, value in log.initial_parameters.items()
        if name == "CA_AIRFRAME" or name.startswith(("PWM_MAIN_FUNC", "PWM_AUX_FUNC"))}
    assert info["ulog"]["output_roles"].startswith(
        {"differential": "CA_AIRFRAME 6", "pwm_roles": "PWM_MAIN_FUNCn"}.get(layout, "the defaults"))
    assert info["replay"]["fixes"] == len(expected["lat_deg"][0])
    assert info["missing"] == []


def test_every_sample_agrees_with_pyulog(cli, fixture, tmp_path):
    """Row by row through `jaia-aie convert` (the native CSV of what the tool read)."""
    subcommands = cli("--help").stdout.split("Subcommands:")[-1].split()
    if "convert" not in subcommands:
        pytest.skip("this jaia-aie has no `convert` command (it comes with the DataFlash "
                    "branch); test_info_agrees_with_pyulog compares counts, ends and times")
    layout, path = fixture
    _, expected = pyulog_expected(layout, path)
    cli("convert", path, "-o", tmp_path / "native.csv")
    native = pd.read_csv(tmp_path / "native.csv")
    for name, (times, values) in expected.items():
        got = native[["time_us", name]].dropna()
        assert got["time_us"].astype(np.int64).tolist() == times.tolist(), name
        np.testing.assert_allclose(got[name].to_numpy(), values, rtol=0, atol=TOLERANCE[name],
                                   err_msg=name)


def test_python_replay_reads_it(fixture):
    import jaia_aie

    layout, path = fixture
    _, expected = pyulog_expected(layout, path)
    estimates, summary = jaia_aie.replay(str(path))
    assert summary["input"]["format"] == "ulog"
    assert summary["input"]["fixes"] == len(expected["lat_deg"][0])
    assert summary["input"]["headings"] == len(expected["heading_deg"][0])
    assert summary["input"]["origin"]["lat_deg"] == pytest.approx(expected["lat_deg"][1][0],
                                                                  abs=1e-12)
    assert len(estimates) > 50  # 29.8 s at T = 0.546 s
