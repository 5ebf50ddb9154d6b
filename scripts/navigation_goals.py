#!/usr/bin/env python3
"""The navigation goals table (issue 10, docs/evaluation.md): simulated logs of every mission on
seeds that chose no default (101 102 103 by default; the defaults were derived from data sheets
and the issue's own test simulation, never from these logs), replayed with the default
configuration. RMS errors of the raw sensors, the three increment filters, the navigation filter
and smoother driven by the AIE's inputs (input source "aie") and the generic kinematic filter (input
source "none"), and the ratios the issue sets goals for.

Usage: scripts/navigation_goals.py [--jaia-aie PATH] [--seeds 101 102 103] [-c CONFIG]
(-c: a configuration for the input-driven run instead of the defaults.)
Prints Markdown. Each cell is the mean over seeds of the per-log RMS error.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

MISSIONS = [("turns", 600), ("zigzag", 600), ("survey", 600), ("straight", 120)]
METRICS = [("position_m", "position [m]"), ("heading_deg", "heading [deg]"),
           ("speed_mps", "speed [m/s]"), ("dS_m", "ΔS [m]"), ("dtheta_rad", "Δθ [rad]")]
# The tables' surge measurement is the paper's, named (the default "auto" would take the simulated
# logs' SOG).
PAPER_SURGE = {"measurement": "gps_difference"}
KINEMATIC = {"surge": PAPER_SURGE,
             "navigation": {"input_source": {"surge": "none", "heading": "none"}}}


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
    return result.stdout


def evaluate(jaia_aie, log, config=None):
    command = [jaia_aie, "evaluate", log, "--json", "--quiet"]
    if config:
        command += ["-c", config]
    return json.loads(run(command))


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def cell(value):
    return "–" if value is None else f"{value:.3g}"


def ratio(a, b):
    return None if a is None or b in (None, 0) else a / b


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jaia-aie", default=os.path.join("build", "release", "apps", "jaia-aie"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument("-c", "--config", default="")
    args = parser.parse_args()
    rows = []
    consistency = []
    with tempfile.TemporaryDirectory() as tmp:
        kinematic = os.path.join(tmp, "kinematic.json")
        with open(kinematic, "w") as f:
            json.dump(KINEMATIC, f)
        # The AIE-driven run: the inputs from the AIE (no longer the default, which is "none").
        driven_config = args.config or os.path.join(tmp, "aie_driven.json")
        if not args.config:
            with open(driven_config, "w") as f:
                json.dump({"surge": PAPER_SURGE,
                           "navigation": {"input_source": {"surge": "aie", "heading": "aie"}}}, f)
        for mission, duration in MISSIONS:
            driven, generic = [], []
            for seed in args.seeds:
                log = os.path.join(tmp, f"{mission}_{seed}.csv")
                run([args.jaia_aie, "simulate", "--mission", mission, "--seed", str(seed),
                     "--duration", str(duration), "-o", log])
                driven.append(evaluate(args.jaia_aie, log, driven_config))
                generic.append(evaluate(args.jaia_aie, log, kinematic))
            for key, label in METRICS:
                def m(results, estimator):
                    return mean([r["rmse"][key].get(estimator) for r in results])
                cells = {e: m(driven, e) for e in ["meas", "kf", "aie", "augkf", "nav", "smooth"]}
                cells["nav_kin"] = m(generic, "nav")
                cells["smooth_kin"] = m(generic, "smooth")
                rows.append((mission, label, key, cells))
            def inside(results, estimator):
                return mean([r["consistency"][estimator]["position_inside_95_ellipse"]
                             for r in results])
            consistency.append((mission, inside(driven, "smooth"), inside(driven, "nav"),
                                inside(generic, "smooth"), inside(generic, "nav")))
    print(f"Seeds {' '.join(map(str, args.seeds))}; surge measurement gps_difference; mean RMS "
          "error over the seeds. nav/smooth: forward filter and RTS smoother driven by the AIE's "
          "inputs (input source \"aie\"); kin.: the generic kinematic filter (input source \"none\").\n")
    print("| mission | error | raw | KF | AIE | augKF | nav | smooth | nav kin. | smooth kin. | "
          "smooth / raw | nav / raw | smooth kin. / raw | nav kin. / raw |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for mission, label, key, c in rows:
        raw = c["meas"]
        if key in ("dS_m", "dtheta_rad"):  # the goal compares with the best increment filter
            raw = min(v for v in (c["kf"], c["aie"], c["augkf"]) if v is not None)
        values = [c[e] for e in ["meas", "kf", "aie", "augkf", "nav", "smooth", "nav_kin",
                                 "smooth_kin"]]
        ratios = [ratio(c["smooth"], raw), ratio(c["nav"], raw), ratio(c["smooth_kin"], raw),
                  ratio(c["nav_kin"], raw)]
        print(f"| {mission} | {label} | " + " | ".join(cell(v) for v in values) + " | " +
              " | ".join(cell(v) for v in ratios) + " |")
    print("\n(ΔS and Δθ rows: the ratios are to the best increment filter, as the goal says; "
          "speed has no raw measurement.)\n")
    print("Fraction of the grid times at which the truth lies inside the 95 % position "
          "ellipse (mean over the seeds; goal 0.90–0.99):\n")
    print("| mission | smooth (AIE-driven) | nav (AIE-driven) | smooth kin. | nav kin. |")
    print("|---|---|---|---|---|")
    for mission, *fractions in consistency:
        print(f"| {mission} | " + " | ".join(cell(f) for f in fractions) + " |")


if __name__ == "__main__":
    main()
