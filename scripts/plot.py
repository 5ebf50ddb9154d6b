#!/usr/bin/env python3
"""Figures from a `jaia-aie replay` output directory, like the paper's figure set.

Usage: scripts/plot.py OUT_DIR [--show]

Reads OUT_DIR/estimates.csv (replay with --trace adds the theta coefficients) and writes PNGs
into OUT_DIR:
  surge_theta.png, heading_theta.png          θ coefficients over time (needs --trace)
  surge_input.png, heading_input.png          estimated inputs (AIE, augmented KF) and means
  surge_increments.png, heading_increments.png  measured vs AIE vs KF vs augmented KF
  heading.png                                 heading: the navigation filter, the smoother with
                                              its 95 % band, the measurement and the truth
  track.png                                   map: the smoothed track with its 95 % ellipses, the
                                              navigation filter's, the measured fixes and the
                                              truth (when the log has it)
  reconstruction.png                          the paper's reconstruction: the tracks and headings
                                              dead-reckoned from each increment filter's ΔS, Δθ
--show also opens the figures in windows (needs a display; exits 1 without one, PNGs written).
Needs matplotlib (Debian: python3-matplotlib).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

# Files by default (no display needed); --show switches to the platform's interactive backend.
INTERACTIVE_BACKEND = matplotlib.get_backend()
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ESTIMATORS = [("meas", "measured", "tab:red", ":"), ("aie", "AIE", "tab:brown", "-"),
              ("kf", "KF, nominal input", "tab:blue", "-"),
              ("augkf", "augmented KF", "tab:green", "--")]
# The navigation filter (forward) and its RTS smoother: tracks and headings only. The smoother
# first: it is the best estimate, drawn over the others.
NAVIGATION = [("smooth", "navigation smoother", "tab:purple", "-"),
              ("nav", "navigation filter", "tab:orange", "-")]
# The log's ground truth (simulated logs): the columns true_north_m, true_heading_deg, ...
TRUTH = ("true", "truth", "black", "--")
# The increment filters, whose dead-reckoned tracks are the paper's reconstruction.
RECONSTRUCTIONS = [e for e in ESTIMATORS if e[0] != "meas"]
Z95 = 1.959964  # two-sided 95 % quantile of the normal distribution


def break_seam(t, degrees):
    """Heading series in [0, 360) with a NaN inserted where consecutive values jump across the
    0/360 seam, so that no line is drawn across the plot."""
    out_t, out_v = [], []
    previous = math.nan
    for time, value in zip(t, degrees):
        value = value % 360.0 if math.isfinite(value) else value
        if math.isfinite(previous) and math.isfinite(value) and abs(value - previous) > 180.0:
            out_t.append(time)
            out_v.append(math.nan)
        out_t.append(time)
        out_v.append(value)
        previous = value
    return out_t, out_v


def read_columns(path):
    """Columns of a CSV as lists of floats (empty cell: NaN)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        columns = {name: [] for name in header}
        for row_number, row in enumerate(reader, start=2):
            if len(row) != len(header):
                sys.exit(f"{path}:{row_number}: expected {len(header)} fields, got {len(row)}")
            for name, cell in zip(header, row):
                columns[name].append(float(cell) if cell not in ("", "nan", "null") else math.nan)
    return columns


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
    plt.close(fig)
    written.append(path)


def finite_mean(values):
    finite = [v for v in values if math.isfinite(v)]
    return sum(finite) / len(finite) if finite else math.nan


def plot_theta(columns, channel, t, out_dir, written):
    names = sorted((n for n in columns if n.startswith(f"theta_{channel}_")),
                   key=lambda n: int(n.rsplit("_", 1)[1]))
    if not names:
        return False
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name in names:
        ax.plot(t, columns[name], lw=0.8, label=f"θ{name.rsplit('_', 1)[1]}")
    ax.set(xlabel="time [s]", ylabel="coefficient", title=f"{channel}: input-estimator coefficients θ")
    ax.legend(ncol=min(len(names), 5), fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, out_dir, f"{channel}_theta.png", written)
    return True


