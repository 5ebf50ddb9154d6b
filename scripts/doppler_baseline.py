#!/usr/bin/env python3
"""A yardstick for the navigation filter's position on the consumer copies of the RTK USV's
runs (docs/evaluation.md, "Other draws of the consumer copies"): the simplest filter that uses
the same fixes and Doppler velocities, against the RTK truth, at the fixes' own times.

    scripts/doppler_baseline.py [--jaia-aie PATH] [--realdata DIR] [--acceleration-noise Q]

The baseline: per axis, position and velocity with white acceleration noise Q [m²/s³]
(a constant-velocity model, no heading, no boat), the fix = position + a first-order
Gauss–Markov error + white noise (the copies' model, as navigation_floor.py's oracle has it),
each fix's SOG / COG as a velocity with the navigation filter's own `sog_sd_mps` per axis, and
a Rauch–Tung–Striebel smoother. It reads each log through `jaia-aie convert` (the tool's own
NMEA reader) and takes the navigation filter's forward and smoothed track from `jaia-aie replay
--every-sample` (navigation_samples.csv, defaults or --config). Both are scored at the same
times, every fix after the first 30 s, as the RMS distance from the truth over the raw fixes'
RMS distance there (replay's real-log table measures on the grid, where the raw fixes are
interpolated, so its ratios are not these). Prints Markdown; exits 0 with a notice when the
folder is absent. Run it with build/python-venv/bin/python (the package's tangent plane).
"""
import argparse
import csv
import json
import math
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import jaia_aie
    import numpy as np  # the package's dependency

    import navigation_floor  # the copies' fix error model (this folder)
    from real_logs import DAY_S, SETTLE_S  # the goals' start, as real_logs.py measures them
except ImportError as error:
    jaia_aie, MISSING_PACKAGE = None, (
        f"{sys.argv[0]} needs the Python package jaia_aie ({error}): run it with "
        "build/python-venv/bin/python after scripts/python_test.sh (docs/python.md)")

ROOT = Path(__file__).resolve().parent.parent
DIFFUSE_M2 = 1e8  # the start's position prior: diffuse, as the oracle's offset


def run(*args):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"doppler_baseline.py: {' '.join(map(str, args[:3]))}: "
                 f"{done.stderr.strip() or done.returncode}")
    return done.stdout


def read_fixes(exe, log, tmp):
    """(time of day [s], lat, lon, v_north, v_east or None) per fix, from `jaia-aie convert`."""
    converted = tmp / "converted.csv"
    run(exe, "convert", log, "-o", converted)
    fixes = []
    with open(converted, newline="") as f:
        for r in csv.DictReader(f):
            if not r["lat_deg"]:
                continue
            velocity = None
            if r.get("sog_mps") and r.get("cog_deg"):
                course = math.radians(float(r["cog_deg"]))
                velocity = (float(r["sog_mps"]) * math.cos(course),
                            float(r["sog_mps"]) * math.sin(course))
            fixes.append((float(r["time_us"]) * 1e-6 % DAY_S, float(r["lat_deg"]),
                          float(r["lon_deg"]), velocity))
    return fixes


def baseline(times, fixes_ne, velocities, q, velocity_sd):
    """Forward and smoothed (north, east) at each fix time: per axis [p, v, b]."""
    sd = navigation_floor.BIAS_STD_M
    tau = navigation_floor.BIAS_TIME_CONSTANT_S
    white = navigation_floor.WHITE_VARIANCE_M2
    forward = np.zeros((len(times), 2))
    smoothed = np.zeros((len(times), 2))
    for axis in range(2):
        x = np.zeros(3)
        P = np.diag([DIFFUSE_M2, 1.0, sd * sd])
        xs, Ps, xp, Pp, Fs = [], [], [], [], []
        for k, t in enumerate(times):
            F = np.eye(3)
            if k:
                dt = t - times[k - 1]
                phi = math.exp(-dt / tau)
                F[0, 1], F[2, 2] = dt, phi
                Q = np.array([[q * dt**3 / 3, q * dt**2 / 2, 0], [q * dt**2 / 2, q * dt, 0],
                              [0, 0, sd * sd * (1 - phi * phi)]])
                x, P = F @ x, F @ P @ F.T + Q
            xp.append(x)
            Pp.append(P)
            Fs.append(F)
            measurements = [(np.array([1.0, 0, 1.0]), fixes_ne[k][axis], white)]
            if velocities[k] is not None:
                measurements.append((np.array([0, 1.0, 0]), velocities[k][axis],
                                     velocity_sd**2))
            for H, z, r in measurements:
                S = H @ P @ H + r
                K = P @ H / S
                x = x + K * (z - H @ x)
                P = P - np.outer(K, H @ P)
            xs.append(x)
            Ps.append(P)
        x_smooth = xs[-1]
        smoothed[-1, axis] = x_smooth[0]
        for k in range(len(times) - 2, -1, -1):
            C = Ps[k] @ Fs[k + 1].T @ np.linalg.inv(Pp[k + 1])
            x_smooth = xs[k] + C @ (x_smooth - xp[k + 1])
            smoothed[k, axis] = x_smooth[0]
        forward[:, axis] = [s[0] for s in xs]
    return forward, smoothed


