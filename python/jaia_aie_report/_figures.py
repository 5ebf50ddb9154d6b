"""The Bokeh figures of one replay's page: the navigation first, the paper's reconstructions last.

Each section is a Bokeh root of its own (the page draws it when it comes into view) whose time
plots share one x range named "time"; the page's script keeps the sections' ranges in step (pan
or zoom one plot, all follow). Series are thinned for display only (_data.minmax_indices keeps
each bucket's extremes); the files keep every number."""
from __future__ import annotations

import math
from typing import Dict, List, Optional

import numpy as np
from bokeh.layouts import column
from bokeh.models import (ColumnDataSource, CustomJSTickFormatter, FactorRange, HoverTool,
                          LinearAxis, Range1d, Span)
from bokeh.plotting import figure

from ._data import (Replay, angle_window, bit_name, break_seam, chi_square_quantile,
                    in_window, minmax_indices, status_runs, stride_indices)

#: Points per drawn series: a bucket keeps up to 3, so a line has at most ~3 × this many.
BUCKETS = 1000
TRACK_POINTS = 3000
SCATTER_POINTS = 2000
ELLIPSES = 40
#: navigation_samples.csv's per-update columns: sensor -> the unit in its column names.
SENSOR_UNITS = {"gps": "m", "heading": "deg", "sog": "mps", "cog": "deg", "velocity": "mps"}
#: √χ²₂(0.95): the semi-axis of a 2-D 95 % ellipse in σ (axis-aligned: the files hold no
#: north-east correlation).
ELLIPSE_95 = math.sqrt(chi_square_quantile(0.95, 2))
Z95 = 2.0  # the bands: ±2σ

COLOURS = {"meas": "#9a9a9a", "nav": "#e6820e", "smooth": "#6a3d9a", "truth": "#000000",
           "aie": "#1f1f1f", "kf": "#1f77b4", "augkf": "#2ca02c", "command": "#d62728"}
LABELS = {"meas": "measured", "nav": "forward filter", "smooth": "smoother", "truth": "truth",
          "aie": "AIE", "kf": "KF (nominal input)", "augkf": "augmented KF"}
TIME_TOOLS = "xpan,xwheel_zoom,xbox_zoom,box_zoom,reset,save"
#: Pixels left of every time plot's frame: room for the status timeline's labels
#: ("nav: heading_rejected"), so that all time axes line up down the page (a column aligns its
#: plots' frames to its widest border; sections are separate columns).
LEFT_BORDER = 150


