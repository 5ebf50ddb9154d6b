#!/usr/bin/env python3
"""The GPS antenna's fast motion across the hull on the RTK USV's logs (docs/navigation.md,
"The antenna's roll"): what the navigation filter's velocity gate rejects on the drifting runs.

    scripts/antenna_motion.py [--jaia-aie PATH] [--realdata DIR]

For each `<stamp>.nmea` of `rtk-usv/` that has its `<stamp>_truth.csv`, after the first 30 s:
the receiver's Doppler velocity (RMC's SOG and COG, read through `jaia-aie convert`, the tool's
own NMEA reader) in the keel's frame (the truth's heading: HDT + 68.4°, the data set's README),
less its running mean over 5 s, as RMS along and across the keel; the same for the centred
differences of the fixes (an RTK fix is the antenna's position to a centimetre: when both move
alike, the antenna moves, not the receiver's noise); and the period of the motion across the
keel, twice the lag of its autocorrelation's first minimum. Prints Markdown; exits 0 with a
notice when the folder is absent. Run it with build/python-venv/bin/python.
"""
import argparse
import csv
import math
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import jaia_aie
    import numpy as np  # the package's dependency

    from real_logs import DAY_S, SETTLE_S, read_truth, truth_at  # the goals' own measures
except ImportError as error:
    jaia_aie, np, MISSING = None, None, (f"{sys.argv[0]} needs the Python package jaia_aie ({error}): run it "
                         "with build/python-venv/bin/python after scripts/python_test.sh")

ROOT = Path(__file__).resolve().parent.parent
WINDOW_S = 5.0  # the running mean removed: slower motion is the hull's, not the antenna's
MAX_LAG_S = 5.0  # the periods looked for: a small hull's roll, 0.5–5 s


def converted_log(exe, log, folder):
    """(time of day [s], lat, lon, v_north, v_east) per row with a fix and a velocity."""
    out = folder / (log.stem + ".csv")
    done = subprocess.run([str(exe), "convert", "-q", str(log), "-o", str(out)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"antenna_motion.py: jaia-aie convert {log}: {done.stderr.strip()}")
    rows = []
    with open(out, newline="") as f:
        for r in csv.DictReader(f):
            if r["lat_deg"] and r["sog_mps"] and r["cog_deg"]:
                course = math.radians(float(r["cog_deg"]))
                rows.append((int(r["time_us"]) / 1e6 % DAY_S, float(r["lat_deg"]),
                             float(r["lon_deg"]), float(r["sog_mps"]) * math.cos(course),
                             float(r["sog_mps"]) * math.sin(course)))
    return np.array(rows)


def high_pass(values, samples):
    """values less their centred running mean over `samples` (NaN where the window is short)."""
    kernel = np.ones(samples) / samples
    out = values - np.convolve(values, kernel, mode="same")
    out[: samples // 2] = out[len(out) - samples // 2:] = np.nan
    return out


def period_s(values, dt):
    """Twice the lag of the autocorrelation's first minimum [s] (NaN if none within MAX_LAG_S)."""
    x = values[np.isfinite(values)]
    x = x - x.mean()
    lags = range(1, int(MAX_LAG_S / dt) + 1)
    acf = [float(np.dot(x[:-k], x[k:]) / np.dot(x, x)) for k in lags]
    for k in range(1, len(acf) - 1):
        if acf[k] < acf[k - 1] and acf[k] <= acf[k + 1] and acf[k] < 0.0:
            return 2.0 * (k + 1) * dt
    return math.nan


def motion(rows, truth):
    """The table's row for one log: median ground speed, Doppler along / across, fixes across,
    period."""
    t, lat, lon, v_north, v_east = rows.T
    dt = float(np.median(np.diff(t)))
    keel = np.radians(np.array(truth_at(truth, t.tolist())))
    north, east = (np.asarray(v, float) for v in
                   jaia_aie.TangentPlane(lat[0], lon[0]).forward(lat, lon))
    fixes = np.full((len(t), 2), np.nan)
    fixes[1:-1, 0] = (north[2:] - north[:-2]) / (t[2:] - t[:-2])
    fixes[1:-1, 1] = (east[2:] - east[:-2]) / (t[2:] - t[:-2])
    samples = max(3, int(round(WINDOW_S / dt)))
    late = t - t[0] >= SETTLE_S

    def keel_frame(vn, ve):
        along = vn * np.cos(keel) + ve * np.sin(keel)
        across = -vn * np.sin(keel) + ve * np.cos(keel)
        return high_pass(along, samples), high_pass(across, samples)

    along, across = keel_frame(v_north, v_east)
    _, fixes_across = keel_frame(fixes[:, 0], fixes[:, 1])
    rms = lambda v: float(np.sqrt(np.nanmean(v[late] ** 2)))  # noqa: E731
    return (float(np.median(np.hypot(v_north, v_east))), rms(along), rms(across),
            rms(fixes_across), period_s(across[late], dt))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    a = p.parse_args()
    folder = a.realdata / "rtk-usv"
    if not folder.is_dir():
        print(f"antenna_motion.py: {folder} is absent: nothing to measure (the real logs are kept "
              "outside the repository)")
        return 0
    if np is None:
        sys.exit(MISSING)
    print("| log | ground speed, median [m/s] | Doppler along / across the keel [m/s] | "
          "fixes' differences across [m/s] | period across [s] |\n|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for truth_path in sorted(folder.glob("*_truth.csv")):
            log = folder / (truth_path.name[: -len("_truth.csv")] + ".nmea")
            if not log.is_file():
                continue
            speed, along, across, fixes, period = motion(converted_log(a.jaia_aie, log,
                                                                        Path(tmp)),
                                                         read_truth(truth_path))
            print(f"| {log.name} | {speed:.2f} | {along:.3f} / {across:.3f} | {fixes:.3f} | "
                  f"{period:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
