"""Reading a replay's output directory for display (docs/outputs.md names every file and column).

Only the files are read, never the compiled extension, so the report runs from a plain
environment with pandas and bokeh. Every column is optional: a page shows what the files hold,
so columns added later (or a run without --trace / --every-sample) change what is drawn, not
whether it is drawn."""
from __future__ import annotations

import json
import math
import pathlib
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np
import pandas as pd

from ._errors import ReportError

#: The status bits of include/jaia_aie/status.hpp, bit -> name (python/tests/test_report.py checks
#: this table against the extension's STATUS_BITS). A bit not listed shows as "bit N".
STATUS_BITS = {
    0: "no_measurement", 1: "non_finite_state", 2: "covariance_asymmetric",
    3: "covariance_not_positive_definite", 4: "rls_covariance_not_positive_definite",
    5: "rls_gain_singular", 6: "non_finite_coefficients", 7: "input_runaway",
    8: "non_finite_input", 9: "time_went_backwards", 10: "invalid_measurement_variance",
    11: "gps_rejected", 12: "heading_rejected", 13: "sog_rejected", 14: "cog_rejected",
    15: "gps_reset", 16: "heading_reset", 17: "sog_reset", 18: "cog_reset", 19: "input_reset",
    20: "velocity_rejected", 21: "velocity_reset", 22: "navigation_diverged",
}


def bit_name(bit: int) -> str:
    return STATUS_BITS.get(bit, f"bit {bit}")


@dataclass
class Replay:
    """What one output directory holds, as read for the page."""
    directory: pathlib.Path
    summary: Dict
    estimates: pd.DataFrame
    samples: Optional[pd.DataFrame] = None
    #: From the log itself (summary.input.file), on estimates.csv's t_s clock: truth columns
    #: (true_*) and the commands (throttle_pct, rudder_pct), when the log is a readable CSV.
    log_extras: Optional[pd.DataFrame] = None
    notes: List[str] = field(default_factory=list)

    def has(self, *columns: str) -> bool:
        return all(c in self.estimates.columns for c in columns)

    def column(self, name: str) -> np.ndarray:
        return self.estimates[name].to_numpy(dtype=float)


def _read_summary(directory: pathlib.Path) -> Dict:
    path = directory / "summary.json"
    if not path.is_file():
        raise ReportError(f"{path}: not found (summary.json is written last by `jaia-aie replay`: "
                          "is this a finished replay's output directory?)")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        raise ReportError(f"{path}: cannot be read: {error}") from None
    except json.JSONDecodeError as error:
        raise ReportError(f"{path}:{error.lineno}:{error.colno}: expected JSON: {error.msg}") \
            from None


def _read_csv(path: pathlib.Path, wanted=None) -> pd.DataFrame:
    """The columns of `wanted` (a predicate on names) that the file has; every column if None.
    Reading only what is drawn keeps a 24 h log's memory to its plotted columns."""
    try:
        header = pd.read_csv(path, nrows=0).columns
        names = [c for c in header if wanted is None or wanted(c)]
        frame = pd.read_csv(path, usecols=names)
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError,
            ValueError) as error:
        raise ReportError(f"{path}: cannot be read as CSV: {error}") from None
    for name in frame.columns:
        if not (name.startswith("status_") or name == "k"):
            frame[name] = pd.to_numeric(frame[name], errors="coerce").astype(float)
    return frame


def _drawn_estimate_column(name: str) -> bool:
    # Everything but the latitude/longitude copies (the page is in local metres; the smoother's
    # are kept to place the log's true track in the same plane) and the AIE's theta coefficients.
    if name in ("lat_smooth_deg", "lon_smooth_deg"):
        return True
    return not name.startswith(("lat_", "lon_", "theta_")) and \
        name not in ("true_lat_deg", "true_lon_deg")


def _per_update_column(name: str) -> bool:
    return name == "t_s" or name.startswith(("nis_", "innovation_", "sd_innovation_", "gate_"))