class Builder:
    """Figures for one replay; the time plots of a section share one x range (new_section)."""

    def __init__(self, replay: Replay):
        self.r = replay
        t = replay.column("t_s")
        self.t = t
        self.step = float(replay.summary.get("grid", {}).get("step_s") or
                          (np.nanmedian(np.diff(t)) if len(t) > 1 else 1.0))
        start, end = (float(np.nanmin(t)), float(np.nanmax(t))) if len(t) else (0.0, 1.0)
        self.time_span = (start, end if end > start else start + 1.0)
        self.new_section()
        self.dropouts = self._gps_dropouts()
        self.time_figures: List = []

    def new_section(self):
        """A fresh time range for the next section's plots: a section is a document of its own
        (a model belongs to one document), linked to the others by the page's script."""
        self.x_range = Range1d(*self.time_span, name="time")

    # ---- helpers

    def time_figure(self, name: str, title: str, y_label: str, height: int = 230):
        fig = figure(name=name, title=title, x_range=self.x_range, height=height,
                     sizing_mode="stretch_width", tools=TIME_TOOLS, active_scroll="xwheel_zoom",
                     active_drag="xpan", toolbar_location="above",
                     x_axis_label="t (s since the first grid step)", y_axis_label=y_label,
                     output_backend="canvas", min_border_left=LEFT_BORDER, min_border_right=80)
        if self.dropouts:
            # One glyph of strips, not an annotation per drop-out: a day's log has ~80 of
            # them on 13 plots, and 1,048 annotations tripled the page's drawing time.
            starts, ends = zip(*self.dropouts)
            fig.vstrip(x0=list(starts), x1=list(ends), fill_color="#ff0000", fill_alpha=0.08,
                       line_alpha=0, level="underlay", name="gps_dropouts")
        self.time_figures.append(fig)
        return fig

    @staticmethod
    def finish(fig, focus=None, outside=True):
        """Legend above the plot (time plots keep aligned frames) or inside (maps); with
        `focus` (arrays of the estimates), a y range that fits them, so that a few wild raw
        measurements do not flatten the plot (they stay drawn: zoom out to see them)."""
        if fig.legend:
            legend = fig.legend[0]
            legend.click_policy = "hide"
            legend.label_text_font_size = "9pt"
            legend.background_fill_alpha = 0.6
            if outside:
                fig.center.remove(legend)
                legend.orientation = "horizontal"
                legend.spacing = 8
                legend.padding = 2
                legend.margin = 0
                fig.add_layout(legend, "above")
            else:
                legend.location = "top_left"
                legend.spacing = 0
        if focus:
            values = np.concatenate([np.asarray(f, float) for f in focus])
            values = values[np.isfinite(values)]
            if len(values):
                low, high = np.percentile(values, [0.1, 99.9])
                margin = 0.15 * (high - low) if high > low else 1.0
                fig.y_range = Range1d(low - margin, high + margin)
        return fig

    def line(self, fig, t, y, key: str, label: Optional[str] = None,
             seam: Optional[float] = None, dash="solid", width=1.5, **extra):
        """`seam`: y is an angle [deg], drawn in the window [seam, seam + 360) (angle_window)."""
        keep = minmax_indices(y, BUCKETS)
        x, v = t[keep], y[keep]
        if seam is not None:
            x, v = break_seam(x, v, seam)
        fig.line(x, v, color=extra.pop("color", COLOURS.get(key, "#444")), line_width=width,
                 line_dash=dash, legend_label=label or LABELS.get(key, key), **extra)

    def dots(self, fig, t, y, key: str, label: Optional[str] = None, size=3, **extra):
        finite = np.isfinite(y)
        x, v = t[finite], y[finite]
        keep = stride_indices(len(x), SCATTER_POINTS)
        fig.scatter(x[keep], v[keep], size=size, color=extra.pop("color", COLOURS.get(key, "#444")),
                    alpha=0.6, legend_label=label or LABELS.get(key, key), **extra)

    def band(self, fig, t, centre, sd, key: str, seam: Optional[float] = None):
        """±2σ around `centre`, as a bucket-wise envelope (the band never looks narrower than
        the data say). `seam`: an angle, drawn as line() draws it; a bucket in which the centre
        wraps (a turn through the window's edge) is left out, so no band spans the plot."""
        n = len(t)
        if n == 0:
            return
        if seam is not None:
            centre = in_window(centre, seam)
        lo, hi = centre - Z95 * sd, centre + Z95 * sd
        edges = np.unique(np.linspace(0, n, min(n, BUCKETS) + 1).astype(np.int64))
        with np.errstate(all="ignore"):
            low = np.fmin.reduceat(lo, edges[:-1])
            high = np.fmax.reduceat(hi, edges[:-1])
            if seam is not None:
                span = np.fmax.reduceat(centre, edges[:-1]) - np.fmin.reduceat(centre, edges[:-1])
                low[span > 180.0] = high[span > 180.0] = np.nan
        x = t[edges[:-1]]
        if seam is not None:  # and a break where it wraps from one bucket to the next
            wraps = np.flatnonzero(np.abs(np.diff(0.5 * (low + high))) > 180.0) + 1
            x, low, high = (np.insert(a, wraps, np.nan) for a in (x, low, high))
        fig.varea(x=x, y1=low, y2=high, fill_color=COLOURS[key], fill_alpha=0.18,
                  legend_label=f"{LABELS[key]} ±2σ")

    def extras(self, name: str):
        """(t, values) of a truth or command column: the truth from estimates.csv's true_*
        columns (the replay's own resampling, any log format), else from the log itself."""
        if name.startswith("true_") and self.r.has(name) and \
                np.isfinite(self.r.column(name)).any():
            return self.t, self.r.column(name)
        frame = self.r.log_extras
        if frame is None or name not in frame.columns or not frame[name].notna().any():
            return None
        return frame["t_s"].to_numpy(float), frame[name].to_numpy(float)

    def _gps_dropouts(self):
        """Runs of grid steps without a fix (the interpolated fix is empty) of 2 s or more."""
        if not self.r.has("north_meas_m"):
            return []
        missing = ~np.isfinite(self.r.column("north_meas_m"))
        if not missing.any():
            return []
        edges = np.diff(np.r_[0, missing.astype(np.int8), 0])
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        runs = [(self.t[a], self.t[b - 1] + self.step) for a, b in zip(starts, ends)
                if self.t[b - 1] + self.step - self.t[a] >= max(2.0, 3 * self.step)]
        return runs[:200]

    def _status(self, name: str):
        if name not in self.r.estimates.columns:
            return None
        return self.r.estimates[name].to_numpy()

    def _bit_times(self, column: str, bit: int) -> np.ndarray:
        words = self._status(column)
        if words is None:
            return np.zeros(0, dtype=bool)
        values = np.nan_to_num(np.asarray(words, dtype=float)).astype(np.uint64)
        return (values >> np.uint64(bit)) & np.uint64(1) == 1

    # ---- the navigation

    def track(self):
        r = self.r
        fig = figure(name="track", title="Track (local metres, tangent plane at the first fix)",
                     width=1000, height=640, match_aspect=True,
                     x_axis_label="east (m)", y_axis_label="north (m)",
                     tools="pan,wheel_zoom,box_zoom,reset,save", active_scroll="wheel_zoom",
                     output_backend="canvas")
        if r.has("north_meas_m", "east_meas_m"):
            north, east = r.column("north_meas_m"), r.column("east_meas_m")
            finite = np.isfinite(north) & np.isfinite(east)
            keep = stride_indices(int(finite.sum()), SCATTER_POINTS)
            fig.scatter(east[finite][keep], north[finite][keep], size=3, color=COLOURS["meas"],
                        alpha=0.6, legend_label="GPS fixes (interpolated to the grid)")
        truth = self._true_track()
        if truth is not None:
            fig.line(truth[1], truth[0], color=COLOURS["truth"], line_dash="dashed",
                     legend_label="truth")
        for key in ("nav", "smooth"):
            if r.has(f"north_{key}_m", f"east_{key}_m"):
                north, east = r.column(f"north_{key}_m"), r.column(f"east_{key}_m")
                keep = stride_indices(len(north), TRACK_POINTS)
                fig.line(east[keep], north[keep], color=COLOURS[key], line_width=2,
                         legend_label=LABELS[key])
        if r.has("north_smooth_m", "east_smooth_m", "sd_north_smooth_m", "sd_east_smooth_m"):
            every = stride_indices(len(self.t), ELLIPSES)
            fig.ellipse(r.column("east_smooth_m")[every], r.column("north_smooth_m")[every],
                        width=2 * ELLIPSE_95 * r.column("sd_east_smooth_m")[every],
                        height=2 * ELLIPSE_95 * r.column("sd_north_smooth_m")[every],
                        fill_alpha=0, line_color=COLOURS["smooth"], line_alpha=0.7,
                        legend_label="smoother 95 % (axis-aligned)")
        self._track_events(fig)
        return self.finish(fig, outside=False)

    def _true_track(self):
        """The log's true_lat/lon in the tangent plane, by a quadratic map fitted to the
        smoother's own (lat, lon) -> (north, east) pairs: the replay's projection, not a second
        one (over a few km the fit's residual is far below a line's width)."""
        r = self.r
        if r.has("true_north_m", "true_east_m") and np.isfinite(r.column("true_north_m")).any():
            keep = stride_indices(len(self.t), TRACK_POINTS)  # the replay's own plane
            return r.column("true_north_m")[keep], r.column("true_east_m")[keep]
        lat, lon = self.extras("true_lat_deg"), self.extras("true_lon_deg")
        needed = ("lat_smooth_deg", "lon_smooth_deg", "north_smooth_m", "east_smooth_m")
        if lat is None or lon is None or not r.has(*needed):
            return None
        origin = r.summary.get("input", {}).get("origin", {})
        lat0 = origin.get("lat_deg", float(np.nanmean(r.column("lat_smooth_deg"))))
        lon0 = origin.get("lon_deg", float(np.nanmean(r.column("lon_smooth_deg"))))

        def design(la, lo):
            a, b = la - lat0, lo - lon0
            return np.column_stack([np.ones_like(a), a, b, a * a, a * b, b * b])

        fit_lat, fit_lon = r.column("lat_smooth_deg"), r.column("lon_smooth_deg")
        ok = np.isfinite(fit_lat) & np.isfinite(fit_lon)
        if ok.sum() < 12:
            return None
        basis = design(fit_lat[ok], fit_lon[ok])
        north_coefficients = np.linalg.lstsq(basis, r.column("north_smooth_m")[ok], rcond=None)[0]
        east_coefficients = np.linalg.lstsq(basis, r.column("east_smooth_m")[ok], rcond=None)[0]
        true = np.isfinite(lat[1]) & np.isfinite(lon[1])
        keep = stride_indices(int(true.sum()), TRACK_POINTS)
        truth = design(lat[1][true][keep], lon[1][true][keep])
        return truth @ north_coefficients, truth @ east_coefficients

    def _track_events(self, fig):
        """Rejected fixes where they were, resets and drop-outs on the smoothed track."""
        r = self.r
        if not r.has("north_smooth_m", "east_smooth_m"):
            return
        north, east = r.column("north_smooth_m"), r.column("east_smooth_m")
        meas_n = r.column("north_meas_m") if r.has("north_meas_m") else north
        meas_e = r.column("east_meas_m") if r.has("east_meas_m") else east
        for bit, marker, colour, label, at_fix in (
                (11, "x", "#d62728", "GPS fix rejected (at the fix)", True),
                (15, "triangle", "#d62728", "GPS reset", False),
                (12, "circle_x", "#ff7f0e", "compass rejected", False),
                (16, "inverted_triangle", "#ff7f0e", "heading reset", False)):
            hit = self._bit_times("status_nav", bit)
            if not hit.any():
                continue
            x = np.where(at_fix & np.isfinite(meas_e), meas_e, east)[hit]
            y = np.where(at_fix & np.isfinite(meas_n), meas_n, north)[hit]
            keep = stride_indices(len(x), SCATTER_POINTS)
            fig.scatter(x[keep], y[keep], marker=marker, size=9, line_width=2, color=colour,
                        fill_alpha=0.3, legend_label=label)
        if self.dropouts:  # one glyph for all of them (a day's log has ~80)
            inside = [(self.t >= start) & (self.t <= end) for start, end in self.dropouts]
            fig.multi_line([east[i] for i in inside], [north[i] for i in inside],
                           color="#d62728", line_width=5, alpha=0.5,
                           legend_label="GPS drop-out (smoothed across)")

    def angle_figure(self, name: str, title: str, y_label: str, series):
        """A time plot of angles [deg] and the window they are drawn in (angle_window: one band
        about north, not two at 0 and 360), its axis labelled in [0, 360)."""
        fig = self.time_figure(name, title, y_label)
        fig.yaxis.formatter = CustomJSTickFormatter(code="return ((tick % 360) + 360) % 360;")
        return fig, angle_window(*series)

    def heading(self):
        r = self.r
        keys = [k for k in ("meas", "nav", "smooth") if r.has(f"heading_{k}_deg")]
        truth = self.extras("true_heading_deg")
        fig, seam = self.angle_figure(
            "heading", "Heading", "heading (deg)",
            [r.column(f"heading_{k}_deg") for k in keys] + ([truth[1]] if truth else []))
        if r.has("heading_smooth_deg", "sd_heading_smooth_deg"):
            self.band(fig, self.t, r.column("heading_smooth_deg"),
                      r.column("sd_heading_smooth_deg"), "smooth", seam=seam)
        if "meas" in keys:
            self.dots(fig, self.t, in_window(r.column("heading_meas_deg"), seam), "meas",
                      "compass (interpolated)")
        if truth is not None:
            self.line(fig, *truth, "truth", seam=seam, dash="dashed", width=1)
        for key in ("nav", "smooth"):
            if key in keys:
                self.line(fig, self.t, r.column(f"heading_{key}_deg"), key, seam=seam)
        return self.finish(fig)

    def speed(self):
        r = self.r
        fig = self.time_figure("speed", "Speed through the water", "speed (m/s)")
        if r.has("speed_smooth_mps", "sd_speed_smooth_mps"):
            self.band(fig, self.t, r.column("speed_smooth_mps"), r.column("sd_speed_smooth_mps"),
                      "smooth")
        if r.has("dS_meas_m"):
            self.dots(fig, self.t, r.column("dS_meas_m") / self.step, "meas",
                      "measured ΔS / T (over ground)")
        truth = self.extras("true_speed_mps")
        if truth is not None:
            self.line(fig, *truth, "truth", dash="dashed", width=1)
        focus = []
        for key in ("nav", "smooth"):
            if r.has(f"speed_{key}_mps"):
                self.line(fig, self.t, r.column(f"speed_{key}_mps"), key)
                focus.append(r.column(f"speed_{key}_mps"))
        return self.finish(fig, focus)

    def course(self):
        r = self.r
        if not any(r.has(f"course_{key}_deg") for key in ("nav", "smooth")):
            return None
        keys = [k for k in ("nav", "smooth") if r.has(f"course_{k}_deg")]
        fig, seam = self.angle_figure("course", "Course over ground", "course (deg)",
                                      [r.column(f"course_{k}_deg") for k in keys])
        for key in keys:
            self.line(fig, self.t, r.column(f"course_{key}_deg"), key, seam=seam)
        # Other course-like estimates a later version writes (a crab angle, say) are drawn too.
        for name in r.estimates.columns:
            if name.startswith("crab_") and name.endswith("_deg"):
                self.line(fig, self.t, r.column(name), name, label=name, color="#8c564b")
        return self.finish(fig)

    # ---- increments and inputs

    def increments(self, channel: str):
        r = self.r
        name, unit, title = {"surge": ("dS", "m", "Surge increment ΔS"),
                             "heading": ("dtheta", "rad", "Heading increment Δθ")}[channel]
        fig = self.time_figure(f"increments_{channel}", title, f"{name} ({unit})")
        if r.has(f"{name}_meas_{unit}"):
            self.dots(fig, self.t, r.column(f"{name}_meas_{unit}"), "meas")
        focus = []
        for key in ("aie", "kf", "augkf", "smooth"):
            if r.has(f"{name}_{key}_{unit}"):
                self.line(fig, self.t, r.column(f"{name}_{key}_{unit}"), key, width=1)
                focus.append(r.column(f"{name}_{key}_{unit}"))
        return self.finish(fig, focus)

    def inputs(self, channel: str):
        r = self.r
        columns = [(key, f"u_{channel}_{key}") for key in ("aie", "augkf")
                   if r.has(f"u_{channel}_{key}")]
        command_name = {"surge": "throttle_pct", "heading": "rudder_pct"}[channel]
        command = self.extras(command_name)
        if not columns and command is None:
            return None
        fig = self.time_figure(f"inputs_{channel}", f"Estimated {channel} input û",
                               "û (model input units)")
        for key, name in columns:
            self.line(fig, self.t, r.column(name), key, width=1)
        if command is not None:
            fig.extra_y_ranges = {"command": Range1d(-105, 105)}
            fig.add_layout(LinearAxis(y_range_name="command",
                                      axis_label=f"{command_name} (%)"), "right")
            keep = minmax_indices(command[1], BUCKETS)
            fig.step(command[0][keep], command[1][keep], mode="after", y_range_name="command",
                     color=COLOURS["command"], alpha=0.6,
                     legend_label=f"logged {command_name} (right axis)")
        return self.finish(fig)

    # ---- innovations, residuals and status

    def innovations(self) -> List:
        """Per sensor: the residual of each measurement against the forward filter on the grid,
        the AIE's innovations with --trace, and the innovations and NIS of every update when
        the replay wrote navigation_samples.csv (replay --every-sample)."""
        r = self.r
        noise = r.summary.get("navigation", {}).get("noise", {})
        per_update = self._per_sample_statistics()
        out = []
        # The grid residuals stand in for the innovations only when those are not in the files
        # (each plot costs the page's open time; docs/report.md).
        drawn = {fig.name.split("_", 1)[1] for fig in per_update}
        if "gps" not in drawn and r.has("north_meas_m", "north_nav_m", "east_meas_m",
                                        "east_nav_m"):
            fig = self.time_figure("residual_gps", "GPS: fix − forward estimate (per axis)",
                                   "residual (m)")
            sd = noise.get("gps_sd_m")
            self._limits(fig, sd, "±2 × gps_sd_m")
            for axis, colour in (("north", "#1f77b4"), ("east", "#2ca02c")):
                self.dots(fig, self.t, r.column(f"{axis}_meas_m") - r.column(f"{axis}_nav_m"),
                          "meas", axis, size=2, color=colour)
            out.append(self.finish(fig))
        if "heading" not in drawn and r.has("heading_meas_deg", "heading_nav_deg"):
            fig = self.time_figure("residual_heading", "Compass − forward heading",
                                   "residual (deg)")
            self._limits(fig, noise.get("heading_sd_deg"), "±2 × heading_sd_deg")
            difference = r.column("heading_meas_deg") - r.column("heading_nav_deg")
            self.dots(fig, self.t, (difference + 180.0) % 360.0 - 180.0, "meas",
                      "compass − forward", size=2, color="#ff7f0e")
            out.append(self.finish(fig))
        for channel, unit in (("surge", "m"), ("heading", "rad")):
            if r.has(f"z_{channel}"):
                fig = self.time_figure(f"innovation_aie_{channel}",
                                       f"AIE {channel} innovation z (--trace)", f"z ({unit})")
                self.dots(fig, self.t, r.column(f"z_{channel}"), "aie", size=2)
                out.append(self.finish(fig))
        return per_update + out

    def _limits(self, fig, sd, label):
        if isinstance(sd, (int, float)) and math.isfinite(sd):
            for sign in (-1, 1):
                fig.add_layout(Span(location=sign * Z95 * sd, dimension="width",
                                    line_dash="dashed", line_color="#555"))
            fig.title.text += f"  (dashed: {label} = ±{Z95 * sd:.3g})"

    def _per_sample_statistics(self) -> List:
        """Per sensor, from navigation_samples.csv (replay --every-sample): each update's
        innovation(s) with the ±2σ of its covariance S, and its NIS against the gate it was
        tested with; updates above the gate (rejected, or fused by a reset) in red. Decimated for display by
        min/max buckets, so an outlier survives any zoom-out."""
        frame = self.r.samples
        if frame is None:
            return []
        t = frame["t_s"].to_numpy(float)
        out = []
        for sensor, unit in SENSOR_UNITS.items():
            if f"nis_{sensor}" not in frame.columns:
                continue
            nis = frame[f"nis_{sensor}"].to_numpy(float)
            updated = np.isfinite(nis)
            if not updated.any():
                continue
            gate = frame[f"gate_{sensor}"].to_numpy(float) if f"gate_{sensor}" in frame.columns \
                else np.full(len(t), np.nan)
            rejected = updated & (nis > gate)
            axes = [a for a in ("_north", "_east", "") if f"innovation_{sensor}{a}_{unit}" in
                    frame.columns]
            if axes:  # a file with the NIS alone still gets its NIS plot
                out.append(self._innovation_figure(frame, t, sensor, unit, axes, updated,
                                                   rejected))
            fig = self.time_figure(f"nis_{sensor}", f"{sensor}: NIS νᵀS⁻¹ν per update and the "
                                   "χ² gate (every sample)", "NIS")
            self._update_dots(fig, t[updated], nis[updated], "NIS", "#e6820e")
            if np.isfinite(gate[updated]).any():
                keep = minmax_indices(gate[updated], BUCKETS)
                fig.step(t[updated][keep], gate[updated][keep], mode="after", color="#d62728",
                         line_dash="dashed", legend_label="gate")
            # Linear up to 1.5 gates: what matters is the NIS near the gate; a rejection far
            # above it is drawn at the top (its value is in the file and the hover).
            top = 1.5 * float(np.nanmax(gate[updated])) if np.isfinite(gate[updated]).any() \
                else float(np.nanpercentile(nis[updated], 99.0))
            fig.y_range = Range1d(0.0, top)
            if rejected.any():
                fig.scatter(t[rejected], np.minimum(nis[rejected], top), size=5, marker="x",
                            color="#d62728", legend_label=f"above the gate ({int(rejected.sum())})")
            out.append(self.finish(fig))
        return out

    def _innovation_figure(self, frame, t, sensor, unit, axes, updated, rejected):
        """A sensor's innovations per update (each axis), the ±2σ of S, rejections marked."""
        fig = self.time_figure(f"innovation_{sensor}",
                               f"{sensor}: innovation ν per update, ±2σ of S (every sample)",
                               f"ν ({unit.replace('mps', 'm/s')})")
        for axis, colour in zip(axes, ("#1f77b4", "#2ca02c")):
            name = f"{sensor}{axis}_{unit}"
            nu = frame[f"innovation_{name}"].to_numpy(float)
            self._update_dots(fig, t[updated], nu[updated], axis[1:] if axis else "ν", colour)
        for axis, colour in zip(axes, ("#1f77b4", "#2ca02c")):  # the bands over the dots
            name, label = f"{sensor}{axis}_{unit}", axis[1:] if axis else "ν"
            sd_name = f"sd_innovation_{name}"
            if sd_name in frame.columns:
                sd = frame[sd_name].to_numpy(float)[updated]
                for sign in (-1.0, 1.0):
                    keep = minmax_indices(sign * sd, BUCKETS)
                    fig.line(t[updated][keep], sign * Z95 * sd[keep], color="#333",
                             line_dash="dashed" if colour == "#1f77b4" else "dotted",
                             line_width=1.5, legend_label=f"±2σ {label}")
        # The axis spans 99.5 % of the innovations and their 2σ: the first update of a
        # sensor (fused ungated from the prior's large σ) and far outliers would otherwise
        # flatten the rest; those lie beyond the axis (pan or zoom out to see them).
        spread = [np.abs(frame[c].to_numpy(float)[updated]) * (Z95 if c.startswith("sd_")
                                                                else 1.0)
                  for c in frame.columns if c.endswith(f"{sensor}{axes[0]}_{unit}") or
                  (len(axes) > 1 and c.endswith(f"{sensor}{axes[1]}_{unit}"))]
        spread = np.concatenate(spread) if spread else np.zeros(0)
        if np.isfinite(spread).any():
            limit = 1.1 * float(np.nanpercentile(spread, 99.5))
            if limit > 0:
                fig.y_range = Range1d(-limit, limit)
        if rejected.any():
            first = f"innovation_{sensor}{axes[0]}_{unit}"
            nu = frame[first].to_numpy(float)
            fig.scatter(t[rejected], nu[rejected], size=5, marker="x", color="#d62728",
                        legend_label=f"above the gate ({int(rejected.sum())})")
        return self.finish(fig)

    def _update_dots(self, fig, t, values, label, colour):
        keep = minmax_indices(values, BUCKETS)
        fig.scatter(t[keep], values[keep], size=2, color=colour, alpha=0.6, legend_label=label)

    def status_timeline(self):
        """Each status bit that fired, per filter, as bars over the times it was set."""
        r = self.r
        rows: Dict[str, List] = {}
        kinds: Dict[str, str] = {}
        resolution = (self.x_range.end - self.x_range.start) / 2000.0
        for name in r.estimates.columns:
            if not name.startswith("status_"):
                continue
            owner = name[len("status_"):].replace("_", " ")
            runs = status_runs(self.t, r.estimates[name].to_numpy(), self.step, resolution)
            for bit, intervals in runs.items():
                if bit == 0:  # no_measurement: informational, and on most steps of a channel
                    continue
                label = f"{owner}: {bit_name(bit)}"
                rows[label] = intervals
                text = bit_name(bit)
                kinds[label] = ("reset" if "reset" in text else
                                "rejection" if "rejected" in text else "fault")
        held = r.summary.get("input", {}).get("held_copies") or {}
        if not rows:
            return None
        colours = {"fault": "#d62728", "rejection": "#ff7f0e", "reset": "#6a3d9a"}
        factors = sorted(rows)
        fig = figure(name="status", title="Status bits (faults red, rejections orange, resets "
                     "purple; no_measurement left out)" +
                     (f"; held copies: {held}" if held else ""),
                     x_range=self.x_range, y_range=FactorRange(*factors),
                     height=max(160, 40 + 22 * len(factors)), sizing_mode="stretch_width",
                     tools=TIME_TOOLS, active_scroll="xwheel_zoom", active_drag="xpan",
                     toolbar_location="above", output_backend="canvas",
                     x_axis_label="t (s since the first grid step)", min_border_left=LEFT_BORDER,
                     min_border_right=80)
        data = {"y": [], "left": [], "right": [], "colour": [], "steps": []}
        for label in factors:
            for start, end in rows[label]:
                data["y"].append(label)
                data["left"].append(start)
                data["right"].append(end)
                data["colour"].append(colours[kinds[label]])
                data["steps"].append(int(round((end - start) / self.step)))
        source = ColumnDataSource(data)
        fig.hbar(y="y", left="left", right="right", height=0.7, color="colour", source=source)
        fig.add_tools(HoverTool(tooltips=[("bit", "@y"), ("from", "@left{0.0} s"),
                                          ("to", "@right{0.0} s")]))
        self.time_figures.append(fig)
        return fig

    # ---- the paper's reconstructions

    def reconstructions(self) -> List:
        r = self.r
        out = []
        keys = [k for k in ("aie", "kf", "augkf") if r.has(f"north_{k}_m", f"east_{k}_m")]
        if keys:
            fig = figure(name="paper_track", title="Tracks reconstructed from the increment "
                         "filters (dead reckoning: θ(t0) + ΣΔθ̂, ΣΔŜ)", height=480,
                         sizing_mode="stretch_width", match_aspect=True,
                         x_axis_label="east (m)", y_axis_label="north (m)",
                         tools="pan,wheel_zoom,box_zoom,reset,save", active_scroll="wheel_zoom",
                         output_backend="canvas")
            if r.has("north_meas_m", "east_meas_m"):
                north, east = r.column("north_meas_m"), r.column("east_meas_m")
                finite = np.isfinite(north) & np.isfinite(east)
                keep = stride_indices(int(finite.sum()), SCATTER_POINTS)
                fig.scatter(east[finite][keep], north[finite][keep], size=3,
                            color=COLOURS["meas"], alpha=0.6, legend_label="GPS fixes")
            for key in keys:
                north, east = r.column(f"north_{key}_m"), r.column(f"east_{key}_m")
                keep = stride_indices(len(north), TRACK_POINTS)
                fig.line(east[keep], north[keep], color=COLOURS[key], line_width=1.5,
                         legend_label=LABELS[key])
            out.append(self.finish(fig, outside=False))
        keys = [k for k in ("aie", "kf", "augkf") if r.has(f"heading_{k}_deg")]
        if keys:
            drawn = keys + (["meas"] if r.has("heading_meas_deg") else [])
            fig, seam = self.angle_figure("paper_heading", "Heading from the increment filters",
                                          "heading (deg)",
                                          [r.column(f"heading_{k}_deg") for k in drawn])
            if r.has("heading_meas_deg"):
                self.dots(fig, self.t, in_window(r.column("heading_meas_deg"), seam), "meas",
                          "compass")
            for key in keys:
                self.line(fig, self.t, r.column(f"heading_{key}_deg"), key, seam=seam, width=1)
            out.append(self.finish(fig))
        return out


