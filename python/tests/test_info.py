"""`jaia-aie info` on DataFlash, NMEA and CSV logs (docs/cli.md, "info"): the message types,
instances, output channels and sentences it lists equal what pymavlink's DFReader reads from the
same file, or what this file's writers put in it."""
import json
import pathlib

import pytest

from dataflash_writer import DataFlashWriter, boat_log

DFReader = pytest.importorskip("pymavlink.DFReader")


def info(cli, path, *args):
    return json.loads(cli("info", path, "--json", *args).stdout)


def pymavlink_tally(path):
    """{type: [boot times in µs]}, {GPS instance: count} and the parameters, as pymavlink reads
    them (FMT, the layouts themselves, left out as the tool leaves them out)."""
    log = DFReader.DFReader_binary(str(path))
    times, gps = {}, {}
    while True:
        m = log.recv_msg()
        if m is None:
            break
        kind = m.get_type()
        if kind == "FMT":
            continue
        times.setdefault(kind, []).append(getattr(m, "TimeUS", None))
        if kind == "GPS":
            gps[str(m.I)] = gps.get(str(m.I), 0) + 1
    return times, gps, dict(log.params)


def rate(times_us):
    return (len(times_us) - 1) / ((times_us[-1] - times_us[0]) * 1e-6) if times_us[-1] > times_us[0] else 0.0


def test_dataflash_listing_equals_pymavlink(cli, tmp_path):
    path = tmp_path / "boat.bin"
    path.write_bytes(boat_log(seconds=20.0))
    listing = info(cli, path)["dataflash"]
    times, gps, params = pymavlink_tally(path)
    messages = {m["name"]: m for m in listing["messages"]}
    assert set(messages) == set(times)
    for name, stamps in times.items():
        assert messages[name]["count"] == len(stamps), name
        assert messages[name]["first_time_us"] == stamps[0], name
        assert messages[name]["last_time_us"] == stamps[-1], name
        # The same count over the same integer microseconds: equal to rounding (1e-12 relative).
        assert messages[name]["rate_hz"] == pytest.approx(rate(stamps), rel=1e-12), name
    assert listing["gps_instances"] == gps == {"0": 100, "1": 100}  # 5 Hz for 20 s each
    assert messages["GPS"]["instances"]["0"]["rate_hz"] == pytest.approx(5.0, rel=1e-12)
    assert listing["parameters"] == len(times["PARM"])
    outputs = {o["channel"]: o for o in listing["outputs"]}
    assert set(outputs) == {1, 3}  # SERVO2_FUNCTION 0: no role, not listed
    for channel, o in outputs.items():
        assert o["function"] == params[f"SERVO{channel}_FUNCTION"]
        assert o["TRIM"] == params[f"SERVO{channel}_TRIM"]
        assert o["MIN"] == params[f"SERVO{channel}_MIN"]
    assert outputs[1]["REVERSED"] == 1 and "REVERSED" not in outputs[3]
    assert outputs[1]["read_as"] == "throttle and rudder (skid steer, left)"
    assert outputs[3]["read_as"] == "throttle and rudder (skid steer, right)"
    assert listing["heading_source"].startswith("ATT.Yaw")
    assert [t["text"] for t in listing["texts"]] == ["ArduRover V4.5.0 (fixture)"]
    assert all(count == 0 for count in listing["skipped"].values())


def test_dataflash_configured_channels_are_listed_as_read(cli, tmp_path):
    """A config naming the channels overrides SERVOn_FUNCTION (here: the pair swapped): the
    listing says what a replay reads, and the streams' origins agree."""
    path = tmp_path / "boat.bin"
    path.write_bytes(boat_log(seconds=5.0))
    config = tmp_path / "channels.json"
    config.write_text(json.dumps({"dataflash": {"channels": {
        "throttle_left": 3, "throttle_right": 1}}}))
    d = info(cli, path, "-c", config)
    outputs = {o["channel"]: o["read_as"] for o in d["dataflash"]["outputs"]}
    assert outputs == {1: "throttle and rudder (skid steer, right)",
                       3: "throttle and rudder (skid steer, left)"}
    streams = {s["column"]: s["origin"] for s in d["streams"]}
    assert streams["throttle_pct"] == "mean of RCOU.C3, C1 (skid steer)"
    assert streams["heading_deg"] == "ATT.Yaw"


