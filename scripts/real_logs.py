#!/usr/bin/env python3
"""docs/evaluation.md, "Real logs": the figures on the real logs in ../shared/realdata/ (not part
of the repository; see its README), regenerated with the CLI.

    scripts/real_logs.py [--jaia-aie build/release/apps/jaia-aie] [--realdata DIR] [--out DIR]
                         [--config FILE] [--heading-only]

For each BlueBoat run (native CSV with throttle_pct and rudder_pct) and each RTK USV log (NMEA
0183, read once the tool reads NMEA; listed as not read before), with the built-in
configuration and after `jaia-aie tune` on that run: `jaia-aie evaluate --withhold` (GPS fixes
hidden 5 s in every 30 s; the forward filter's, the smoother's and the straight line's RMS
error against them, the share inside the 95 % ellipse) and the correlation of each input
estimate with its command. Then, for each consumer-grade copy of an RTK USV run, the heading
against its RTK truth (`<stamp>_truth.csv`: HDT + the dual-antenna offset) after the first 30 s:
the raw compass's, the forward filter's and the smoother's RMS error (over the whole run, and
under way: where the truth's own speed over ground exceeds 0.8 m/s), the largest excursion, the
share of grid times with the truth inside the 95 % interval (±1.96 σ), the compass's slow
error alone (the RMS of its 10 s means: what no smoother of this compass removes), the
smoothed error under way split into its 10 s means and the rest, and the median smoothed speed
through the water (what the sway noise spoiled on drifting runs), and a line of how many copies
meet each of the issue's goals; and for each RTK log as
logged, its GPS and velocity rejections (summary.json). --config FILE is given to every command
(an option measured against the defaults: "defaults" then means the built-in configuration plus
FILE; tune starts from it). Prints Markdown. Exits 0 with a notice when the folder is absent (a fresh clone has no ../shared).
Needs the Python package jaia_aie (the grid rule, the tangent plane and the angle difference):
run it with build/python-venv/bin/python."""
import argparse
import bisect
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

    import navigation_floor  # its oracle (this folder; it needs the package too)
except ImportError as error:  # said in main(), after the skip without ../shared
    jaia_aie, MISSING_PACKAGE = None, (
        f"{sys.argv[0]} needs the Python package jaia_aie ({error}): run it with "
        "build/python-venv/bin/python after scripts/python_test.sh (docs/python.md)")

ROOT = Path(__file__).resolve().parent.parent
# 5 s hidden in every 30 s: the BlueBoat's shortest runs (45 s) get a block.
BLOCKS = ("5", "30")


def run(exe, *args):
    done = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr.strip().splitlines()


def failure(code, err):
    """What a failed command said last (its exit status if nothing)."""
    return err[-1] if err else f"exit {code}"


CONFIG = []  # ["-c", FILE] with --config: given to every command


def withheld(exe, log, config=None):
    args = ["evaluate", log, "--withhold", "--withhold-blocks", *BLOCKS, "--json", "-q", *CONFIG]
    args += ["-c", config] if config else []
    code, out, err = run(exe, *args)
    return json.loads(out) if code == 0 else failure(code, err)


SETTLE_S = 30.0  # the goals start after the first 30 s (the filter's start-up)
SLOW_WINDOW_S = 10.0
UNDER_WAY_MPS = 0.8  # the data set's README: under way above 0.8 m/s
MIN_UNDER_WAY_STEPS = 110  # a minute of grid steps: fewer say nothing of the heading under way
DAY_S = 86400.0
TRUTH_MAX_GAP_S = 1.0  # the truth's 5 Hz samples are interpolated across at most this
FIX_TIME_TOLERANCE_S = 1e-3  # a fix's row in navigation_samples.csv (times printed to 1 µs)


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else None


def read_truth(path):
    """(time of day [s], heading [deg], latitude [deg], longitude [deg]) in time order."""
    with open(path, newline="") as f:
        rows = [(float(r["time_of_day_s"]), float(r["heading_deg"]), float(r["lat_deg"]),
                 float(r["lon_deg"])) for r in csv.DictReader(f)]
    return sorted(rows)