def one_toolbar(figures: List) -> List:
    """The toolbar on a section's first plot only: a toolbar is half of a plot's drawing time in
    Chromium (the sample's page: 7.6 s with one each, 3.9 s like this, on a loaded machine).
    The others keep their active tools (pan, wheel zoom on time), and the time axis is shared."""
    for fig in figures[1:]:
        fig.toolbar_location = None
    return figures


def build(replay: Replay) -> Dict[str, object]:
    """The page's Bokeh roots, by section (empty sections left out), each with its own time
    range (Builder.new_section)."""
    b = Builder(replay)
    sections = {"track": b.track()}
    b.new_section()
    sections["navigation"] = [b.heading(), b.speed(), b.course()]
    b.new_section()
    sections["inputs"] = [b.increments("surge"), b.inputs("surge"), b.increments("heading"),
                          b.inputs("heading")]
    b.new_section()
    sections["diagnostics"] = b.innovations() + [b.status_timeline()]
    b.new_section()
    sections["paper"] = b.reconstructions()
    roots = {}
    for key, content in sections.items():
        if isinstance(content, list):
            figures = one_toolbar([f for f in content if f is not None])
            content = column(figures, sizing_mode="stretch_width") if figures else None
        if content is not None:
            roots[key] = content
    return roots


def drawn_height(root) -> int:
    """The pixels a section will take once drawn (its plots' heights, and the toolbar above the
    first): the page reserves them so that a section not yet drawn is not in view too early."""
    children = getattr(root, "children", None)
    heights = [c.height or 0 for c in children] if children is not None else [root.height or 0]
    return int(sum(heights)) + 30