def test_dataflash_plain_throttle_and_steering(cli, tmp_path):
    """An Ackermann-style boat: SERVO3 throttle (70), SERVO1 ground steering (26), and a channel
    of a function the reader does not use (33, motor 1) listed with no role."""
    w = DataFlashWriter()
    w.define(129, "PARM", "QNff", "TimeUS,Name,Value,Default")
    w.define(130, "GPS", "QBBIHBcLLeffffB",
             "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U")
    w.define(131, "ATT", "QccccCCCCB", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF")
    w.define(132, "RCOU", "Q" + "H" * 14, "TimeUS," + ",".join(f"C{i}" for i in range(1, 15)))
    for name, value in {"SERVO1_FUNCTION": 26, "SERVO3_FUNCTION": 70, "SERVO5_FUNCTION": 33}.items():
        w.write("PARM", 1000, name, value, 0.0)
    for k in range(50):
        t = 2_000_000 + k * 200_000
        w.write("GPS", t, 0, 3, 302_400_000 + k * 200, 2350, 10, 0.8, 63.44 + k * 1e-6, 10.4,
                1.0, 1.0, 0.0, 0.0, 0.0, 1)
        w.write("ATT", t + 1000, 0, 0, 0, 0, 10.0, 10.0, 0, 0, 1)
        w.write("RCOU", t + 2000, 1600, 1500, 1700, 1500, 1500, *([0] * 9))
    path = tmp_path / "ackermann.bin"
    path.write_bytes(bytes(w.data))
    d = info(cli, path)
    outputs = {o["channel"]: (o["function"], o["read_as"]) for o in d["dataflash"]["outputs"]}
    assert outputs == {1: (26, "rudder"), 3: (70, "throttle"), 5: (33, "")}
    streams = {s["column"]: s for s in d["streams"]}
    assert streams["throttle_pct"]["origin"] == "RCOU.C3"
    assert streams["rudder_pct"]["origin"] == "RCOU.C1"
    # C3 = 1700 us about the default trim 1500 over the default span 400: 50 %.
    assert streams["throttle_pct"]["first"] == pytest.approx(50.0, abs=1e-9)


def _sentence(body):
    checksum = 0
    for c in body:
        checksum ^= ord(c)
    return f"${body}*{checksum:02X}\r\n"


def test_nmea_sentences_by_talker(cli, tmp_path):
    """A 2 Hz GGA/RMC receiver (talker GN) and a 10 Hz heading (talker HE), with satellites in
    view (GSV, not used), three damaged checksums and a line of noise: the listing counts each
    as written."""
    lines, bad = [], 0
    for i in range(60):  # 30 s at 2 Hz
        centi = 36000 * 100 + i * 50
        hms = f"{centi // 360000:02d}{centi // 6000 % 60:02d}{centi // 100 % 60:02d}.{centi % 100:02d}"
        lat = f"{6326.4 + i * 1e-4:.5f},N,01024.00000,E"
        lines.append(_sentence(f"GNGGA,{hms},{lat},4,12,0.7,10.0,M,40.0,M,,"))
        lines.append(_sentence(f"GNRMC,{hms},A,{lat},1.0,90.0,231226,,,R"))
        if i % 10 == 0:
            lines.append(_sentence("GPGSV,1,1,04,01,45,120,40,02,30,200,35,03,10,300,30,04,60,050,45"))
        for k in range(5):
            line = _sentence(f"HEHDT,{90.0 + k:.1f},T")
            if i in (7, 21, 44) and k == 2:  # a flipped checksum digit
                line = line[:-3] + ("0" if line[-3] != "0" else "1") + "\r\n"
                bad += 1
            lines.append(line)
    lines.insert(5, "noise that is not a sentence\r\n")
    path = tmp_path / "rtk.nmea"
    path.write_text("".join(lines))
    d = info(cli, path)
    n = d["nmea"]
    assert n["lines"] == len(lines) and n["not_sentence_lines"] == 1
    got = {(s["talker"], s["sentence"]): s for s in n["sentences"]}
    assert set(got) == {("GN", "GGA"), ("GN", "RMC"), ("GP", "GSV"), ("HE", "HDT")}
    assert got[("GN", "GGA")]["count"] == got[("GN", "GGA")]["decoded"] == 60
    assert got[("GP", "GSV")]["count"] == 6 and got[("GP", "GSV")]["decoded"] == 0
    assert got[("GP", "GSV")]["feeds"].startswith("nothing")
    assert got[("HE", "HDT")]["count"] == 300 and got[("HE", "HDT")]["bad_checksum"] == bad == 3
    assert got[("HE", "HDT")]["feeds"] == "heading_deg (true)"
    # Rates over each sentence's own epochs (0.5 s apart, the untimed HDT at its epoch's time):
    # 59 intervals of 0.5 s for GGA; HDT's 297 good and bad after the first over 29.5 s.
    assert got[("GN", "GGA")]["rate_hz"] == pytest.approx(2.0, rel=1e-12)
    assert got[("HE", "HDT")]["rate_hz"] == pytest.approx(299 / 29.5, rel=1e-12)
    assert d["replay"]["fixes"] == 60 and d["missing"] == ["throttle_pct", "rudder_pct"]
    # RMC's speed over ground: the default "auto" takes it (the CSV below has none).
    assert d["replay"]["surge_measurement_configured"] == "auto"
    assert d["replay"]["surge_measurement"] == "sog"


def test_csv_columns_found_and_mapped(cli, tmp_path):
    """A foreign CSV: its columns, which are mapped to what (with units) and which are not."""
    path = tmp_path / "boat.csv"
    rows = ["t_ms,latitude,longitude,hdg_rad,battery"]
    for k in range(40):
        rows.append(f"{k * 500},{63.44 + k * 1e-6:.7f},10.4,{0.5:.3f},15.1")
    path.write_text("\n".join(rows) + "\n")
    config = tmp_path / "columns.json"
    config.write_text(json.dumps({
        "columns": {"time_us": "t_ms", "lat_deg": "latitude", "lon_deg": "longitude",
                    "heading_deg": "hdg_rad"},
        "units": {"time_us": "ms", "heading_deg": "rad"}}))
    d = info(cli, path, "-c", config)
    columns = {c["column"]: c for c in d["csv"]["columns"]}
    assert set(columns) == {"t_ms", "latitude", "longitude", "hdg_rad", "battery"}
    assert columns["hdg_rad"]["canonical"] == "heading_deg" and columns["hdg_rad"]["unit"] == "rad"
    assert columns["t_ms"]["canonical"] == "time_us" and columns["t_ms"]["unit"] == "ms"
    assert columns["battery"]["canonical"] is None
    # 40 rows 0.5 s apart (ms read as such): 2 Hz, the heading read in radians as 0.5 rad.
    assert columns["latitude"]["count"] == 40
    assert columns["latitude"]["rate_hz"] == pytest.approx(2.0, rel=1e-12)
    assert columns["hdg_rad"]["first"] == pytest.approx(0.5 * 180 / 3.141592653589793, rel=1e-12)
    assert d["replay"]["surge_measurement"] == "gps_along_heading"  # "auto" without SOG


ROOT = pathlib.Path(__file__).resolve().parents[2]
ARDUSUB = ROOT.parent / "shared" / "realdata" / "autopilot" / "ardusub_real_small.BIN"


def test_real_ardusub_listing_equals_pymavlink(cli):
    """The real ArduSub log (../shared/realdata/autopilot, when present): every message type's
    count and first and last TimeUS, the instances and the SERVOn_FUNCTION values as pymavlink
    reads them."""
    if not ARDUSUB.exists():
        pytest.skip(f"{ARDUSUB} is absent")
    listing = json.loads(cli("info", ARDUSUB, "--json", check=False).stdout)["dataflash"]
    times, _, params = pymavlink_tally(ARDUSUB)
    messages = {m["name"]: m for m in listing["messages"]}
    assert {name: m["count"] for name, m in messages.items()} == {
        name: len(stamps) for name, stamps in times.items()}
    for name, stamps in times.items():
        timed = [t for t in stamps if t is not None]
        if timed:
            assert (messages[name]["first_time_us"], messages[name]["last_time_us"]) == (
                timed[0], timed[-1]), name
    for o in listing["outputs"]:
        assert o["function"] == params[f"SERVO{o['channel']}_FUNCTION"]
    assert {o["channel"] for o in listing["outputs"]} == {
        c for c in range(1, 15) if params.get(f"SERVO{c}_FUNCTION", 0) != 0}