def measure(exe, log, truth_path, q, velocity_sd, config):
    with tempfile.TemporaryDirectory(prefix="jaia-aie-baseline-") as name:
        tmp = Path(name)
        fixes = read_fixes(exe, log, tmp)
        run(exe, "replay", log, "-o", tmp / "replay", "-q", "--every-sample",
            *(["-c", config] if config else []))
        with open(tmp / "replay" / "navigation_samples.csv", newline="") as f:
            samples = {round(float(r["log_time_s"]) % DAY_S, 3): r for r in csv.DictReader(f)}
    truth = np.genfromtxt(truth_path, delimiter=",", names=True)
    plane = jaia_aie.TangentPlane(float(truth["lat_deg"][0]), float(truth["lon_deg"][0]))
    true_ne = np.array([plane.forward(float(a), float(b))
                        for a, b in zip(truth["lat_deg"], truth["lon_deg"])])
    times = [f[0] for f in fixes]
    fixes_ne = [plane.forward(f[1], f[2]) for f in fixes]
    forward, smoothed = baseline(times, fixes_ne, [f[3] for f in fixes], q, velocity_sd)
    squares = {k: [] for k in ("raw", "nav", "smooth", "baseline_nav", "baseline_smooth")}
    for k, t in enumerate(times):
        sample = samples.get(round(t, 3))
        if t - times[0] < SETTLE_S or sample is None or not truth["time_of_day_s"][0] <= t <= \
                truth["time_of_day_s"][-1]:
            continue
        true = (np.interp(t, truth["time_of_day_s"], true_ne[:, 0]),
                np.interp(t, truth["time_of_day_s"], true_ne[:, 1]))
        points = {"raw": fixes_ne[k], "baseline_nav": forward[k], "baseline_smooth": smoothed[k]}
        for name in ("nav", "smooth"):
            points[name] = plane.forward(float(sample[f"lat_{name}_deg"]),
                                         float(sample[f"lon_{name}_deg"]))
        for name, p in points.items():
            squares[name].append((p[0] - true[0]) ** 2 + (p[1] - true[1]) ** 2)
    raw = math.sqrt(statistics.fmean(squares["raw"]))
    return {"raw": raw, "fixes": len(squares["raw"]),
            **{k: math.sqrt(statistics.fmean(v)) / raw for k, v in squares.items() if k != "raw"}}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    p.add_argument("--acceleration-noise", type=float, default=0.001,
                   help="the baseline's white acceleration [m²/s³] per axis")
    p.add_argument("--config", type=Path, help="a configuration for the navigation filter")
    a = p.parse_args()
    copies = sorted((a.realdata / "rtk-usv").glob("*_consumer.nmea"))
    if not copies:
        print(f"doppler_baseline.py: no consumer copies in {a.realdata}/rtk-usv: nothing to "
              "measure (skipped)")
        return 0
    if jaia_aie is None:
        sys.exit(MISSING_PACKAGE)
    if not a.acceleration_noise > 0:
        sys.exit("doppler_baseline.py: --acceleration-noise must be > 0")
    velocity_sd = json.loads(jaia_aie.Config(None).to_json())["navigation"]["sog_sd_mps"]
    print(f"Position at the fixes' times after the first {SETTLE_S:.0f} s, RMS distance from the "
          "truth over the raw fixes' (navigation filter: "
          f"{a.config or 'defaults'}; baseline: constant velocity, q "
          f"{a.acceleration_noise:g} m²/s³, velocity σ {velocity_sd:g} m/s per axis):\n")
    print("| log | fixes scored | raw fixes [m] | filter forward / smoothed | "
          "baseline forward / smoothed |")
    print("|---|---|---|---|---|")
    results = []
    for log in copies:
        r = measure(a.jaia_aie, log, log.with_name(log.name.replace("_consumer.nmea",
                                                                    "_truth.csv")),
                    a.acceleration_noise, velocity_sd, a.config)
        results.append(r)
        print(f"| {log.name} | {r['fixes']} | {r['raw']:.2f} | {r['nav']:.2f} / "
              f"{r['smooth']:.2f} | {r['baseline_nav']:.2f} / {r['baseline_smooth']:.2f} |")
    mean = {k: statistics.fmean(r[k] for r in results)
            for k in ("nav", "smooth", "baseline_nav", "baseline_smooth")}
    print(f"\nMeans over {len(results)}: filter {mean['nav']:.3f} / {mean['smooth']:.3f}, baseline "
          f"{mean['baseline_nav']:.3f} / {mean['baseline_smooth']:.3f}; smoothed ≤ 0.5×: filter "
          f"{sum(r['smooth'] <= 0.5 for r in results)}, baseline "
          f"{sum(r['baseline_smooth'] <= 0.5 for r in results)} of {len(results)}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
