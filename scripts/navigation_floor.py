#!/usr/bin/env python3
"""The information floor of the navigation position goals (issue 10, docs/evaluation.md):
how small can the position error be on the simulator's logs, whatever the filter?

The simulator's fix error is white noise + a first-order Gauss–Markov "bias" per axis + rare
outliers (src/sim/sensors.cpp). A fix sees position + bias: the bias's run mean cannot be told
from the position. To measure that floor instead of arguing it, an oracle is given more than any
filter has: the vehicle's true path up to one unknown constant offset p0 (perfect dead
reckoning, current included) and the exact fix error model. Then fix_k - (p_k - p0) =
p0 + b_k + w_k, and since the error does not depend on p0 (a flat prior), its estimation error is
that of the constant c in e_k = fix_k - truth_k = c + b_k + w_k with c = 0 in truth. A Kalman
filter with state [c, b] per axis (diffuse c, Gauss–Markov b, a chi-square gate for the
outliers) gives the forward oracle (c from the fixes so far) and the smoothed one (c from all
fixes: c is constant, so the RTS-smoothed c is the final filtered c at every time; --self-test
checks it against the batch GLS of c). The oracle conditions on strictly more than a filter
that sees the fixes and the other sensors (whose noise is independent of the fixes'), so its
expected squared error is a lower bound on any filter's (Bayes). Fine print: the bound is on
the mean square, not on a mean of RMS values; the gate makes the oracle near-optimal, not
optimal, with outliers; and survey steers by the fixes, so its path carries a trace of their
error that the oracle ignores (a filter that knew the waypoints could use it; ours does not).
The error streams depend on the seed, not the mission: turns, zigzag and survey share one draw
of the fix error per seed.

Per mission and seed: simulate the log, evaluate it with the default configuration (the filter
the goals are set for) and replay it (the grid times and the heading estimates). Prints Markdown:
the position table (raw fixes, oracle forward / smoothed, navigation filter forward / smoothed,
their ratios, and the oracle's own predicted floor from its covariance, which carries no
sampling noise), and the heading error split into a slow part (centred 60 s running mean) and
the rest (and the rest split by turning / steady steps and at 5 s), for the raw compass and
the filter.

Usage: scripts/navigation_floor.py [--jaia-aie PATH] [--seeds 101 102 103] [--missions M ...]
                                   [--self-test]
Needs the Python package jaia_aie (docs/python.md), for the pipeline's own tangent plane, angle
difference and grid rule: run it with build/python-venv/bin/python (scripts/python_test.sh makes
that environment). Its tests are python/tests/test_pipeline_scripts.py.
"""
import argparse
import bisect
import csv
import json
import math
import os
import random
import subprocess
import sys
import tempfile

try:
    import jaia_aie
    import numpy as np  # the package's dependency
except ImportError as error:
    sys.exit(f"{sys.argv[0]} needs the Python package jaia_aie ({error}): run it with "
             "build/python-venv/bin/python after scripts/python_test.sh, or `pip install .` "
             "(docs/python.md)")

MISSIONS = [("turns", 600), ("zigzag", 600), ("survey", 600), ("straight", 120)]

# The simulator's default fix error (src/sim/scenario.hpp, GpsParameters), per axis.
WHITE_VARIANCE_M2 = 2.23
BIAS_STD_M = 1.5
BIAS_TIME_CONSTANT_S = 120.0
# The lat/lon quantisation (1e-7 deg, ~1 cm) adds ~1e-5 m² of variance: ignored.

# Gate: the 2-D chi-square at p = 0.0027 (the probability outside 3 sigma in one dimension).
GATE_CHI2_2DOF = 11.829
# Outliers are rare (0.2 % of fixes) and independent, so this many rejections in a row means
# the filter, not the fixes, is off: its one unguarded fix (the diffuse start) was an outlier.
RESTART_AFTER_REJECTIONS = 3