def _log_extras(summary: Dict, directory: pathlib.Path, notes: List[str]) -> Optional[pd.DataFrame]:
    """Truth and commands from the log the replay read, when it is a CSV file still there."""
    source = summary.get("input", {})
    recognised = source.get("columns_recognised") or {}
    wanted = {canonical: name for canonical, name in recognised.items()
              if canonical.startswith("true_") or canonical in ("throttle_pct", "rudder_pct")}
    time_column = source.get("time_column")
    log = source.get("file")
    if not wanted or time_column not in recognised:
        return None
    if source.get("format") not in ("native", "jdv"):
        notes.append(f"truth and commands not drawn: the log's format ({source.get('format')}) "
                     "is not read by the report")
        return None
    path = pathlib.Path(log)
    if not path.is_absolute() and not path.exists():
        path = directory / path
    if not path.is_file():
        notes.append(f"truth and commands not drawn: the log {log} is not there any more")
        return None
    columns = {recognised[time_column]: "time", **{name: c for c, name in wanted.items()}}
    try:
        frame = pd.read_csv(path, usecols=list(columns), comment="#", skipinitialspace=True,
                            na_values=["nan", "null", "na", "NaN", "NULL", "NA"])
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, ValueError) as error:
        notes.append(f"truth and commands not drawn: {path}: {error}")
        return None
    frame = frame.rename(columns=columns).apply(pd.to_numeric, errors="coerce")
    seconds = frame["time"] * (1e-6 if time_column == "time_us" else 1.0)
    frame["t_s"] = seconds - float(source.get("first_grid_time_s", 0.0))
    frame = frame.drop(columns="time").dropna(subset=["t_s"]).sort_values("t_s")
    return frame.reset_index(drop=True)


def read_replay(directory) -> Replay:
    directory = pathlib.Path(directory)
    if not directory.is_dir():
        raise ReportError(f"{directory}: not a directory (give a replay's output directory)")
    summary = _read_summary(directory)
    estimates_path = directory / "estimates.csv"
    if not estimates_path.is_file():
        raise ReportError(f"{estimates_path}: not found (a replay with --stdout leaves no "
                          "estimates.csv in its directory; replay to a directory for a report)")
    estimates = _read_csv(estimates_path, _drawn_estimate_column)
    if "t_s" not in estimates.columns:
        raise ReportError(f"{estimates_path}: no column 't_s' (docs/outputs.md)")
    replay = Replay(directory, summary, estimates)
    samples_path = directory / "navigation_samples.csv"
    if samples_path.is_file():
        # Only its per-update statistics are drawn (the grid has the rest): a 24 h log's file
        # has millions of rows, so the other columns are not even parsed.
        samples = _read_csv(samples_path, _per_update_column)
        if any(_per_update_column(c) and c != "t_s" for c in samples.columns):
            replay.samples = samples
    replay.log_extras = _log_extras(summary, directory, replay.notes)
    return replay


# ---- display reduction (the numbers in the files are never changed, only thinned for drawing)

def minmax_indices(values: np.ndarray, buckets: int) -> np.ndarray:
    """Indices keeping, per bucket of consecutive samples, the first, the smallest and the
    largest finite value (a spike survives any zoom-out), and one all-NaN sample per empty
    bucket (so that a line breaks across a gap). All indices when there are few samples."""
    n = len(values)
    if n <= 3 * buckets:
        return np.arange(n)
    edges = np.linspace(0, n, buckets + 1).astype(np.int64)
    finite = np.isfinite(values)
    low = np.where(finite, values, np.inf)
    high = np.where(finite, values, -np.inf)
    keep = []
    for a, b in zip(edges[:-1], edges[1:]):
        if b <= a:
            continue
        if not finite[a:b].any():
            keep.append(a)
            continue
        keep.extend((a, a + int(np.argmin(low[a:b])), a + int(np.argmax(high[a:b]))))
    return np.unique(np.asarray(keep, dtype=np.int64))


