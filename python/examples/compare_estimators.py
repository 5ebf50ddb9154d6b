#!/usr/bin/env python3
"""The notebook example of docs/python.md as a script: replay a shipped log, plot the surge
increments and inputs of the three estimators against the simulator's truth, and tabulate their
errors.

    build/python-venv/bin/python python/examples/compare_estimators.py [OUT.png]

OUT.png defaults to out/compare_estimators.png in the repository (out/ is not tracked).
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import jaia_aie  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
LOG = ROOT / "data" / "lake_turns.csv"
out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "compare_estimators.png"
# One colour per estimator in every panel.
COLOURS = {"aie": "C0", "kf": "C1", "augkf": "C2"}
LABELS = {"aie": "AIE", "kf": "KF (nominal input)", "augkf": "augmented KF"}

# 1. Replay: a DataFrame with the columns of estimates.csv, and summary.json as a dict.
estimates, summary = jaia_aie.replay(LOG)
print(estimates[["t_s", "dS_meas_m", "dS_aie_m", "u_surge_aie", "u_surge_augkf"]].describe())

# 2. The truth the simulated log carries: the distance travelled in each grid step is the
# integral of the true speed (trapezoids over the log's rows), differenced at the grid times.
log = pd.read_csv(LOG)
truth = log.dropna(subset=["true_speed_mps"])
travelled = np.concatenate(([0.0], np.cumsum(np.diff(truth.time_s) * 0.5 *
                                             (truth.true_speed_mps.values[1:] +
                                              truth.true_speed_mps.values[:-1]))))
at_grid = np.interp(estimates.log_time_s, truth.time_s, travelled)
estimates["dS_true_m"] = np.concatenate(([np.nan], np.diff(at_grid)))

# 3. Plot the surge channel: measured, filtered and true increments, and the estimated inputs
# with the true thrust on a second axis.
fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
window = estimates[(estimates.t_s > 100) & (estimates.t_s < 250)]
top.plot(window.t_s, window.dS_meas_m, ".", ms=3, color="0.6", label="measured")
for name in ("aie", "kf", "augkf"):
    top.plot(window.t_s, window[f"dS_{name}_m"], color=COLOURS[name], label=LABELS[name])
top.plot(window.t_s, window.dS_true_m, color="black", lw=1.2, ls="--", label="truth")
top.set_ylabel("ΔS [m per step]")
top.legend(loc="lower right", fontsize="small")
for name in ("aie", "augkf"):
    bottom.plot(window.t_s, window[f"u_surge_{name}"], color=COLOURS[name],
                label=f"{LABELS[name]} û")
bottom.set_xlabel("t [s]")
bottom.set_ylabel("estimated surge input")
thrust = bottom.twinx()
shown = truth[(truth.time_s >= window.log_time_s.min()) & (truth.time_s <= window.log_time_s.max())]
thrust.plot(shown.time_s - estimates.log_time_s.iloc[0] + estimates.t_s.iloc[0],
            shown.true_thrust_n, color="black", lw=1.0, ls="--", label="true thrust")
thrust.set_ylabel("true thrust [N]")
lines = bottom.get_legend_handles_labels()
more = thrust.get_legend_handles_labels()
bottom.legend(lines[0] + more[0], lines[1] + more[1], loc="lower right", fontsize="small")
fig.tight_layout()
out.parent.mkdir(parents=True, exist_ok=True)
fig.savefig(out, dpi=100)
print(f"wrote {out}")

# 4. Compare the estimators against the simulator's ground truth.
errors = jaia_aie.evaluate(LOG, warnings=False)
for metric, by_estimator in errors["rmse"].items():
    print(f"{metric:12s}", "  ".join(f"{e}={v:.4g}" for e, v in by_estimator.items()))