def truth_at(truth, times_of_day):
    """The truth heading at each time of day by the grid's rule (jaia_aie.resample: linear
    between its 5 Hz samples the short way round, NaN outside them or across a gap over 1 s).
    The times are sorted for it (a run across midnight is out of order) and put back."""
    order = sorted(range(len(times_of_day)), key=times_of_day.__getitem__)
    headings = jaia_aie.resample([r[0] for r in truth], [r[1] for r in truth],
                                 [times_of_day[i] for i in order], "angle_deg", TRUTH_MAX_GAP_S)
    out = [math.nan] * len(order)
    for i, h in zip(order, headings.tolist()):
        out[i] = h
    return out


def truth_positions_at(truth, times_of_day):
    """The truth's (lat, lon) at each time of day by the grid's rule (linear, NaN outside its
    samples or across a gap over 1 s); sorted for it and put back, as truth_at."""
    order = sorted(range(len(times_of_day)), key=times_of_day.__getitem__)
    grid = [times_of_day[i] for i in order]
    lat = jaia_aie.resample([r[0] for r in truth], [r[2] for r in truth], grid, "linear",
                            TRUTH_MAX_GAP_S)
    lon = jaia_aie.resample([r[0] for r in truth], [r[3] for r in truth], grid, "linear",
                            TRUTH_MAX_GAP_S)
    out = [(math.nan, math.nan)] * len(order)
    for i, a, b in zip(order, lat.tolist(), lon.tolist()):
        out[i] = (a, b)
    return out


def truth_speeds(true_positions, times, half_window=2):
    """The truth's speed over ground [m/s] at each grid time: its centred difference over
    ±`half_window` grid steps (±1.1 s), NaN at the ends and where the truth is missing. "Under
    way" is this above 0.8 m/s, a property of the run, whatever filter is measured."""
    out = [math.nan] * len(times)
    for i in range(half_window, len(times) - half_window):
        a, b = true_positions[i - half_window], true_positions[i + half_window]
        if math.isnan(a[0]) or math.isnan(b[0]):
            continue
        north, east = jaia_aie.TangentPlane(a[0], a[1]).forward(b[0], b[1])
        out[i] = math.hypot(north, east) / (times[i + half_window] - times[i - half_window])
    return out


def position_error(lat, lon, true):
    """(north, east) [m] of (lat, lon) from the truth's, in the plane tangent at the truth (the
    library's, as replay's tracks)."""
    return jaia_aie.TangentPlane(true[0], true[1]).forward(lat, lon)


def oracle_floor(fix_errors):
    """The smoothed position error of navigation_floor.py's oracle on these fix errors: it is
    given the true path's shape and the consumer copies' fix error model (the data set's README:
    white 1.49 m + Gauss–Markov 1.5 m, 120 s per axis, the simulator's), so no filter of these
    fixes can expect to do better; what is left is the run mean of the correlated error."""
    oracle = navigation_floor.OffsetOracle()
    for t, errors in fix_errors:
        oracle.add(t, list(errors))
    return math.hypot(*(x[0] for x in oracle.state)) if oracle.started else math.nan