def stride_indices(n: int, points: int) -> np.ndarray:
    """Every k-th index (and the last) so that at most about `points` remain: for tracks, whose
    neighbouring points are close, and for scattered measurements."""
    if n <= points:
        return np.arange(n)
    step = int(math.ceil(n / points))
    return np.unique(np.append(np.arange(0, n, step), n - 1))


def angle_window(*series, min_gap_deg: float = 20.0) -> float:
    """The lower edge, in (−180, 180], of the 360° window in which to draw these angles [deg]:
    the seam goes in the middle of the widest arc none of them visits, so a boat heading about
    north is drawn as one band about 0 instead of two at 0 and 360. 0 (the window [0, 360))
    where no arc of `min_gap_deg` is left free (a boat that turned every way)."""
    values = np.concatenate([np.asarray(s, float).ravel() for s in series]) if series else []
    values = np.asarray(values, float)
    values = values[np.isfinite(values)] % 360.0
    if not len(values):
        return 0.0
    visited = np.zeros(360, bool)
    visited[np.floor(values).astype(int) % 360] = True
    if visited.all():
        return 0.0
    # The longest circular run of unvisited one-degree bins: rotate so that bin 0 is visited.
    start = int(np.flatnonzero(visited)[0])
    free = ~np.roll(visited, -start)
    best_length, best_middle, run = 0, 0.0, 0
    for i, is_free in enumerate(np.append(free, False)):
        if is_free:
            run += 1
            continue
        if run > best_length:
            best_length, best_middle = run, start + i - run / 2.0
        run = 0
    if best_length < min_gap_deg:
        return 0.0
    low = best_middle % 360.0
    return low - 360.0 if low > 180.0 else low


def in_window(degrees, low: float = 0.0) -> np.ndarray:
    """Angles [deg] as drawn in the window [low, low + 360) (angle_window)."""
    return (np.asarray(degrees, float) - low) % 360.0 + low


def break_seam(t: np.ndarray, degrees: np.ndarray, low: float = 0.0):
    """Angles drawn in the window [low, low + 360) (angle_window), with NaN inserted where they
    wrap, so that no line crosses the plot."""
    degrees = in_window(degrees, low)
    wraps = np.flatnonzero(np.abs(np.diff(degrees)) > 180.0) + 1
    return np.insert(t, wraps, np.nan), np.insert(degrees, wraps, np.nan)


def status_runs(t: np.ndarray, words, step: float, min_gap: float):
    """{bit: [(start, end), ...]}: the intervals where each bit of a status word was set, runs
    closer than `min_gap` merged (the display's resolution), each at least one step long."""
    values = pd.to_numeric(pd.Series(words), errors="coerce").fillna(0).astype(np.uint64)
    values = values.to_numpy()
    out = {}
    present = int(np.bitwise_or.reduce(values)) if len(values) else 0
    for bit in range(64):
        if not present >> bit & 1:
            continue
        set_times = t[(values >> np.uint64(bit)) & np.uint64(1) == 1]
        breaks = np.flatnonzero(np.diff(set_times) > max(min_gap, 1.5 * step)) + 1
        starts = set_times[np.r_[0, breaks]]
        ends = set_times[np.r_[breaks - 1, len(set_times) - 1]] + step
        out[bit] = list(zip(starts.tolist(), ends.tolist()))
    return out


def chi_square_quantile(probability: float, dof: int) -> float:
    """The χ² quantile for 1 or 2 degrees of freedom (the gates' sizes: a scalar sensor, a fix).
    dof 2: −2 ln(1 − p) exactly; dof 1: the square of the normal quantile, by bisection of erf."""
    if dof == 2:
        return -2.0 * math.log(1.0 - probability)
    low, high = 0.0, 40.0
    for _ in range(200):
        middle = 0.5 * (low + high)
        if math.erf(middle / math.sqrt(2.0)) < probability:
            low = middle
        else:
            high = middle
    return low * low