def plot_input(columns, channel, t, out_dir, written):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for estimator, label, color in (("aie", "AIE", "black"), ("augkf", "augmented KF", "tab:green")):
        name = f"u_{channel}_{estimator}"
        if name not in columns:
            continue
        values = columns[name]
        mean = finite_mean(values)
        ax.plot(t, values, lw=0.8, color=color, label=f"{label} û")
        ax.axhline(mean, color=color, ls="--", lw=0.8, label=f"{label} mean {mean:.3g}")
    ax.set(xlabel="time [s]", ylabel="estimated input (model units)",
           title=f"{channel}: estimated input")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, out_dir, f"{channel}_input.png", written)


def plot_increments(columns, channel, t, out_dir, written):
    quantity, unit = ("dS", "m") if channel == "surge" else ("dtheta", "rad")
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for estimator, label, color, style in ESTIMATORS:
        name = f"{quantity}_{estimator}_{unit}"
        if name in columns:
            ax.plot(t, columns[name], ls=style, lw=0.8 if estimator != "meas" else 0.7,
                    color=color, label=label)
    ax.set(xlabel="time [s]", ylabel=f"{'ΔS' if channel == 'surge' else 'Δθ'} [{unit}]",
           title=f"{channel}: increments per step")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, out_dir, f"{channel}_increments.png", written)


def column(quantity, estimator, unit):
    """estimates.csv's name of a quantity for an estimator; the truth's columns are true_*."""
    return f"true_{quantity}_{unit}" if estimator == "true" else f"{quantity}_{estimator}_{unit}"


def has_values(columns, name):
    return name in columns and any(math.isfinite(v) for v in columns[name])


def draw_headings(ax, columns, t, series):
    """The heading of each (estimator, label, colour, style) that has one, seam broken; the
    first series on top."""
    for rank, (estimator, label, color, style) in enumerate(series):
        name = column("heading", estimator, "deg")
        if has_values(columns, name):
            seam_t, values = break_seam(t, columns[name])
            ax.plot(seam_t, values, ls=style, lw=0.9 if estimator != "meas" else 0.7, color=color,
                    label=label, marker="." if estimator == "meas" else None, ms=1.5,
                    zorder=10 - rank)
    ax.set(xlabel="time [s]", ylabel="heading [deg true]", ylim=(0, 360))
    ax.grid(alpha=0.3)


def lead_series(columns):
    """The navigation smoother and filter, then the truth (when the log has it), then the
    measurement: what track.png and heading.png show."""
    series = list(NAVIGATION)
    if has_values(columns, "true_north_m") or has_values(columns, "true_heading_deg"):
        series.append(TRUTH)
    return series + [ESTIMATORS[0]]


def plot_heading(columns, t, out_dir, written):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    draw_headings(ax, columns, t, lead_series(columns))
    if "heading_smooth_deg" in columns and "sd_heading_smooth_deg" in columns:
        # The band in the centre line's own branch, broken where the centre crosses the seam.
        seam_t, centre = break_seam(t, columns["heading_smooth_deg"])
        sd = dict(zip(t, columns["sd_heading_smooth_deg"]))
        low = [c - Z95 * sd[x] if math.isfinite(c) else math.nan for x, c in zip(seam_t, centre)]
        high = [c + Z95 * sd[x] if math.isfinite(c) else math.nan for x, c in zip(seam_t, centre)]
        ax.fill_between(seam_t, low, high, color="tab:purple", alpha=0.2, lw=0,
                        label="smoother 95 %")
    ax.set(title="heading: navigation filter and smoother")
    ax.legend(fontsize=7)
    save(fig, out_dir, "heading.png", written)


