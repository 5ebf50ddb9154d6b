"""scripts/consumer_copies.py (other draws of the RTK USV's consumer copies) and
scripts/doppler_baseline.py (the constant-velocity yardstick), on an RTK log and its truth that
this test writes: a 600 s circle at 1 m/s, 5 Hz, in the data set's layout (docs/evaluation.md,
"Other draws of the consumer copies"). Never the real logs: they carry no licence."""
import math
import statistics
import subprocess
import sys

import pytest

import jaia_aie
from conftest import ROOT

COPIES = ROOT / "scripts" / "consumer_copies.py"
BASELINE = ROOT / "scripts" / "doppler_baseline.py"
REAL_LOGS = ROOT / "scripts" / "real_logs.py"
STAMP = "202412051000"
START_S = 36000.0  # 10:00:00 UTC
EPOCHS = 3000  # 600 s at 5 Hz
RADIUS_M, SPEED_MPS = 100.0, 1.0
LAT0, LON0 = 22.57, 114.53
HDT_OFFSET_DEG = 68.4  # the data set's truth heading is HDT + 68.4°
KNOT_MPS = 1852.0 / 3600.0


def nmea(body):
    checksum = 0
    for char in body:
        checksum ^= ord(char)
    return f"${body}*{checksum:02X}"


def circle(k):
    """Time of day, (north, east), true heading [deg] and (v_north, v_east) of epoch k."""
    t = START_S + 0.2 * k
    angle = SPEED_MPS * 0.2 * k / RADIUS_M
    position = (RADIUS_M * math.sin(angle), RADIUS_M * (1.0 - math.cos(angle)))
    velocity = (SPEED_MPS * math.cos(angle), SPEED_MPS * math.sin(angle))
    return t, position, math.degrees(angle) % 360.0, velocity


def hms(t):
    return f"{int(t // 3600):02d}{int(t % 3600 // 60):02d}{t % 60:05.2f}"


def ddmm(value, digits):
    degrees = int(value)
    return f"{degrees:0{digits}d}{(value - degrees) * 60.0:011.8f}"


@pytest.fixture(scope="module")
def rtk_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("realdata")
    (folder / "rtk-usv").mkdir()
    plane = jaia_aie.TangentPlane(LAT0, LON0)
    lines, truth = [], ["time_of_day_s,lat_deg,lon_deg,heading_deg"]
    for k in range(EPOCHS):
        t, (north, east), heading, (v_north, v_east) = circle(k)
        lat, lon = map(float, plane.reverse(north, east))
        lat_text, lon_text = ddmm(lat, 2), ddmm(lon, 3)
        sog = math.hypot(v_north, v_east) / KNOT_MPS
        cog = math.degrees(math.atan2(v_east, v_north)) % 360.0
        lines += [nmea(f"GPGGA,{hms(t)},{lat_text},N,{lon_text},E,4,21,0.7,1.2,M,-1.3,M,02,0000"),
                  nmea(f"GPRMC,{hms(t)},A,{lat_text},N,{lon_text},E,{sog:.3f},{cog:.1f},051224,"
                       "3.4,W,D"),
                  nmea(f"GNHDT,{(heading - HDT_OFFSET_DEG) % 360.0:.4f},T")]
        truth.append(f"{t:.2f},{lat:.9f},{lon:.9f},{heading:.3f}")
    (folder / "rtk-usv" / f"{STAMP}.nmea").write_text("\r\n".join(lines) + "\r\n")
    (folder / "rtk-usv" / f"{STAMP}_truth.csv").write_text("\n".join(truth) + "\n")
    return folder


