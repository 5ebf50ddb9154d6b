#!/usr/bin/env python3
"""docs/algorithm.md §2, `surge.measurement` "auto": the paper filters' path increments ΔS on the
RTK USV of ../shared/realdata/ (not part of the repository), by surge measurement.

    scripts/surge_measurements.py [--jaia-aie build/release/apps/jaia-aie] [--realdata DIR]

For each RTK USV run, its consumer-grade copy and the log as logged are replayed with
`surge.measurement` "gps_difference" and "sog" (the built-in configuration otherwise). Each
filter's ΔS (estimates.csv: the measurement's, the KF's, the AIE's and the augmented KF's) is
compared with the truth's distance per step (its positions interpolated at the grid times, the
grid's rule) after the first 30 s: the RMS difference, in metres, and the truth's own RMS. Prints
Markdown. Exits 0 with a notice when the folder is absent (a fresh clone has no ../shared).
Needs the Python package jaia_aie: run it with build/python-venv/bin/python."""
import argparse
import csv
import json
import math
import sys
import tempfile
from pathlib import Path

import real_logs  # this folder: the truth's reader and the grid's rule for it

ROOT = Path(__file__).resolve().parent.parent
MEASUREMENTS = ("gps_difference", "sog")
FILTERS = ("meas", "kf", "aie", "augkf")


def replay(exe, log, measurement, tmp):
    config = Path(tmp) / f"{measurement}.json"
    config.write_text(json.dumps({"surge": {"measurement": measurement}}))
    out = Path(tmp) / f"{log.stem}_{measurement}"
    code, _, err = real_logs.run(exe, "replay", log, "-o", out, "-c", config, "-q")
    if code != 0:
        sys.exit(f"{log}: {real_logs.failure(code, err)}")
    with open(out / "estimates.csv", newline="") as f:
        return list(csv.DictReader(f))


def cell(row, name):
    text = row[name]
    return float(text) if text != "" else math.nan


def truth_distances(rows, truth):
    """The truth's distance over each grid step (NaN at the first and where it is missing)."""
    times = [cell(r, "log_time_s") % real_logs.DAY_S for r in rows]
    positions = real_logs.truth_positions_at(truth, times)
    out = [math.nan]
    for a, b in zip(positions, positions[1:]):
        if math.isnan(a[0]) or math.isnan(b[0]):
            out.append(math.nan)
            continue
        north, east = real_logs.jaia_aie.TangentPlane(a[0], a[1]).forward(b[0], b[1])
        out.append(math.hypot(north, east))
    return out


def errors(rows, distances):
    """RMS of each filter's ΔS less the truth's distance, after the first 30 s."""
    out = {}
    for name in FILTERS:
        diffs = [cell(r, f"dS_{name}_m") - d for r, d in zip(rows, distances)
                 if cell(r, "t_s") > real_logs.SETTLE_S]
        out[name] = real_logs.rms([x for x in diffs if not math.isnan(x)])
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    args = p.parse_args()
    folder = args.realdata / "rtk-usv"
    if not folder.is_dir():
        print(f"{folder}: not here (a fresh clone has no ../shared): skipped")
        return 0
    if real_logs.jaia_aie is None:
        sys.exit(real_logs.MISSING_PACKAGE)
    print("| log | truth ΔS RMS [m] | " + " | ".join(
        f"{f} {m} [m]" for f in FILTERS[1:] for m in MEASUREMENTS) + " |")
    print("|---|---|" + "---|" * (2 * (len(FILTERS) - 1)))
    with tempfile.TemporaryDirectory() as tmp:
        for truth_path in sorted(folder.glob("*_truth.csv")):
            stamp = truth_path.name.removesuffix("_truth.csv")
            truth = real_logs.read_truth(truth_path)
            for log in (folder / f"{stamp}_consumer.nmea", folder / f"{stamp}.nmea"):
                results, reference = {}, None
                for measurement in MEASUREMENTS:
                    rows = replay(args.jaia_aie, log, measurement, tmp)
                    distances = truth_distances(rows, truth)
                    results[measurement] = errors(rows, distances)
                    late = [d for r, d in zip(rows, distances)
                            if cell(r, "t_s") > real_logs.SETTLE_S and not math.isnan(d)]
                    reference = real_logs.rms(late)
                cells = [real_logs.fmt(results[m][f], 3) for f in FILTERS[1:] for m in MEASUREMENTS]
                print(f"| {log.name} | {real_logs.fmt(reference, 3)} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
