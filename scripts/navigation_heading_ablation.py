#!/usr/bin/env python3
"""Where the forward navigation filter's fast heading error comes from (issue 10): ablations.

The forward filter's heading error (heading_nav_deg against the truth on replay's grid), split
as scripts/navigation_floor.py does into a slow part (centred 60 s running mean of the wrapped
error) and the rest ("fast"), has more fast error than the raw compass on the grid. This script
replays simulated logs with configuration overrides (-c-style JSON given inline) and with
modified logs (a GPS column blanked), and prints per mission the RMS of the total, slow and fast
heading error of the raw compass, the forward filter and the smoother, the fast part on steady
grid steps, and the position RMS of both against the raw fixes (a heading change must not cost
position). Each cell is the mean over seeds of the per-log RMS (the goals' statistic); ratios
are of those means.

Variants are NAME=JSON[@EDIT]: JSON is a configuration (merged over the built-in defaults by
replay's -c), EDIT one of nocog, nosog, nosogcog (blank those columns of every GPS row: the
replay then has no such sample). "default={}" is the built-in configuration.

Also --lag: the forward error's RMS against the truth shifted by a few grid-interpolated
milliseconds, to check that the grid value is the estimate at the grid time (a readout that
lagged would have its minimum at a positive shift on manoeuvring missions).

Usage: scripts/navigation_heading_ablation.py [--jaia-aie PATH] [--seeds 61 ... 80]
           [--missions turns ...] [--variant NAME=JSON[@EDIT] ...] [--lag] [--json OUT]
Development seeds only (61-80): nothing here is to be chosen on the evaluation seeds 101-133.
Needs the Python package jaia_aie, as scripts/navigation_floor.py: run it with
build/python-venv/bin/python.
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

# The decomposition's helpers and constants, as navigation_floor.py defines them (the script's
# own directory is on the module path); it also says so when the package is missing.
from navigation_floor import (MAX_GAP_S, SLOW_WINDOW_S, TURNING_RATE_DEG_S,
                              centred_running_mean, read_estimates, rms, run)

import jaia_aie  # noqa: E402 (after navigation_floor's check that it is installed)

MISSIONS = {"turns": 600, "zigzag": 600, "survey": 600, "straight": 120}
EDITS = {"nocog": ("cog_deg",), "nosog": ("sog_mps",), "nosogcog": ("sog_mps", "cog_deg")}


def read_truth(path):
    """The true heading on every row."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [float(r["time_s"]) for r in rows], [float(r["true_heading_deg"]) for r in rows]


def angle_at(times, values, grid_t):
    """The heading at the grid times by the resampler's rule (jaia_aie.resample: along the
    shorter arc, NaN outside; the later of duplicated times replaces the earlier)."""
    return jaia_aie.resample(times, values, grid_t, "angle_deg", MAX_GAP_S).tolist()


def heading_errors(estimates, truth):
    return jaia_aie.angle_difference_deg(estimates, truth).tolist()


def edit_log(source, target, columns):
    with open(source, newline="") as f, open(target, "w", newline="") as g:
        reader = csv.DictReader(f)
        writer = csv.DictWriter(g, fieldnames=reader.fieldnames, lineterminator="\n")
        writer.writeheader()
        for row in reader:
            for c in columns:
                row[c] = ""
            writer.writerow(row)


def decompose(grid_t, errors, turning):
    slow = centred_running_mean(grid_t, errors, SLOW_WINDOW_S / 2.0)
    fast = [e - s for e, s in zip(errors, slow)]
    return {"total": rms(errors), "slow": rms(slow), "fast": rms(fast),
            "fast_steady": rms([f for f, tu in zip(fast, turning) if not tu])}


def analyse(jaia_aie_command, tmp, mission, seed, name, config, edit, lag):
    log = os.path.join(tmp, f"{mission}_{seed}.csv")
    if not os.path.exists(log):
        run([jaia_aie_command, "simulate", "--mission", mission, "--seed", str(seed), "--duration",
             str(MISSIONS[mission]), "-o", log])
    replay_log = log
    if edit:
        replay_log = os.path.join(tmp, f"{mission}_{seed}_{edit}.csv")
        if not os.path.exists(replay_log):
            edit_log(log, replay_log, EDITS[edit])
    command = [jaia_aie_command, "replay", replay_log, "-o", os.path.join(tmp, "out"), "-q"]
    if config:
        cfg = os.path.join(tmp, f"{name}.json")
        with open(cfg, "w") as f:
            json.dump(config, f)
        command += ["-c", cfg]
    run(command)
    est = read_estimates(os.path.join(tmp, "out", "estimates.csv"))
    with open(os.path.join(tmp, "out", "summary.json")) as f:
        summary = json.load(f)
    truth_t, truth_h = read_truth(log)
    grid_t = est["log_time_s"]
    true_h = angle_at(truth_t, truth_h, grid_t)
    turning = []
    for k in range(len(grid_t)):
        a, b = (k - 1, k) if k else (0, 1)
        turning.append(abs(jaia_aie.angle_difference_deg(true_h[b], true_h[a]) /
                           (grid_t[b] - grid_t[a])) > TURNING_RATE_DEG_S)
    out = {}
    for key in ("meas", "nav", "smooth"):
        errors = heading_errors(est[f"heading_{key}_deg"], true_h)
        out[key] = decompose(grid_t, errors, turning)
    position = summary["truth"]["rmse"]["position_m"]
    out["position"] = {k: position[k] for k in ("meas", "nav", "smooth")}
    out["heading_eval"] = summary["truth"]["rmse"]["heading_deg"]["nav"]
    consistency = summary["truth"]["consistency"]
    out["inside"] = {k: [consistency[k]["heading_inside_95_interval"],
                         consistency[k]["position_inside_95_ellipse"]] for k in ("nav", "smooth")}
    out["heading_nis"] = summary["navigation"]["sensors"]["heading"]["mean_nis"]
    # COG alone, or inside the ground-velocity vector (the default fuses SOG and COG as one)
    sensors = summary["navigation"]["sensors"]
    out["cog_nis"] = sensors["cog"]["mean_nis"]
    if out["cog_nis"] is None:
        out["cog_nis"] = (sensors.get("velocity") or {}).get("mean_nis")
    if lag:
        out["lag"] = {}
        for shift_ms in (-100, -50, -20, -10, 0, 10, 20, 50, 100):
            shifted = angle_at(truth_t, truth_h, [t + shift_ms / 1000.0 for t in grid_t])
            out["lag"][shift_ms] = rms(heading_errors(est["heading_nav_deg"], shifted))
    return out