SLOW_WINDOW_S = 60.0  # centred running mean: the heading error's "slow" part
# The fast part split again at this window: "mid" (the 5 s means' wander within the minute)
# and "high" (what is left within 5 s, where the compass's white noise lives).
MID_WINDOW_S = 5.0
# A grid step counts as "turning" where the true heading changes faster than this, to tell the
# forward filter's fast heading error in turns (lag) from that on steady legs (noise).
TURNING_RATE_DEG_S = 1.0

# The replay's settings: the default configuration's (evaluate and replay run without -c).
MAX_GAP_S = jaia_aie.Config(None).max_gap_s


class Log:
    """A simulated log: the fixes (time, north, east), the truth on every row, in the tangent plane
    at the first row's true position (jaia_aie.TangentPlane, replay's plane; only differences
    fix - truth enter the results, so the origin does not matter)."""

    def __init__(self, path):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))

        def column(name):  # empty: no value on this row (no fix on a compass row, a drop-out)
            return [float(row[name]) if row[name] else math.nan for row in rows]

        self.truth_t = column("time_s")
        true_lat, true_lon = column("true_lat_deg"), column("true_lon_deg")
        plane = jaia_aie.TangentPlane(true_lat[0], true_lon[0])
        self.truth_n, self.truth_e = plane.forward(true_lat, true_lon)
        self.truth_heading = column("true_heading_deg")
        fixes = [(t, lat, lon) for t, lat, lon in zip(self.truth_t, column("lat_deg"),
                                                         column("lon_deg")) if not math.isnan(lat)]
        self.fix_t = [t for t, _, _ in fixes]
        self.fix_n, self.fix_e = plane.forward([lat for _, lat, _ in fixes],
                                               [lon for _, _, lon in fixes])
        # The fix's error against the truth at its own row (a second row at the same time
        # replaces the first, as in the resampler).
        self.fix_error_n = (self.fix_n - self.on_grid(self.truth_n, self.fix_t)).tolist()
        self.fix_error_e = (self.fix_e - self.on_grid(self.truth_e, self.fix_t)).tolist()

    def on_grid(self, values, times, kind="linear"):
        """The truth at the given times by the resampler's rule (jaia_aie.resample)."""
        return jaia_aie.resample(self.truth_t, values, times, kind, MAX_GAP_S)