def heading_vs_truth(exe, log, truth_path, out):
    """The heading figures of one consumer copy (module docstring), or an error text."""
    replay_dir = out / f"{log.stem}_replay"
    code, _, err = run(exe, "replay", log, "-o", replay_dir, "-q", *CONFIG)
    if code != 0:
        return failure(code, err)
    with open(replay_dir / "estimates.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    truth_rows = read_truth(truth_path)
    times_of_day = [float(r["log_time_s"]) % DAY_S for r in rows]
    truth = truth_at(truth_rows, times_of_day)
    true_positions = truth_positions_at(truth_rows, times_of_day)
    true_speeds = truth_speeds(true_positions, [float(r["t_s"]) for r in rows])
    errors = {"meas": [], "nav": [], "smooth": []}
    errors_under_way = {k: [] for k in errors}
    inside = {"nav": 0, "smooth": 0}
    slow, window, under_way, start, window_start = [], [], 0, None, None
    slow_under_way, window_under_way, window_under_way_start = [], [], None
    # The smoothed error under way split the same way: its 10 s means and what is left.
    smooth_slow_under_way, smooth_fast_under_way = [], []
    speeds = []
    position = {"meas": [], "nav": [], "smooth": []}
    fix_errors = []
    for r, true_heading, true_position, true_speed in zip(rows, truth, true_positions,
                                                          true_speeds):
        t = float(r["t_s"])
        start = t if start is None else start
        if t - start < SETTLE_S or math.isnan(true_heading):
            continue
        e = {k: jaia_aie.angle_difference_deg(float(r[f"heading_{k}_deg"]), true_heading)
             for k in errors}
        for k in errors:
            errors[k].append(e[k])
        for k in inside:
            inside[k] += abs(e[k]) <= 1.959964 * float(r[f"sd_heading_{k}_deg"])
        if true_speed > UNDER_WAY_MPS:
            under_way += 1
            for k in errors:
                errors_under_way[k].append(e[k])
            # The same 10 s means over runs of grid times under way (a window ends with its run).
            window_under_way_start = t if window_under_way_start is None else window_under_way_start
            window_under_way.append((e["meas"], e["smooth"]))
            if t - window_under_way_start >= SLOW_WINDOW_S:
                meas, smooth = zip(*window_under_way)
                slow_under_way.append(sum(meas) / len(meas))
                smooth_mean = sum(smooth) / len(smooth)
                smooth_slow_under_way.append(smooth_mean)
                smooth_fast_under_way.extend(v - smooth_mean for v in smooth)
                window_under_way, window_under_way_start = [], None
        else:
            window_under_way, window_under_way_start = [], None
        speeds.append(float(r["speed_smooth_mps"]))
        if not math.isnan(true_position[0]) and r["lat_meas_deg"]:
            for k in position:
                north, east = position_error(float(r[f"lat_{k}_deg"]), float(r[f"lon_{k}_deg"]),
                                             true_position)
                position[k].append(math.hypot(north, east))
                if k == "meas":
                    fix_errors.append((float(r["log_time_s"]), (north, east)))
        window_start = t if window_start is None else window_start
        window.append(e["meas"])
        if t - window_start >= SLOW_WINDOW_S:
            slow.append(sum(window) / len(window))
            window, window_start = [], None
    n = len(errors["meas"])
    if n == 0:
        return "no grid time inside the truth"
    raw = rms(errors["meas"])
    result = {"raw": raw, "slow": rms(slow) / raw, "under_way": under_way / n,
              "speed_median": statistics.median(speeds), "fixes": rms(position["meas"])}
    for k in ("nav", "smooth"):
        result[f"{k}_position"] = rms(position[k]) / result["fixes"]
    result["oracle_position"] = oracle_floor(fix_errors) / result["fixes"]
    # The goal's own measure: under way only, against the raw compass over the same times.
    enough = len(errors_under_way["meas"]) >= MIN_UNDER_WAY_STEPS
    for k in ("nav", "smooth"):
        result[f"{k}_under_way"] = (rms(errors_under_way[k]) / rms(errors_under_way["meas"])
                                    if enough else None)
    result["slow_under_way"] = (rms(slow_under_way) / rms(errors_under_way["meas"])
                                if enough and slow_under_way else None)
    result["smooth_split_under_way"] = (
        (rms(smooth_slow_under_way) / rms(errors_under_way["meas"]),
         rms(smooth_fast_under_way) / rms(errors_under_way["meas"]))
        if enough and smooth_slow_under_way else None)
    for k in ("nav", "smooth"):
        result[k] = rms(errors[k]) / raw
        result[f"{k}_max"] = max(abs(v) for v in errors[k])
        result[f"{k}_inside"] = inside[k] / n
    return result


def print_heading_table(rows):
    print("\nHeading of the consumer-grade copies against the RTK truth, after the first "
          f"{SETTLE_S:.0f} s (defaults; forward / smoothed as ratios to the raw compass's RMS; "
          "max: the largest error; inside: truth inside the 95 % interval; slow alone: the "
          "compass's 10 s means' RMS over its RMS (in brackets: under way, its 10 s means "
          "within runs under way over its RMS there); smoothed slow / fast: under way, the "
          "smoothed error's 10 s means (the same windows) and what is left of it, as ratios to "
          "the raw compass's RMS there; under way: smoothed speed over "
          f"{UNDER_WAY_MPS} m/s, and the ratios over those times alone (– under a minute of "
          "them); U: the median smoothed speed through the water; position: the RMS "
          "distance from the RTK truth, the raw fixes' (on the grid) and forward / smoothed as "
          "ratios to it; oracle: navigation_floor.py's smoothed floor, the same ratio):\n")
    print_table(["under way", "raw compass [°]", "forward / smoothed",
                 "under way: forward / smoothed", "max forward / smoothed [°]",
                 "inside 95 % forward / smoothed", "slow alone", "smoothed slow / fast",
                 "U [m/s]", "raw fixes [m]", "position forward / smoothed", "oracle"], rows,
                lambda h: [
        f"{h['under_way']:.0%}", f"{h['raw']:.2f}", f"{h['nav']:.2f} / {h['smooth']:.2f}",
        f"{fmt(h['nav_under_way'])} / {fmt(h['smooth_under_way'])}",
        f"{h['nav_max']:.1f} / {h['smooth_max']:.1f}",
        f"{h['nav_inside']:.2f} / {h['smooth_inside']:.2f}",
        f"{h['slow']:.2f}" + (f" ({h['slow_under_way']:.2f})" if h["slow_under_way"] else ""),
        " / ".join(f"{v:.2f}" for v in h["smooth_split_under_way"])
        if h["smooth_split_under_way"] else "– / –",
        f"{h['speed_median']:.2f}", f"{h['fixes']:.2f}",
        f"{h['nav_position']:.2f} / {h['smooth_position']:.2f}", f"{h['oracle_position']:.2f}"])


def print_goal_summary(rows):
    """How many copies meet each of the issue's goals on them (docs/evaluation.md)."""
    results = [r for _, r in rows if not isinstance(r, str)]
    if not results:
        return
    under_way = [r for r in results if r["nav_under_way"] is not None]

    def met(rows_, test):
        return f"{sum(1 for r in rows_ if test(r))} of {len(rows_)}"

    def smoothed_heading_met(r):  # the goal's exception: the compass's slow error alone
        return r["smooth_under_way"] <= max(0.8, r["slow_under_way"] or 0.0)

    copies = f"{len(results)} cop{'y' if len(results) == 1 else 'ies'}"
    print(f"\nGoals over {copies}: position forward ≤ 0.8× on "
          f"{met(results, lambda r: r['nav_position'] <= 0.8)}, smoothed ≤ 0.5× on "
          f"{met(results, lambda r: r['smooth_position'] <= 0.5)} (the oracle ≤ 0.5× on "
          f"{met(results, lambda r: r['oracle_position'] <= 0.5)}); under way, heading forward "
          f"≤ 1.0× on {met(under_way, lambda r: r['nav_under_way'] <= 1.0)} and smoothed ≤ 0.8× "
          "(or ≤ the compass's slow error alone where that exceeds 0.8×) on "
          f"{met(under_way, smoothed_heading_met)}; "
          "largest heading error after the first "
          f"{SETTLE_S:.0f} s {max(max(r['nav_max'], r['smooth_max']) for r in results):.1f}° "
          "(goal ≤ 10°); the truth inside the smoother's 95 % interval ≥ 0.95 of the time on "
          f"{met(results, lambda r: r['smooth_inside'] >= 0.95)}.")


def print_table(columns, rows, cells):
    """A Markdown table of (log name, result) rows: cells(result) after the name, or, for a
    result that is an error text, "not measured" and the text."""
    print("| " + " | ".join(["log", *columns]) + " |")
    print("|" + "---|" * (len(columns) + 1))
    for name, result in rows:
        shown = ([f"not measured: {result}"] + [""] * (len(columns) - 1)
                 if isinstance(result, str) else cells(result))
        print("| " + " | ".join([name, *shown]) + " |")


def rejections(exe, log, out):
    """One replay of an RTK log with the defaults: its GPS and velocity rejections and resets
    (summary.json), and the forward and smoothed tracks' RMS distance from the fixes at the
    fixes' own times after the first 30 s (navigation_samples.csv against `jaia-aie convert`'s
    fixes): the goal that an undegraded RTK run keeps its centimetres."""
    replay_dir = out / f"{log.stem}_rejections"
    code, _, err = run(exe, "replay", log, "--every-sample", "-o", replay_dir, "-q", *CONFIG)
    if code != 0:
        return failure(code, err)
    converted = out / f"{log.stem}_converted.csv"
    code, _, err = run(exe, "convert", log, "-o", converted, "-q", *CONFIG)
    if code != 0:
        return failure(code, err)
    with open(replay_dir / "summary.json") as f:
        result = dict(json.load(f)["navigation"]["sensors"])
    result["from_fixes"] = distance_from_fixes(replay_dir / "navigation_samples.csv", converted)
    return result


def distance_from_fixes(samples_path, converted_path):
    """{"nav": m, "smooth": m}: RMS distance of each track from the fixes at their times."""
    with open(samples_path, newline="") as f:
        samples = list(csv.DictReader(f))
    times = [float(r["log_time_s"]) for r in samples]
    with open(converted_path, newline="") as f:
        fixes = [(int(r["time_us"]) * 1e-6, float(r["lat_deg"]), float(r["lon_deg"]))
                 for r in csv.DictReader(f) if r["lat_deg"] not in ("", "nan")]
    distances = {"nav": [], "smooth": []}
    for t, lat, lon in fixes:
        if t - fixes[0][0] < SETTLE_S:
            continue
        i = bisect.bisect_right(times, t + FIX_TIME_TOLERANCE_S) - 1  # the last row at t
        if i < 0 or abs(times[i] - t) > FIX_TIME_TOLERANCE_S:
            continue
        for k in distances:
            north, east = position_error(float(samples[i][f"lat_{k}_deg"]),
                                         float(samples[i][f"lon_{k}_deg"]), (lat, lon))
            distances[k].append(math.hypot(north, east))
    return {k: rms(v) for k, v in distances.items()}


def print_rejection_table(rows):
    print("\nThe RTK logs as logged (defaults): fixes and ground-velocity vectors rejected by the "
          "gate, GPS resets, and the forward and smoothed tracks' RMS distance from the fixes at "
          f"the fixes' times after the first {SETTLE_S:.0f} s:\n")
    print_table(["GPS fused", "GPS rejected", "GPS resets", "velocity rejected",
                 "from the fixes: forward / smoothed [m]"], rows, lambda r: [
        str(r["gps"]["fused"]), str(r["gps"]["rejected"]), str(r["gps"]["reset"]),
        str(r["velocity"]["rejected"]),
        f"{fmt(r['from_fixes']['nav'], 3)} / {fmt(r['from_fixes']['smooth'], 3)}"])


def fmt(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


def corr(result, name, estimator):
    return result["command_correlation"].get(name, {}).get(estimator)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    p.add_argument("--out", type=Path, help="keep the tuned configurations here")
    p.add_argument("--heading-only", action="store_true",
                   help="only the consumer copies' heading against the RTK truth")
    p.add_argument("--config", type=Path, help="a configuration given to every command")
    a = p.parse_args()
    if a.config:
        CONFIG.extend(["-c", str(a.config)])
    if not a.realdata.is_dir():
        print(f"real_logs.py: {a.realdata} is absent: nothing to measure (skipped)")
        return 0
    if jaia_aie is None:
        sys.exit(MISSING_PACKAGE)
    out = a.out or Path(tempfile.mkdtemp(prefix="jaia-aie-real-"))
    out.mkdir(parents=True, exist_ok=True)
    headings = [(c.name, heading_vs_truth(a.jaia_aie, c, c.with_name(
        c.name.replace("_consumer.nmea", "_truth.csv")), out))
        for c in sorted((a.realdata / "rtk-usv").glob("*_consumer.nmea"))]
    rtk = [(log.name, rejections(a.jaia_aie, log, out))
           for log in sorted((a.realdata / "rtk-usv").glob("*.nmea"))
           if not log.name.endswith("_consumer.nmea")]
    if a.heading_only:
        print_heading_table(headings)
        print_goal_summary(headings)
        print_rejection_table(rtk)
        return 0
    logs = sorted((a.realdata / "blueboat").glob("blueboat_*.csv"))
    logs += sorted(p for p in (a.realdata / "rtk-usv").glob("*.nmea"))
    print("| log | config | withheld fixes | nav RMS [m] | smooth RMS [m] | straight line [m] "
          "| inside 95 % (nav / smooth) | surge↔throttle AIE / augKF | heading↔rudder AIE / augKF "
          "| heading offset |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    surge, heading, unread, reason = [], [], [], ""
    for log in logs:
        base = withheld(a.jaia_aie, log)
        if isinstance(base, str):
            unread.append(log.name)
            reason = base
            continue
        tuned_config = out / f"{log.stem}_tuned.json"
        code, stdout, err = run(a.jaia_aie, "tune", log, "-o", tuned_config, "--json", "-q",
                                *CONFIG)
        tuned = withheld(a.jaia_aie, log, tuned_config) if code == 0 else (err[-1] if err else "")
        offset = "–"
        if code == 0:
            h = json.loads(stdout).get("heading_offset", {})
            if "estimate_deg" in h:
                offset = f"{h['estimate_deg']:.1f}°" + (" (written)" if h["applied"] else "")
        for name, r in (("defaults", base), ("tuned", tuned)):
            if isinstance(r, str):
                print(f"| {log.name} | {name} | tune failed: {r} | | | | | | | |")
                continue
            w = r["withheld"]
            e, i = w["position_rmse_m"], w["inside_95_ellipse"]
            print(f"| {log.name} | {name} | {w['scored']} | {fmt(e['nav'])} | {fmt(e['smooth'])} "
                  f"| {fmt(e['raw_interpolation'])} | {fmt(i['nav'])} / {fmt(i['smooth'])} "
                  f"| {fmt(corr(r, 'surge_vs_throttle', 'aie'))} / "
                  f"{fmt(corr(r, 'surge_vs_throttle', 'augkf'))} "
                  f"| {fmt(corr(r, 'heading_vs_rudder', 'aie'))} / "
                  f"{fmt(corr(r, 'heading_vs_rudder', 'augkf'))} "
                  f"| {offset if name == 'tuned' else ''} |")
            if name == "tuned" and corr(r, "surge_vs_throttle", "aie") is not None:
                surge.append(corr(r, "surge_vs_throttle", "aie"))
                heading.append(corr(r, "heading_vs_rudder", "aie"))
    if unread:
        print(f"\nNot read by this build ({len(unread)}): {', '.join(unread)}; the first said: "
              f"{reason}")
    if surge:
        print(f"\nAfter tune, over {len(surge)} runs with commands: the AIE's surge input against "
              f"the throttle median {statistics.median(surge):.2f} (min {min(surge):.2f}), its "
              f"heading input against the rudder median {statistics.median(heading):.2f} "
              f"(min {min(heading):.2f}).")
    print_heading_table(headings)  # measured first, printed after the position table
    print_goal_summary(headings)
    print_rejection_table(rtk)
    return 0


if __name__ == "__main__":
    sys.exit(main())
