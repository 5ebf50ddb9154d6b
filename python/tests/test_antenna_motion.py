"""scripts/antenna_motion.py (the antenna's motion across the keel, docs/navigation.md, "The
antenna's roll") on RTK logs this test writes: a hull drifting at 0.2 m/s while it yaws, its
antenna swaying across the keel by 2 cm at 1.6 s, or not at all. Never the real logs."""
import math
import subprocess
import sys

import pytest

import jaia_aie
from conftest import ROOT
from test_consumer_copies import (HDT_OFFSET_DEG, KNOT_MPS, LAT0, LON0, START_S, ddmm, hms,
                                  nmea)

SCRIPT = ROOT / "scripts" / "antenna_motion.py"
EPOCHS = 1500  # 300 s at 5 Hz
DRIFT_MPS = 0.2
SWAY_M, SWAY_PERIOD_S = 0.02, 1.6


def write_log(folder, stamp, sway_m):
    """A drift to the north-east with the keel yawing ±10° about 30°, the antenna at the keel's
    position + sway_m sin(2π t / P) across it; fixes and RMC exact (to the sentences' digits)."""
    plane = jaia_aie.TangentPlane(LAT0, LON0)
    omega = 2.0 * math.pi / SWAY_PERIOD_S
    lines, truth = [], ["time_of_day_s,lat_deg,lon_deg,heading_deg"]
    for k in range(EPOCHS):
        s = 0.2 * k
        keel = math.radians(30.0 + 10.0 * math.sin(s / 40.0))
        keel_rate = math.radians(10.0 / 40.0 * math.cos(s / 40.0))
        across = (-math.sin(keel), math.cos(keel))
        sway, sway_rate = sway_m * math.sin(omega * s), sway_m * omega * math.cos(omega * s)
        north = DRIFT_MPS * s * math.cos(math.pi / 4) + sway * across[0]
        east = DRIFT_MPS * s * math.sin(math.pi / 4) + sway * across[1]
        # d/dt of sway · n(keel): the sway's rate across, and the keel turning the offset.
        v_north = DRIFT_MPS * math.cos(math.pi / 4) + sway_rate * across[0] - \
            sway * keel_rate * math.cos(keel)
        v_east = DRIFT_MPS * math.sin(math.pi / 4) + sway_rate * across[1] - \
            sway * keel_rate * math.sin(keel)
        lat, lon = map(float, plane.reverse(north, east))
        t = START_S + s
        sog = math.hypot(v_north, v_east) / KNOT_MPS
        cog = math.degrees(math.atan2(v_east, v_north)) % 360.0
        lat_text, lon_text = ddmm(lat, 2), ddmm(lon, 3)
        lines += [nmea(f"GPGGA,{hms(t)},{lat_text},N,{lon_text},E,4,21,0.7,1.2,M,-1.3,M,02,0000"),
                  nmea(f"GPRMC,{hms(t)},A,{lat_text},N,{lon_text},E,{sog:.4f},{cog:.2f},051224,"
                       "3.4,W,D"),
                  nmea(f"GNHDT,{(math.degrees(keel) - HDT_OFFSET_DEG) % 360.0:.4f},T")]
        truth.append(f"{t:.2f},{lat:.9f},{lon:.9f},{math.degrees(keel) % 360.0:.3f}")
    (folder / f"{stamp}.nmea").write_text("\r\n".join(lines) + "\r\n")
    (folder / f"{stamp}_truth.csv").write_text("\n".join(truth) + "\n")


def run(*args):
    done = subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_measures_the_sway_across_the_keel(cli_path, tmp_path):
    folder = tmp_path / "rtk-usv"
    folder.mkdir()
    write_log(folder, "202412051000", SWAY_M)
    write_log(folder, "202412051100", 0.0)
    rows = {line.split("|")[1].strip(): [cell.strip() for cell in line.split("|")[2:-1]]
            for line in run("--jaia-aie", cli_path, "--realdata", tmp_path).splitlines()
            if ".nmea" in line}
    speed, doppler, fixes, period = rows["202412051000.nmea"]
    along, across = map(float, doppler.split(" / "))
    # The sway's velocity across, RMS sway ω / √2 = 0.0555 m/s, passes the 5 s running mean's
    # removal with a gain of 1.039 (1 − sinc at 1.6 s); the fixes' centred differences over 0.4 s
    # keep sin(ω 0.2 s) / (ω 0.2 s) = 0.900 of it. 5 %: the sentences' digits and the yaw.
    expected = SWAY_M * 2.0 * math.pi / SWAY_PERIOD_S / math.sqrt(2.0) * 1.039
    assert float(speed) == pytest.approx(DRIFT_MPS, abs=0.02)
    assert across == pytest.approx(expected, rel=0.05) and along < 0.005
    assert float(fixes) == pytest.approx(0.900 * expected, rel=0.05)
    assert float(period) == pytest.approx(SWAY_PERIOD_S, abs=0.2)
    _, doppler, fixes, _ = rows["202412051100.nmea"]
    assert max(map(float, doppler.split(" / "))) < 0.005 and float(fixes) < 0.005


def test_skips_without_the_logs(tmp_path):
    assert "is absent: nothing to measure" in run("--realdata", tmp_path / "nowhere")