class OffsetOracle:
    """Per axis, the Kalman filter of e_k = c + b_k + w_k: c constant (diffuse prior), b a
    Gauss–Markov process (stationary start), w white. Both axes share the gate (an outlier
    displaces both). State per axis: [c, b], covariance [[pcc, pcb], [pcb, pbb]]."""

    def __init__(self, white_variance=WHITE_VARIANCE_M2, bias_std=BIAS_STD_M,
                 bias_time_constant=BIAS_TIME_CONSTANT_S, gate=GATE_CHI2_2DOF):
        self.r = white_variance
        self.q = bias_std ** 2
        self.tau = bias_time_constant
        self.gate = gate
        self.started = False
        self.pending = []  # fixes rejected in a row since the last accepted one: (t, errors)
        self.accepted = []  # (t, errors) of every fix used
        self.rejected = 0
        self.restarts = 0

    def _start(self, t, errors):
        # The diffuse prior's exact posterior after one fix e = c + b + w: b keeps its prior,
        # c = e - b - w (no huge prior variance, so no cancellation in the later updates).
        self.t = t
        self.state = [[e, 0.0] for e in errors]
        self.cov = [[self.q + self.r, -self.q, self.q] for _ in errors]  # pcc, pcb, pbb
        self.started = True

    def _predict(self, t):
        phi = math.exp(-(t - self.t) / self.tau)
        for x, p in zip(self.state, self.cov):
            x[1] *= phi
            p[1] *= phi
            p[2] = phi * phi * p[2] + self.q * (1.0 - phi * phi)
        self.t = t

    def _innovations(self, errors):
        """Per axis the innovation and its variance, H = [1, 1]."""
        return [(e - x[0] - x[1], p[0] + 2.0 * p[1] + p[2] + self.r)
                for e, x, p in zip(errors, self.state, self.cov)]

    def _update(self, innovations):
        for (nu, s), x, p in zip(innovations, self.state, self.cov):
            kc, kb = (p[0] + p[1]) / s, (p[1] + p[2]) / s
            x[0] += kc * nu
            x[1] += kb * nu
            # P - K S Kᵀ, symmetric by construction.
            p[0] -= kc * kc * s
            p[1] -= kc * kb * s
            p[2] -= kb * kb * s

    def add(self, t, errors):
        """A fix at time t (non-decreasing) with its error per axis; returns True if used."""
        if not self.started:
            self._start(t, errors)
            self.accepted.append((t, errors))
            return True
        self._predict(t)
        innovations = self._innovations(errors)
        if sum(nu * nu / s for nu, s in innovations) <= self.gate:
            self._update(innovations)
            self.accepted.append((t, errors))
            self.pending = []
            return True
        self.rejected += 1
        self.pending.append((t, errors))
        if len(self.pending) >= RESTART_AFTER_REJECTIONS and len(self.accepted) == 1:
            # The start fix was the outlier: start again from the rejected ones, which agree.
            rejected, self.pending = self.pending, []
            self.accepted = []
            self.started = False
            self.restarts += 1
            self.rejected -= len(rejected)
            for time, e in rejected:
                self.add(time, e)
        return False

    def offset(self):
        """The current estimate of c per axis (zero in truth: it is the position error)."""
        return [x[0] for x in self.state]

    def offset_variance(self):
        return [p[0] for p in self.cov]


def gls_offset(times, errors, white_variance=WHITE_VARIANCE_M2, bias_std=BIAS_STD_M,
               bias_time_constant=BIAS_TIME_CONSTANT_S):
    """The batch generalised least-squares c of one axis: (1ᵀ Σ⁻¹ e) / (1ᵀ Σ⁻¹ 1), Σ the
    Gauss–Markov + white covariance, by a dense solve (O(n³): for the check on short series)."""
    t = np.asarray(times)
    sigma = bias_std ** 2 * np.exp(-np.abs(t[:, None] - t[None, :]) / bias_time_constant)
    sigma += white_variance * np.eye(t.size)
    weights = np.linalg.solve(sigma, np.ones(t.size))
    return float(weights @ np.asarray(errors) / weights.sum())


def rms(values):
    values = [v for v in values if not math.isnan(v)]
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else math.nan


def centred_running_mean(times, values, half_window):
    """At each time the mean of the values within ±half_window (NaN skipped; the window is cut
    at the ends of the run)."""
    out, total, count, lo, hi = [], 0.0, 0, 0, 0
    for t in times:
        while hi < len(times) and times[hi] <= t + half_window:
            if not math.isnan(values[hi]):
                total += values[hi]
                count += 1
            hi += 1
        while times[lo] < t - half_window:
            if not math.isnan(values[lo]):
                total -= values[lo]
                count -= 1
            lo += 1
        out.append(total / count if count else math.nan)
    return out


def split_slow_fast(times, errors, turning):
    """RMS of the error, of its slow part (centred running mean), of the rest (fast), of the
    fast part on the turning and on the steady grid steps, and of the fast part's mid and high
    bands."""
    slow = centred_running_mean(times, errors, SLOW_WINDOW_S / 2.0)
    fast = [e - s for e, s in zip(errors, slow)]
    short_mean = centred_running_mean(times, errors, MID_WINDOW_S / 2.0)
    return (rms(errors), rms(slow), rms(fast), rms([f for f, t in zip(fast, turning) if t]),
            rms([f for f, t in zip(fast, turning) if not t]),
            rms([m - s for m, s in zip(short_mean, slow)]),
            rms([e - m for e, m in zip(errors, short_mean)]))


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
    return result.stdout