def make_copies(rtk_folder, out, *seeds):
    done = subprocess.run([sys.executable, str(COPIES), "--realdata", str(rtk_folder), "--out",
                           str(out), "--seeds", *map(str, seeds)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    return [out / "rtk-usv" / f"{STAMP}s{seed}_consumer.nmea" for seed in seeds]


def parse(copy):
    """(time of day, lat, lon, v_north, v_east) per fix and (epoch time, heading) per compass
    reading, each HDT at the epoch before it plus 0.1 s per reading after the first."""
    fixes, compass, epoch, readings = [], [], None, 0
    for line in copy.read_text().splitlines():
        body, checksum = line[1:].split("*")
        value = 0
        for char in body:
            value ^= ord(char)
        assert f"{value:02X}" == checksum, line
        fields = body.split(",")
        if fields[0] == "GPGGA":
            assert fields[6] == "1" and 1.1 <= float(fields[8]) <= 1.6, line
        elif fields[0] == "GPRMC":
            t = int(fields[1][:2]) * 3600 + int(fields[1][2:4]) * 60 + float(fields[1][4:])
            lat = int(fields[3][:2]) + float(fields[3][2:]) / 60.0
            lon = int(fields[5][:3]) + float(fields[5][3:]) / 60.0
            speed, course = float(fields[7]) * KNOT_MPS, math.radians(float(fields[8]))
            fixes.append((t, lat, lon, speed * math.cos(course), speed * math.sin(course)))
        else:
            assert fields[0] == "HCHDT", line
            if fixes and fixes[-1][0] != epoch:
                epoch, readings = fixes[-1][0], 0
            compass.append(((epoch or START_S) + 0.1 * readings, float(fields[1])))
            readings += 1
    return fixes, compass


def test_copies_follow_the_documented_model(rtk_folder, tmp_path):
    copy, other = make_copies(rtk_folder, tmp_path, 1, 2)
    fixes, compass = parse(copy)
    # 10 Hz through the drop-outs: two readings per RTK epoch.
    assert len(compass) == 2 * EPOCHS
    # Drop-outs of 3-15 s (a gap between fixes is one, plus up to an epoch's 0.2 s each side).
    gaps = [b[0] - a[0] for a, b in zip(fixes, fixes[1:]) if b[0] - a[0] > 0.21]
    assert gaps and all(3.0 <= g <= 15.0 + 0.4 + 1e-6 for g in gaps), gaps
    plane = jaia_aie.TangentPlane(LAT0, LON0)
    index = {round(circle(k)[0], 2): k for k in range(EPOCHS)}
    steps, velocity_errors = [], []
    previous = None
    for t, lat, lon, v_north, v_east in fixes:
        _, true_position, _, true_velocity = circle(index[round(t, 2)])
        north, east = map(float, plane.forward(lat, lon))
        error = (north - true_position[0], east - true_position[1])
        if previous and abs(t - previous[0] - 0.2) < 1e-6:
            steps += [error[0] - previous[1][0], error[1] - previous[1][1]]
        previous = (t, error)
        velocity_errors += [v_north - true_velocity[0], v_east - true_velocity[1]]
    # ~5,000 values each: a standard deviation's relative standard error is 1/sqrt(2n) = 1 %, so
    # 6 % is 6 of them. Consecutive fixes' errors differ by the white part twice (1.49 m each)
    # and the Gauss–Markov part's 0.2 s change, 2 σ² (1 − e^(−0.2/120)) = 0.0075 m², nothing.
    assert statistics.pstdev(steps) == pytest.approx(math.sqrt(2 * 1.49**2 + 0.0075), rel=0.06)
    # The truth's velocity (a centred difference of its positions: on this circle within
    # 1e-5 m/s of the exact one) + 0.05 m/s per axis; SOG printed to 0.001 kn, COG to 0.1°.
    assert statistics.pstdev(velocity_errors) == pytest.approx(0.05, rel=0.06)
    # The compass's white 1° (its bias is one draw; its walk moves by 0.002 °²/s x 0.1 s
    # between readings): consecutive readings' errors differ by it twice, plus 0.1° rounding.
    errors = [(h - math.degrees(SPEED_MPS * (t - START_S) / RADIUS_M) + 180.0)
              % 360.0 - 180.0 for t, h in compass]
    differences = [b - a for a, b in zip(errors, errors[1:])]
    assert statistics.pstdev(differences) / math.sqrt(2) == pytest.approx(1.0, rel=0.05)
    # Deterministic per run and seed; another seed is another draw.
    again = make_copies(rtk_folder, tmp_path / "again", 1)[0]
    assert again.read_bytes() == copy.read_bytes()
    assert other.read_bytes() != copy.read_bytes()
    assert (tmp_path / "rtk-usv" / f"{STAMP}s1_truth.csv").read_bytes() == \
        (rtk_folder / "rtk-usv" / f"{STAMP}_truth.csv").read_bytes()


def test_scripts_stay_out_of_the_repository_and_skip_without_logs(rtk_folder, tmp_path):
    done = subprocess.run([sys.executable, str(COPIES), "--realdata", str(rtk_folder), "--out",
                           str(ROOT / "build" / "copies")], capture_output=True, text=True)
    assert done.returncode != 0 and "inside the repository" in done.stderr, done.stderr
    assert not (ROOT / "build" / "copies").exists()
    done = subprocess.run([sys.executable, str(COPIES), "--realdata", str(tmp_path / "none"),
                           "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr
    done = subprocess.run([sys.executable, str(BASELINE), "--realdata", str(tmp_path / "none")],
                          capture_output=True, text=True)
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr


def test_baseline_and_goal_summary_on_a_copy(cli_path, rtk_folder, tmp_path):
    make_copies(rtk_folder, tmp_path, 3)
    done = subprocess.run([sys.executable, str(BASELINE), "--jaia-aie", cli_path, "--realdata",
                           str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    row = next(line for line in done.stdout.splitlines() if line.startswith(f"| {STAMP}s3"))
    cells = [c.strip() for c in row.split("|")]
    filter_forward, filter_smoothed = map(float, cells[4].split("/"))
    baseline_forward, baseline_smoothed = map(float, cells[5].split("/"))
    # Both use 5 Hz Doppler at 0.05 m/s, which fixes the path's shape within ~0.25 m over the
    # error's 120 s: what remains is about the run mean of its Gauss–Markov part, 0.2-0.7x the
    # raw fixes' RMS over 35 draws of the real runs. Far below 1, and the smoothers below their
    # forward passes, or the yardstick (or the filter) is broken.
    assert 0 < baseline_smoothed < 0.8 and baseline_smoothed < baseline_forward
    assert 0 < filter_smoothed < 0.8 and filter_smoothed < filter_forward
    assert "Means over 1:" in done.stdout
    done = subprocess.run([sys.executable, str(REAL_LOGS), "--jaia-aie", cli_path, "--realdata",
                           str(tmp_path), "--heading-only"], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    assert "Goals over 1 copy: position forward" in done.stdout, done.stdout
