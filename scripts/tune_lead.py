#!/usr/bin/env python3
"""docs/tuning.md, "The AIE's lead": tune's AIE objective scored one step ahead (`--lead 1`)
against another lead (default: tune's own default), on simulated logs with ground truth and, when
../shared/realdata is there, on the BlueBoat's runs with their commands.

    scripts/tune_lead.py BUILD/apps/jaia-aie OUTDIR [--lead L] [mission:seed ...]

Simulated: the AIE's RMS errors of ΔS and Δθ against the truth and the Pearson correlation of its
û with the true thrust and torque (`evaluate --json`), after `tune --channels surge,heading`.
BlueBoat: the correlation of the AIE's inputs with the throttle and the rudder after `tune`
(`evaluate --withhold`, as scripts/real_logs.py). Prints Markdown."""
import json
import math
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
args = sys.argv[1:]
lead = None
if "--lead" in args:
    i = args.index("--lead")
    lead = args[i + 1]
    del args[i:i + 2]
exe, out = args[0], Path(args[1])
cases = args[2:] or [f"{m}:{s}" for m in ("turns", "zigzag", "survey")
                     for s in (301, 302, 303, 304, 305, 401, 402, 403, 404, 405)]
out.mkdir(parents=True, exist_ok=True)
variants = [("1", ["--lead", "1"]), (lead or "default", ["--lead", lead] if lead else [])]


def run(*a):
    return subprocess.run([exe, *map(str, a)], check=True, capture_output=True, text=True).stdout


def tuned(log, name, flags, *extra):
    config = out / f"{log.stem}_lead_{name}.json"
    run("tune", log, "-o", config, "-q", *flags, *extra)
    return config


def ratio_counts(rows, key, larger_is_worse):
    """How many cases the second variant made more than 10 % worse / better (0.02 for a corr.)."""
    worse = better = 0
    for a, b in rows:
        if larger_is_worse:
            worse += b[key] > 1.1 * a[key]
            better += b[key] < a[key] / 1.1
        else:
            worse += b[key] < a[key] - 0.02
            better += b[key] > a[key] + 0.02
    return worse, better


rows = []
print(f"| log | ΔS [m] lead 1 / {variants[1][0]} | Δθ [rad] | corr(û, thrust) | corr(û, torque) |")
print("|---|---|---|---|---|")
for case in cases:
    mission, seed = case.split(":")
    log = out / f"{mission}_{seed}.csv"
    run("simulate", "--mission", mission, "--seed", seed, "-o", log)
    pair = []
    for name, flags in variants:
        r = json.loads(run("evaluate", log, "--json", "-q", "-c",
                           tuned(log, name, flags, "--channels", "surge,heading")))
        pair.append({"dS": r["rmse"]["dS_m"]["aie"], "dth": r["rmse"]["dtheta_rad"]["aie"],
                     "cS": r["input_correlation"]["surge"]["aie"],
                     "cH": r["input_correlation"]["heading"]["aie"]})
    rows.append(pair)
    a, b = pair
    print(f"| {case} | {a['dS']:.4f} / {b['dS']:.4f} | {a['dth']:.4f} / {b['dth']:.4f} "
          f"| {a['cS']:.2f} / {b['cS']:.2f} | {a['cH']:.2f} / {b['cH']:.2f} |", flush=True)
cells = []
for key, larger_is_worse in (("dS", True), ("dth", True), ("cS", False), ("cH", False)):
    worse, better = ratio_counts(rows, key, larger_is_worse)
    spread = (f"geometric mean ratio {math.exp(statistics.fmean(math.log(b[key] / a[key]) for a, b in rows)):.3f}"
              if larger_is_worse else
              f"mean difference {statistics.fmean(b[key] - a[key] for a, b in rows):+.3f}")
    cells.append(f"{statistics.median(a[key] for a, _ in rows):.4g} / "
                 f"{statistics.median(b[key] for _, b in rows):.4g}; {spread}; "
                 f"{worse} worse, {better} better")
print(f"| median of {len(rows)}; worse / better: by 10 % (RMS) or 0.02 (corr.) | "
      + " | ".join(cells) + " |")

blueboat = sorted((ROOT.parent / "shared/realdata/blueboat").glob("blueboat_*.csv"))
if not blueboat:
    print("\n../shared/realdata is absent: no BlueBoat rows.")
    sys.exit(0)
print(f"\n| BlueBoat run | surge↔throttle lead 1 / {variants[1][0]} | heading↔rudder |")
print("|---|---|---|")
medians = {name: ([], []) for name, _ in variants}
for log in blueboat:
    cells = []
    for name, flags in variants:
        r = json.loads(run("evaluate", log, "--withhold", "--withhold-blocks", "5", "30", "--json",
                           "-q", "-c", tuned(log, name, flags)))
        c = r["command_correlation"]
        cells.append((c["surge_vs_throttle"]["aie"], c["heading_vs_rudder"]["aie"]))
        medians[name][0].append(cells[-1][0])
        medians[name][1].append(cells[-1][1])
    print(f"| {log.name} | {cells[0][0]:.2f} / {cells[1][0]:.2f} "
          f"| {cells[0][1]:.2f} / {cells[1][1]:.2f} |", flush=True)
(s1, h1), (s2, h2) = (medians[name] for name, _ in variants)
print(f"| median | {statistics.median(s1):.2f} / {statistics.median(s2):.2f} "
      f"| {statistics.median(h1):.2f} / {statistics.median(h2):.2f} |")