def read_estimates(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))

    def column(name):
        return [float(r[name]) if r[name] not in ("", "nan") else math.nan for r in rows]
    return {name: column(name) for name in
            ["log_time_s", "heading_meas_deg", "heading_nav_deg", "heading_smooth_deg"]}


def analyse(command, tmp, mission, duration, seed):
    """One log: the position errors of the raw fixes, the oracle and the filter, and the heading
    errors split into slow and fast parts."""
    log_path = os.path.join(tmp, f"{mission}_{seed}.csv")
    run([command, "simulate", "--mission", mission, "--seed", str(seed),
         "--duration", str(duration), "-o", log_path])
    evaluation = json.loads(run([command, "evaluate", log_path, "--json", "--quiet"]))
    replay_dir = os.path.join(tmp, f"{mission}_{seed}")
    run([command, "replay", log_path, "-o", replay_dir, "-q"])
    estimates = read_estimates(os.path.join(replay_dir, "estimates.csv"))
    grid_t = estimates["log_time_s"]
    log = Log(log_path)

    # The oracle, forward: after each fix, c so far; on the grid, c after the fixes up to t.
    oracle = OffsetOracle()
    forward_t, forward_c, forward_var = [], [], []
    for t, en, ee in zip(log.fix_t, log.fix_error_n, log.fix_error_e):
        oracle.add(t, [en, ee])
        if forward_t and forward_t[-1] == t:
            forward_t.pop(), forward_c.pop(), forward_var.pop()
        forward_t.append(t)
        forward_c.append(oracle.offset())
        forward_var.append(oracle.offset_variance())
    smoothed_c, smoothed_var = oracle.offset(), oracle.offset_variance()

    # The raw fix on the grid as the replay makes it (interpolated between the bracketing fixes
    # within max_gap_s) minus the truth interpolated the same way.
    dn = jaia_aie.resample(log.fix_t, log.fix_n, grid_t, "linear", MAX_GAP_S) - \
        log.on_grid(log.truth_n, grid_t)
    de = jaia_aie.resample(log.fix_t, log.fix_e, grid_t, "linear", MAX_GAP_S) - \
        log.on_grid(log.truth_e, grid_t)
    raw_sq = (dn * dn + de * de).tolist()
    forward_sq, forward_expected_sq = [], []
    for t in grid_t:
        i = bisect.bisect_right(forward_t, t) - 1
        if i < 0:  # before the first fix (the grid starts at a fix: never)
            continue
        forward_sq.append(sum(c * c for c in forward_c[i]))
        forward_expected_sq.append(sum(forward_var[i]))

    def mean_root(squares):
        squares = [s for s in squares if not math.isnan(s)]
        return math.sqrt(sum(squares) / len(squares))

    true_heading = log.on_grid(log.truth_heading, grid_t, "angle_deg").tolist()

    def heading_errors(name):
        return jaia_aie.angle_difference_deg(estimates[name], true_heading).tolist()

    # Turning: the true heading's rate over the grid step ending here (the first: the next).
    turning = []
    for k in range(len(grid_t)):
        a, b = (k - 1, k) if k else (0, 1)
        rate = jaia_aie.angle_difference_deg(true_heading[b], true_heading[a]) / (grid_t[b] -
                                                                                 grid_t[a])
        turning.append(abs(rate) > TURNING_RATE_DEG_S)

    position = evaluation["rmse"]["position_m"]
    heading = evaluation["rmse"]["heading_deg"]
    return {
        "raw": position["meas"],
        "raw_here": mean_root(raw_sq),
        "oracle_forward": mean_root(forward_sq),
        "oracle_smooth": math.hypot(*smoothed_c),
        "expected_forward_ms": sum(forward_expected_sq) / len(forward_expected_sq),
        "expected_smooth_ms": sum(smoothed_var),
        "nav": position["nav"],
        "smooth": position["smooth"],
        "rejected": oracle.rejected,
        "restarts": oracle.restarts,
        "heading_eval": {"meas": heading["meas"], "nav": heading["nav"],
                         "smooth": heading["smooth"]},
        "heading": {key: split_slow_fast(grid_t, heading_errors(f"heading_{key}_deg"), turning)
                    for key in ("meas", "nav", "smooth")},
        "turning_fraction": sum(turning) / len(turning),
    }


