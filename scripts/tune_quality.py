#!/usr/bin/env python3
"""The tuner's quality check (docs/tuning.md): on simulated logs with ground truth, the AIE's RMS
errors of ΔS and Δθ and the smoother's position and heading errors, with the built-in defaults,
with `jaia-aie tune`'s configuration (which never sees the truth) and with the best
configuration of a truth-based grid search (the oracle).

    scripts/tune_quality.py BUILD/apps/jaia-aie OUTDIR [--nav-only] [mission:seed ...]

The surge and heading filters are independent, so one grid run scores both channels; the
navigation filter (input source "none" by default) is independent of them and has its own grid.
--nav-only skips the channels' oracle (the slow part) and prints only the navigation table."""
import itertools
import json
import subprocess
import sys
from pathlib import Path

exe, out = sys.argv[1], Path(sys.argv[2])
nav_only = "--nav-only" in sys.argv[3:]
cases = [a for a in sys.argv[3:] if a != "--nav-only"] or [
    "zigzag:11", "survey:12", "turns:13", "survey:21", "zigzag:22"]
out.mkdir(parents=True, exist_ok=True)


def run(*args):
    return subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout


def evaluate(log, config=None):
    args = ["evaluate", str(log), "--json", "-q"] + (["-c", str(config)] if config else [])
    return json.loads(run(*args))


def rmse(result):
    r = result["rmse"]
    return r["dS_m"]["aie"], r["dtheta_rad"]["aie"]


def nav_rmse(result):
    r = result["rmse"]
    return r["position_m"]["smooth"], r["heading_deg"]["smooth"]


def inside(result):
    """The truth inside the 95 % regions: smoothed position, forward and smoothed speed."""
    c = result["consistency"]
    return (c["smooth"]["position_inside_95_ellipse"], c["nav"]["speed_inside_95_interval"],
            c["smooth"]["speed_inside_95_interval"])


def nav_oracle(log):
    """Grid over the GPS standard deviation x the speed process noise x the compass standard
    deviation (the other navigation settings at their defaults; the grid holds the defaults
    2.12 m, 0.04 m²/s³ of the kinematic filter, 2°); best of each metric."""
    best = [float("inf"), float("inf")]
    for gps_sd, q_speed, heading_sd in itertools.product(
            [0.7, 1.5, 2.12, 3.5], [1e-3, 1e-2, 0.04, 0.2], [1.0, 2.0, 3.0]):
        config = {"navigation": {"gps_sd_m": gps_sd, "heading_sd_deg": heading_sd,
                                 "process_noise": {"speed": q_speed}}}
        path = out / "nav_oracle.json"
        path.write_text(json.dumps(config))
        position, heading = nav_rmse(evaluate(log, path))
        best = [min(best[0], position), min(best[1], heading)]
    return best


def correlation(result):
    c = result["input_correlation"]
    return c["surge"]["aie"], c["heading"]["aie"]


def oracle(log, defaults, sog_defaults):
    """Grid over the surge measurement, V1 and V2 multiples, Rd and the Rθ scale, both channels
    at once (V2 multiplies the measurement's own default: sog_defaults' with the SOG)."""
    best = [float("inf"), float("inf")]
    for measurement, v1, v2, rd, rt in itertools.product(
            ["gps_difference", "sog"], [1e-3, 1e-2, 1e-1, 1.0, 10.0], [0.1, 1.0, 10.0],
            [1e-3, 1e-1, 10.0, 1e3], [1e-2, 1.0]):
        config = {}
        for channel in ("surge", "heading"):
            d = defaults[channel]
            V1 = [[x * v1 for x in row] for row in d["noise"]["V1"]]
            V2 = d["noise"]["V2"]
            if channel == "surge" and measurement == "sog":
                V2 = sog_defaults["surge"]["noise"]["V2"]
            config[channel] = {"noise": {"V1": V1, "V2": V2 * v2},
                               "aie": {"Rd": rd,
                                       "Rtheta": rt}}
        config["surge"]["measurement"] = measurement
        path = out / "oracle.json"
        path.write_text(json.dumps(config))
        ds, dtheta = rmse(evaluate(log, path))
        best = [min(best[0], ds), min(best[1], dtheta)]
    return best


defaults = json.loads(run("model", "--effective-config"))
# The surge V2 that goes with the SOG measurement, as the command fills it in (its one home).
sog_config = out / "sog_measurement.json"
sog_config.write_text(json.dumps({"surge": {"measurement": "sog"}}))
sog_defaults = json.loads(run("model", "--effective-config", "-c", str(sog_config)))
rows, nav_rows, calibration = [], [], []
for case in cases:
    mission, seed = case.split(":")
    log = out / f"{mission}_{seed}.csv"
    run("simulate", "--mission", mission, "--seed", seed, "-o", str(log))
    tuned = out / f"{mission}_{seed}_tuned.json"
    run("tune", str(log), "-o", str(tuned), "-q")
    default_result, tuned_result = evaluate(log), evaluate(log, tuned)
    calibration.append((case, inside(default_result), inside(tuned_result)))
    nav_rows.append((case, nav_rmse(default_result), nav_rmse(tuned_result), nav_oracle(log)))
    print(case, nav_rows[-1], flush=True)
    if nav_only:
        continue
    rows.append((case, rmse(default_result), rmse(tuned_result),
                 oracle(log, defaults, sog_defaults),
                 correlation(default_result), correlation(tuned_result)))
    print(case, rows[-1], flush=True)

if rows:
    print("| log | ΔS default | ΔS tuned | ΔS oracle | Δθ default | Δθ tuned | Δθ oracle |"
          " corr(û, thrust) default / tuned | corr(û, torque) default / tuned |")
    print("|---|---|---|---|---|---|---|---|---|")
for case, d, t, o, cd, ct in rows:
    print(f"| {case} | {d[0]:.3f} | {t[0]:.3f} | {o[0]:.3f} | {d[1]:.4f} | {t[1]:.4f} | {o[1]:.4f} |"
          f" {cd[0]:.2f} / {ct[0]:.2f} | {cd[1]:.2f} / {ct[1]:.2f} |")
print()
print("| log | position [m] default | tuned | oracle | tuned / oracle | tuned / default |"
      " heading [deg] default | tuned | oracle | tuned / oracle | tuned / default |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for case, d, t, o in nav_rows:
    print(f"| {case} | {d[0]:.3f} | {t[0]:.3f} | {o[0]:.3f} | {t[0] / o[0]:.2f} | {t[0] / d[0]:.2f} |"
          f" {d[1]:.3f} | {t[1]:.3f} | {o[1]:.3f} | {t[1] / o[1]:.2f} | {t[1] / d[1]:.2f} |")
print()
print("Calibration (docs/tuning.md): the truth inside the 95 % regions, default / tuned; the"
      " tuned position must stay >= 0.90")
print("| log | smoothed position | forward speed | smoothed speed |")
print("|---|---|---|---|")
for case, d, t in calibration:
    flag = "" if t[0] >= 0.9 else " **below 0.90**"
    print(f"| {case} | {d[0]:.2f} / {t[0]:.2f}{flag} | {d[1]:.2f} / {t[1]:.2f} |"
          f" {d[2]:.2f} / {t[2]:.2f} |")
