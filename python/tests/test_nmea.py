"""jaia_aie.replay reads NMEA 0183 (docs/formats.md, "NMEA 0183") exactly as the command does.

The log is written here, checksums computed here: a boat on a circle logged by an RTK receiver
(GGA quality 4, RMC, HDT after each epoch)."""
import json
import math

import jaia_aie
from conftest import assert_bitwise_equal, read_estimates


def _sentence(body: str) -> str:
    checksum = 0
    for c in body:
        checksum ^= ord(c)
    return f"${body}*{checksum:02X}\r\n"


def _coordinate(deg: float, digits: int, positive: str, negative: str) -> str:
    a = abs(deg)
    whole = int(a)
    return f"{whole:0{digits}d}{(a - whole) * 60:011.8f},{negative if deg < 0 else positive}"


def _rtk_log(seconds: float = 120.0) -> str:
    lat0, lon0, radius, speed = 22.5, 114.5, 25.0, 2.0
    metres_per_deg = 111320.0
    out = ""
    for i in range(int(seconds / 0.2) + 1):
        t = 0.2 * i
        w = speed / radius
        north, east = radius * math.sin(w * t), radius * (1 - math.cos(w * t))
        lat = lat0 + north / metres_per_deg
        lon = lon0 + east / (metres_per_deg * math.cos(math.radians(lat0)))
        centi = round((36000 + t) * 100)
        hms = f"{centi // 360000:02d}{centi // 6000 % 60:02d}{centi // 100 % 60:02d}.{centi % 100:02d}"
        position = _coordinate(lat, 2, "N", "S") + "," + _coordinate(lon, 3, "E", "W")
        course = math.degrees(w * t) % 360
        out += _sentence(f"GPGGA,{hms},{position},4,16,0.8,3.4,M,-1.3,M,01,0000")
        out += _sentence(f"GPRMC,{hms},A,{position},{speed * 3600 / 1852:.3f},{course:.2f},071224,,,R")
        out += _sentence(f"GNHDT,{course:.4f},T")
    return out


def test_replay_of_nmea_equals_the_command(cli, tmp_path):
    log = tmp_path / "rtk.nmea"
    log.write_text(_rtk_log(), newline="")
    cli("replay", log, "-o", tmp_path / "out", "-q")
    expected = read_estimates(tmp_path / "out" / "estimates.csv")
    expected_summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    estimates, summary = jaia_aie.replay(log, warnings=False)
    assert_bitwise_equal(estimates, expected)
    assert summary["input"] == expected_summary["input"]
    assert summary["input"]["format"] == "nmea"
    assert summary["input"]["fixes"] == 601
    assert summary["input"]["format_counts"]["bad_checksum"] == 0