def mean(values):
    return sum(values) / len(values)


def mean_and_standard_error(values):
    m = mean(values)
    if len(values) < 2:
        return cell(m)
    variance = sum((v - m) ** 2 for v in values) / (len(values) - 1)
    return f"{m:.3g} ± {math.sqrt(variance / len(values)):.2g}"


def cell(value):
    return f"{value:.3g}"


def band_cells(heading, first, last):
    """The cells of columns first..last-1 of the heading decomposition, for raw, nav, smooth."""
    return " | ".join(cell(v) for key in ("meas", "nav", "smooth")
                      for v in heading[key][first:last])


def print_tables(seeds, results):
    print(f"Seeds {seeds[0]}–{seeds[-1]} ({len(seeds)}), default configuration (the kinematic "
          "filter). Mean over the seeds of the per-log RMS horizontal position error [m], ratios "
          "of those means (as scripts/navigation_goals.py). raw: the fixes on the grid "
          "(`evaluate`'s `meas`); oracle: knows the true path up to a constant offset and the "
          "fix error model; nav / smooth: the navigation filter and its smoother.\n")
    print("| mission | raw | oracle fwd | oracle smooth | nav | smooth | oracle fwd / raw | "
          "oracle smooth / raw | nav / raw | smooth / raw | nav / oracle fwd | "
          "smooth / oracle smooth |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for mission, logs in results:
        m = {key: mean([r[key] for r in logs]) for key in
             ("raw", "oracle_forward", "oracle_smooth", "nav", "smooth")}
        print(f"| {mission} | " + " | ".join(cell(m[k]) for k in
                                             ("raw", "oracle_forward", "oracle_smooth", "nav",
                                              "smooth")) + " | " +
              " | ".join(cell(a / b) for a, b in [
                  (m["oracle_forward"], m["raw"]), (m["oracle_smooth"], m["raw"]),
                  (m["nav"], m["raw"]), (m["smooth"], m["raw"]),
                  (m["nav"], m["oracle_forward"]), (m["smooth"], m["oracle_smooth"])]) + " |")

    print("\nThe floor without the seeds' sampling noise: the oracle's own covariance gives its "
          "expected squared error (horizontal, per log; mean over the logs), so √E[e²] / raw "
          "is the predicted floor of the ratio in root-mean-square terms, and "
          "√(π/4 · E[e²]) / raw that of the mean of the smoothed RMS (a constant 2-D Gaussian "
          "error: its mean length is √(π/4) of its RMS). Beside them, measured √(mean e²) over "
          "the logs / √(mean raw²) for the oracle and the filter (the Bayesian bound is on "
          "these).\n")
    print("| mission | floor fwd / raw (√E) | floor smooth / raw (√E) | floor smooth / raw "
          "(mean RMS) | oracle fwd (√mean) | oracle smooth (√mean) | nav (√mean) | "
          "smooth (√mean) | logs with smooth < oracle smooth | logs with nav < oracle fwd | "
          "oracle smooth / raw per log: mean ± s.e. |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for mission, logs in results:
        def root_mean_square(key):
            return math.sqrt(mean([r[key] ** 2 for r in logs]))
        raw_rms = root_mean_square("raw")
        floor_forward = math.sqrt(mean([r["expected_forward_ms"] for r in logs]))
        floor_smooth = math.sqrt(mean([r["expected_smooth_ms"] for r in logs]))
        floor_smooth_mean = mean([math.sqrt(math.pi / 4.0 * r["expected_smooth_ms"])
                                  for r in logs])
        mean_raw = mean([r["raw"] for r in logs])
        smooth_wins = sum(r["smooth"] < r["oracle_smooth"] for r in logs)
        nav_wins = sum(r["nav"] < r["oracle_forward"] for r in logs)
        print(f"| {mission} | {cell(floor_forward / raw_rms)} | {cell(floor_smooth / raw_rms)} | "
              f"{cell(floor_smooth_mean / mean_raw)} | " +
              " | ".join(cell(root_mean_square(k) / raw_rms) for k in
                         ("oracle_forward", "oracle_smooth", "nav", "smooth")) +
              f" | {smooth_wins}/{len(logs)} | {nav_wins}/{len(logs)} | "
              f"{mean_and_standard_error([r['oracle_smooth'] / r['raw'] for r in logs])} |")

    print("\nHeading error [deg], mean over the seeds of the per-log RMS: total, slow (centred "
          f"{SLOW_WINDOW_S:g} s running mean of the wrapped error) and fast (the rest), for the "
          "raw compass on the grid, the forward filter and the smoother (replay, default "
          "configuration).\n")
    print("| mission | raw total | raw slow | raw fast | nav total | nav slow | nav fast | "
          "smooth total | smooth slow | smooth fast | nav / raw | nav slow / raw slow | "
          "nav fast / raw fast |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    headings = {}
    for mission, logs in results:
        # NaN: a log without turning steps (straight) has no "turning" RMS.
        h = {key: [mean([v for v in (r["heading"][key][i] for r in logs) if not math.isnan(v)]
                        or [math.nan]) for i in range(7)] for key in ("meas", "nav", "smooth")}
        headings[mission] = h
        print(f"| {mission} | " + " | ".join(cell(v) for key in ("meas", "nav", "smooth")
                                             for v in h[key][:3]) + " | " +
              " | ".join(cell(h["nav"][i] / h["meas"][i]) for i in range(3)) + " |")
    print(f"\nThe fast part on the grid steps where the true heading turns faster than "
          f"{TURNING_RATE_DEG_S:g} °/s and on the others [deg] (mean over the seeds of the "
          "per-log RMS):\n")
    print("| mission | time turning | raw fast, turning | raw fast, steady | nav fast, turning | "
          "nav fast, steady | smooth fast, turning | smooth fast, steady |")
    print("|---|---|---|---|---|---|---|---|")
    for mission, logs in results:
        h = headings[mission]
        print(f"| {mission} | {mean([r['turning_fraction'] for r in logs]) * 100:.3g} % | " +
              band_cells(h, 3, 5) + " |")
    print(f"\nThe fast part split at {MID_WINDOW_S:g} s [deg]: mid = the centred "
          f"{MID_WINDOW_S:g} s mean minus the {SLOW_WINDOW_S:g} s mean, high = the error minus "
          f"the {MID_WINDOW_S:g} s mean (mean over the seeds of the per-log RMS):\n")
    print("| mission | raw mid | raw high | nav mid | nav high | smooth mid | smooth high |")
    print("|---|---|---|---|---|---|---|")
    for mission, _ in results:
        h = headings[mission]
        print(f"| {mission} | " + band_cells(h, 5, 7) + " |")

    # The checks: the raw and the heading RMS recomputed here against evaluate's.
    all_logs = [r for _, logs in results for r in logs]
    raw_diff = max(abs(r["raw_here"] / r["raw"] - 1.0) for r in all_logs)
    heading_diff = max(abs(r["heading"][k][0] / r["heading_eval"][k] - 1.0)
                       for r in all_logs for k in ("meas", "nav", "smooth"))
    rejected = sum(r["rejected"] for r in all_logs)
    restarts = sum(r["restarts"] for r in all_logs)
    print(f"\nChecks: the raw position RMS recomputed here from the log (interpolated onto the "
          f"replay's grid times) differs from `evaluate`'s `meas` by at most "
          f"{raw_diff * 100:.3g} %; the heading RMS from estimates.csv differs from evaluate's by "
          f"at most {heading_diff * 100:.3g} %. The oracle's gate rejected {rejected} fixes in "
          f"{len(all_logs)} logs and restarted {restarts} times (an outlier as the first fix).")


def self_test():
    """The oracle's final c equals the batch GLS of c (the smoother's c, since c is constant),
    on a synthetic series with jittered times and a drop-out; the gate drops an outlier and the
    restart recovers from an outlier as the first fix."""
    rng = random.Random(20261222)
    times, errors, t = [], [], 0.0
    bias = BIAS_STD_M * rng.gauss(0.0, 1.0)
    for k in range(240):
        step = 0.2 + rng.uniform(-0.003, 0.003) + (7.0 if k == 100 else 0.0)
        if k:
            phi = math.exp(-step / BIAS_TIME_CONSTANT_S)
            bias = phi * bias + BIAS_STD_M * math.sqrt(1.0 - phi * phi) * rng.gauss(0.0, 1.0)
        t += step
        times.append(t)
        errors.append(0.7 + bias + math.sqrt(WHITE_VARIANCE_M2) * rng.gauss(0.0, 1.0))
    oracle = OffsetOracle(gate=math.inf)  # no gate: every fix is used
    for time, e in zip(times, errors):
        oracle.add(time, [e, -e])
    expected = gls_offset(times, errors)
    got = oracle.offset()
    assert abs(got[0] - expected) <= 1e-9 * abs(expected), (got, expected)
    assert abs(got[1] + expected) <= 1e-9 * abs(expected), (got, expected)
    print(f"KF final c {got[0]:.15g}, batch GLS {expected:.15g}: relative difference "
          f"{abs(got[0] / expected - 1.0):.2g}")

    def check_against_gls(oracle):
        kept_t = [time for time, _ in oracle.accepted]
        kept_e = [e[0] for _, e in oracle.accepted]
        expected = gls_offset(kept_t, kept_e)
        assert abs(oracle.offset()[0] - expected) <= 1e-9 * abs(expected)
        return kept_t

    # An outlier in the middle is gated; the result is the GLS of the fixes the gate kept.
    spoiled = list(errors)
    spoiled[150] += 40.0
    oracle = OffsetOracle()
    for time, e in zip(times, spoiled):
        oracle.add(time, [e, e])
    assert times[150] not in check_against_gls(oracle)

    # An outlier as the first fix: restarted from the fixes after it.
    spoiled = list(errors)
    spoiled[0] += 40.0
    oracle = OffsetOracle()
    for time, e in zip(times, spoiled):
        oracle.add(time, [e, e])
    assert oracle.restarts == 1 and times[0] not in check_against_gls(oracle), oracle.restarts

    # The running mean (the grid's rule and the angles are the package's, tested with it).
    assert centred_running_mean([0, 1, 2, 3], [1.0, math.nan, 3.0, 5.0], 1.0) == \
        [1.0, 2.0, 4.0, 4.0]
    print("self-test passed")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jaia-aie", default=os.path.join("build", "release", "apps", "jaia-aie"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument("--missions", nargs="+", choices=[m for m, _ in MISSIONS],
                        default=[m for m, _ in MISSIONS])
    parser.add_argument("--self-test", action="store_true",
                        help="check the oracle against the batch GLS and exit")
    args = parser.parse_args()
    if args.self_test:
        self_test()
        return
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for mission, duration in [m for m in MISSIONS if m[0] in args.missions]:
            results.append((mission, [analyse(args.jaia_aie, tmp, mission, duration, seed)
                                      for seed in args.seeds]))
    print_tables(args.seeds, results)


if __name__ == "__main__":
    main()