def draw_tracks(ax, columns, series):
    for rank, (estimator, label, color, style) in enumerate(series):
        north, east = column("north", estimator, "m"), column("east", estimator, "m")
        if has_values(columns, north) and has_values(columns, east):
            ax.plot(columns[east], columns[north], ls=style, lw=0.9 if rank == 0 else 0.8,
                    color=color, label=label, zorder=10 - rank)
    ax.set(xlabel="east [m]", ylabel="north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)


def plot_track(columns, out_dir, written):
    from matplotlib.collections import EllipseCollection
    from matplotlib.patches import Patch

    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    draw_tracks(ax, columns, lead_series(columns))
    names = ("north_smooth_m", "east_smooth_m", "sd_north_smooth_m", "sd_east_smooth_m")
    ellipses = None
    if all(name in columns for name in names):
        # 95 % ellipses (axis-aligned, the per-axis 1σ scaled by √χ²₂(0.95) = 2.448) at ~40
        # points along the smoothed track, outlined: filled ones at many points merge into a
        # band that hides the tracks on a short run.
        every = max(1, len(columns["north_smooth_m"]) // 40)
        rows = [r for i, r in enumerate(zip(*(columns[n] for n in names)))
                if i % every == 0 and all(math.isfinite(v) for v in r)]
        if rows:
            scale = 2.0 * math.sqrt(5.991)
            ax.add_collection(EllipseCollection(
                [scale * r[3] for r in rows], [scale * r[2] for r in rows], 0.0, units="xy",
                offsets=[(r[1], r[0]) for r in rows], offset_transform=ax.transData,
                facecolors="none", edgecolors="tab:purple", linewidths=0.6, alpha=0.5))
            # A legend cannot draw an EllipseCollection: a patch of its colour stands for it.
            ellipses = Patch(facecolor="none", edgecolor="tab:purple", alpha=0.5,
                             label="smoother 95 %")
    ax.set(title="track: navigation filter and smoother (local tangent plane)")
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + ([ellipses] if ellipses else []), fontsize=7)
    save(fig, out_dir, "track.png", written)


def plot_reconstruction(columns, t, out_dir, written):
    """The paper's reconstruction (its figures): each increment filter's ΔS, Δθ integrated into
    a track and a heading, against the truth (or, without truth, the smoother) for reference.
    Dead reckoning drifts: these are not the navigation estimates."""
    reference = TRUTH if has_values(columns, "true_north_m") else NAVIGATION[0]
    reference = (reference[0], f"{reference[1]} (reference)", "0.45", "-")  # grey: a backdrop, not a result
    series = RECONSTRUCTIONS + [reference]
    fig, (track, heading) = plt.subplots(1, 2, figsize=(12, 5.5),
                                         gridspec_kw={"width_ratios": [1, 1.3]})
    draw_tracks(track, columns, series)
    track.set(title="tracks")
    track.legend(fontsize=7)
    draw_headings(heading, columns, t, series)
    heading.set(title="headings")
    fig.suptitle("the paper's reconstruction: dead reckoning from the increment filters' ΔS, Δθ "
                 "(not the navigation estimate: see track.png)", fontsize=10)
    save(fig, out_dir, "reconstruction.png", written)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", help="a jaia-aie replay output directory")
    parser.add_argument("--show", action="store_true",
                        help="also open the figures in a window (needs a display)")
    args = parser.parse_args()
    estimates = os.path.join(args.out_dir, "estimates.csv")
    if not os.path.isfile(estimates):
        sys.exit(f"plot.py: {estimates}: no such file (run jaia-aie replay first)")
    columns = read_columns(estimates)
    for required in ("t_s", "dS_aie_m", "dtheta_aie_rad", "north_aie_m"):
        if required not in columns:
            sys.exit(f"plot.py: {estimates}: missing column '{required}'")
    t = columns["t_s"]
    written = []
    traced = [plot_theta(columns, channel, t, args.out_dir, written)
              for channel in ("surge", "heading")]
    for channel in ("surge", "heading"):
        plot_input(columns, channel, t, args.out_dir, written)
        plot_increments(columns, channel, t, args.out_dir, written)
    plot_heading(columns, t, args.out_dir, written)
    plot_track(columns, args.out_dir, written)
    plot_reconstruction(columns, t, args.out_dir, written)
    for path in written:
        print(path)
    if not all(traced):
        print("plot.py: no theta columns; replay with --trace for the θ figures", file=sys.stderr)
    if args.show:
        try:
            plt.switch_backend(INTERACTIVE_BACKEND)
        except ImportError as error:
            sys.exit(f"plot.py: --show: no interactive display ({error}); the PNGs are written")
        for path in written:
            fig = plt.figure(os.path.basename(path))
            fig.figimage(plt.imread(path))
        plt.show()


if __name__ == "__main__":
    main()