def mean(values):
    values = [v for v in values if not math.isnan(v)]
    return sum(values) / len(values) if values else math.nan


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jaia-aie", default=os.path.join("build", "release", "apps", "jaia-aie"))
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(61, 81)))
    parser.add_argument("--missions", nargs="+", default=list(MISSIONS))
    parser.add_argument("--variant", action="append", default=[])
    parser.add_argument("--lag", action="store_true")
    parser.add_argument("--json", default="")
    parser.add_argument("--tmp", default="", help="keep the simulated logs here (reused)")
    args = parser.parse_args()
    variants = []
    for v in args.variant or ["default={}"]:
        name, _, rest = v.partition("=")
        spec, _, edit = rest.partition("@")
        if edit and edit not in EDITS:
            sys.exit(f"unknown edit {edit}")
        variants.append((name, json.loads(spec or "{}"), edit))
    tmp_owner = None
    tmp = args.tmp
    if not tmp:
        tmp_owner = tempfile.TemporaryDirectory()
        tmp = tmp_owner.name
    os.makedirs(tmp, exist_ok=True)
    results = {}
    for name, config, edit in variants:
        for mission in args.missions:
            logs = [analyse(args.jaia_aie, tmp, mission, s, name, config, edit, args.lag)
                    for s in args.seeds]
            results[(name, mission)] = logs
    print(f"Seeds {args.seeds[0]}–{args.seeds[-1]} ({len(args.seeds)}); mean over seeds of the "
          "per-log RMS; heading in degrees, fast = error − its centred 60 s mean.\n")
    print("| variant | mission | raw fast | nav total | nav slow | nav fast | nav fast steady | "
          "smooth total | smooth slow | smooth fast | nav / raw | smooth / raw | "
          "pos nav / raw | pos smooth / raw | heading in 95 % nav / smooth | "
          "position in 95 % nav / smooth | compass NIS | COG (or velocity) NIS |")
    print("|" + "---|" * 18)
    for (name, mission), logs in results.items():
        def m(key, part):
            return mean([r[key][part] for r in logs])
        raw_total = m("meas", "total")
        pos_raw = mean([r["position"]["meas"] for r in logs])
        cells = [m("meas", "fast"), m("nav", "total"), m("nav", "slow"), m("nav", "fast"),
                 m("nav", "fast_steady"), m("smooth", "total"), m("smooth", "slow"),
                 m("smooth", "fast"), m("nav", "total") / raw_total,
                 m("smooth", "total") / raw_total,
                 mean([r["position"]["nav"] for r in logs]) / pos_raw,
                 mean([r["position"]["smooth"] for r in logs]) / pos_raw]
        def inside(key, i):
            return mean([r["inside"][key][i] for r in logs if r["inside"][key][i] is not None])
        cells += [f"{inside('nav', 0):.3f} / {inside('smooth', 0):.3f}",
                  f"{inside('nav', 1):.3f} / {inside('smooth', 1):.3f}",
                  mean([r["heading_nis"] or math.nan for r in logs]),
                  mean([r["cog_nis"] or math.nan for r in logs])]
        print(f"| {name} | {mission} | " +
              " | ".join(c if isinstance(c, str) else f"{c:.3g}" for c in cells) + " |")
        check = max(abs(r["nav"]["total"] / r["heading_eval"] - 1.0) for r in logs)
        if check > 1e-6:
            print(f"  (warning: {name} {mission}: heading RMS differs from replay's by {check:.2g})")
    if args.lag:
        print("\nForward heading RMS against the truth at grid time + shift [ms]:\n")
        shifts = list(next(iter(results.values()))[0]["lag"])
        print("| variant | mission | " + " | ".join(str(s) for s in shifts) + " |")
        print("|" + "---|" * (2 + len(shifts)))
        for (name, mission), logs in results.items():
            print(f"| {name} | {mission} | " +
                  " | ".join(f"{mean([r['lag'][s] for r in logs]):.4g}" for s in shifts) + " |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({f"{n}|{mi}": logs for (n, mi), logs in results.items()}, f)


if __name__ == "__main__":
    main()
