"""jaia_aie: adaptive input estimation for small marine vehicles, from Python.

The filters of the C++ header library (``AdaptiveInputEstimator``, ``KalmanFilter``,
``AugmentedKalmanFilter``, ``NavigationFilter``) and the commands of ``jaia-aie`` as functions:
``replay`` (a pandas DataFrame with the columns of estimates.csv, and summary.json as a dict),
``evaluate``, ``identify_step``, ``identify_ramp``, ``simulate`` and ``tune``; ``report``
writes the HTML page of a replay's output directory (``jaia-aie report``, docs/report.md). Bad input raises
``InputError`` (a ``ValueError``) with the command's message (``file:line:column: ...``).
The pipeline's tangent plane, angle helpers and grid rule: ``TangentPlane``,
``angle_difference_deg`` (and ``_rad``, ``wrap_360``, ``wrap_180``, ``wrap_pi``) and ``resample``.
Fleet batches on Dask: ``jaia_aie.batch``. See docs/python.md.
"""
from __future__ import annotations

import enum
import json
import numbers
import os
import tempfile
from typing import Any, Dict, Iterable, Optional, Tuple, Union

from . import _core
from ._core import (
    AdaptiveInputEstimator,
    AugmentedKalmanFilter,
    Config,
    InputError,
    KalmanFilter,
    NavigationFilter,
    NavigationFilterWithCompassBias,
)
from ._geometry import (
    TangentPlane,
    angle_difference_deg,
    angle_difference_rad,
    resample,
    wrap_180,
    wrap_360,
    wrap_pi,
)

__all__ = [
    "AdaptiveInputEstimator", "AugmentedKalmanFilter", "Config", "InputError", "KalmanFilter",
    "NavigationFilter", "NavigationFilterWithCompassBias", "Status", "estimates_columns",
    "evaluate", "identify_ramp", "identify_step", "replay", "report", "simulate", "tune",
    "TangentPlane", "angle_difference_deg", "angle_difference_rad", "resample", "wrap_180",
    "wrap_360", "wrap_pi",
]
#: project(VERSION) in the repository's CMakeLists.txt, compiled into the extension module.
__version__ = _core.__version__

class _StatusBits(enum.IntFlag):
    """IntFlag whose str and repr name the bits (Python 3.11's IntFlag prints a bare number)."""

    def _names(self) -> str:
        names = [bit.name for bit in type(self) if bit.value and bit in self]
        rest = int(self) & ~sum(bit.value for bit in type(self) if bit in self)
        if rest:
            names.append(hex(rest))
        return "|".join(names) if names else "OK"

    def __str__(self) -> str:
        return self._names()

    def __repr__(self) -> str:
        return f"<Status.{self._names()}: {int(self)}>"


#: The status bits every step returns (jaia_aie/status.hpp): ``Status(aie.step(y))``;
#: ``str(Status(129))`` names the bits, ``"OK"`` for none.
Status = _StatusBits("Status", {name.upper(): bit for name, bit in _core.STATUS_BITS.items()},
                     module=__name__)


def __getattr__(name: str) -> Any:
    # jaia_aie.batch after a plain `import jaia_aie`, without importing Dask until it is used.
    if name == "batch":
        import importlib

        return importlib.import_module(".batch", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _float_array(values: Any, argument: str) -> Any:
    """ArrayLike as the stubs say: a list, a pandas Series, an integer or non-contiguous array
    becomes a contiguous float64 array (a number: one element); anything else is a TypeError
    naming the argument."""
    import numpy as np

    try:
        array = np.ascontiguousarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{argument}: expected a 1-D array of numbers ({error})") from None
    if array.ndim == 0:
        array = array.reshape(1)
    if array.ndim != 1:
        raise TypeError(f"{argument}: expected a 1-D array of numbers, got shape {array.shape}")
    return array


def _accept_array_likes(cls: type, arrays: Tuple[str, ...], passed_as_is: Tuple[str, ...]) -> None:
    """Wraps cls.run: each argument named in `arrays` goes through _float_array; those in
    `passed_as_is` (flags, a scalar overload's number, None) are handed on unchanged."""
    import functools

    original = cls.run
    names = arrays + passed_as_is

    def convert(name: str, value: Any) -> Any:
        if name in passed_as_is and (value is None or isinstance(value, bool)):
            return value
        if name in passed_as_is and isinstance(value, numbers.Real):
            return float(value)  # numpy scalars included
        if name in arrays and value is not None:
            return _float_array(value, name)
        return value

    @functools.wraps(original)
    def run(self, *args, **kwargs):
        args = [convert(names[i], a) if i < len(names) else a for i, a in enumerate(args)]
        kwargs = {k: convert(k, v) for k, v in kwargs.items()}
        return original(self, *args, **kwargs)

    cls.run = run


_accept_array_likes(AdaptiveInputEstimator, ("measurements",), ("coefficients",))
# KalmanFilter.run(measurements, inputs): inputs is an array, or one number (or None) for all.
_accept_array_likes(KalmanFilter, ("measurements", "inputs"), ("inputs",))
_accept_array_likes(AugmentedKalmanFilter, ("measurements",), ())
_accept_array_likes(NavigationFilter, (
    "time", "north", "east", "gps_variance", "heading", "heading_variance", "sog", "sog_variance",
    "cog", "cog_variance", "speed_input", "yaw_input", "yaw_command", "speed_command"), ())

ConfigLike = Union[None, dict, str, "os.PathLike[str]", Config]
_DATAFRAME_SOURCE = "<DataFrame>"


def _config_json(config: dict) -> str:
    """A configuration dict as JSON text for the C++ parser: numpy scalars and arrays become
    numbers and lists; a value JSON cannot hold (NaN, infinity, another type) is an InputError
    naming its key, as a file's would be."""
    import math

    def plain(value: Any, key: str) -> Any:
        if isinstance(value, dict):
            return {str(k): plain(v, f"{key}.{k}" if key else str(k)) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v, f"{key}[{i}]") for i, v in enumerate(value)]
        if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy
            return plain(value.tolist(), key)
        if isinstance(value, bool) or value is None or isinstance(value, str):
            return value
        if isinstance(value, numbers.Integral):
            return int(value)
        if isinstance(value, numbers.Real):
            if not math.isfinite(value):
                raise InputError(f"<config>: key '{key}': expected a finite number, got {value}")
            return float(value)
        raise InputError(f"<config>: key '{key}': expected a number, string, bool, list or "
                         f"object, got {type(value).__name__}")

    return json.dumps(plain(config, ""), allow_nan=False)


def _config(config: ConfigLike) -> Any:
    """Validates once (a Config passes through), so errors surface before any work."""
    return config if isinstance(config, Config) else Config(config)


def _check_csv_text(frame: Any) -> None:
    """The log dialect has no quoting (docs/outputs.md): a column name or a text cell holding a
    comma, a quote or a line break cannot be written as one cell, so it is named here rather
    than found later as a wrong count of fields."""
    bad = (",", '"', "\n", "\r")
    for name in frame.columns:
        if any(c in str(name) for c in bad):
            raise InputError(f"{_DATAFRAME_SOURCE}: column name {str(name)!r} holds a comma, quote "
                             "or line break, which a log's CSV cannot carry: rename the column")
    for name in frame.columns:
        column = frame[name]
        if column.dtype.kind not in "OSU":
            continue
        text = column.astype(str)
        holds = text.str.contains('[,"\r\n]', regex=True)
        if holds.any():
            row = int(holds.to_numpy().nonzero()[0][0])
            raise InputError(f"{_DATAFRAME_SOURCE}: column {str(name)!r}, row {row}: text "
                             f"{text.iloc[row]!r} holds a comma, quote or line break, which a "
                             "log's CSV cannot carry: drop the column (the reader ignores text "
                             "columns it does not know) or replace those characters")


class _LogFile:
    """A path as is, or a DataFrame written to a temporary CSV file (removed on exit).

    Errors that name the temporary file name ``<DataFrame>`` instead."""

    def __init__(self, log: Any):
        self.log, self.path, self._temporary = log, None, None
        self._directory, self._shown = None, _DATAFRAME_SOURCE

    def __enter__(self) -> str:
        if isinstance(self.log, (str, bytes, os.PathLike)):
            self.path = os.fsdecode(self.log)
            try:
                self.path.encode("utf-8")
            except UnicodeEncodeError:
                # A name that is not UTF-8 (bytes such as 0xFF, surrogate-escaped by Python): the
                # C++ side takes UTF-8 text, so it reads the log through a link with a plain name,
                # and messages name the log as Python would print it.
                self._directory = tempfile.mkdtemp(prefix="jaia-aie-")
                self._temporary = os.path.join(self._directory, "log" + os.path.splitext(
                    self.path)[1].encode("utf-8", "replace").decode("utf-8"))
                os.symlink(os.path.abspath(self.path), self._temporary)
                self._shown = repr(self.path)[1:-1]
                self.path = self._temporary
        else:  # a pandas DataFrame (float repr round-trips every double exactly)
            if not hasattr(self.log, "to_csv") or not hasattr(self.log, "columns"):
                raise TypeError("log: expected a path (str, bytes or os.PathLike) or a pandas "
                                f"DataFrame, got {type(self.log).__name__}")
            _check_csv_text(self.log)
            handle, self._temporary = tempfile.mkstemp(prefix="jaia-aie-", suffix=".csv")
            with os.fdopen(handle, "w", newline="") as out:
                self.log.to_csv(out, index=False, lineterminator="\n")
            self.path = self._temporary
        return self.path

    @property
    def renamed(self) -> bool:
        return self._temporary is not None

    def rename(self, text: str) -> str:
        return text.replace(self._temporary, self._shown) if self._temporary else text

    def __exit__(self, kind, error, traceback) -> bool:
        if self._temporary:
            os.unlink(self._temporary)
            if self._directory:
                os.rmdir(self._directory)
            if isinstance(error, InputError):
                raise InputError(self.rename(str(error))) from None
        return False


def estimates_columns(config: ConfigLike = None, trace: bool = False) -> list:
    """The column names of estimates.csv for a configuration (the C++ column table)."""
    return _core.estimates_header(_config(config), trace).split(",")


def replay(log: Any, config: ConfigLike = None, *, trace: bool = False,
           warnings: bool = True) -> Tuple["pandas.DataFrame", Dict[str, Any]]:
    """``jaia-aie replay`` in memory: ``(estimates, summary)``.

    ``log`` is a path to a log (CSV as the command reads it) or a pandas DataFrame with a log's
    columns. ``estimates`` has exactly the columns of estimates.csv, in order, with the same
    numbers (float64, NaN for an empty cell; ``k`` and the status words int64); ``summary`` is
    what summary.json holds, without ``outputs`` (no file is written). ``trace`` adds the AIE's
    innovations and coefficients; ``warnings`` prints the reader's and filters' warnings to
    stderr (they are in the summary either way: ``input.warnings`` and ``warnings``).
    """
    import pandas as pd

    cfg = _config(config)
    log_file = _LogFile(log)
    with log_file as path:
        result = _core.replay(path, cfg, trace, warnings)
    summary = json.loads(result["summary"])
    if log_file.renamed:  # a DataFrame's temporary file, or a link to a name that is not UTF-8
        summary["input"]["file"] = log_file.rename(summary["input"]["file"])
        summary["input"]["warnings"] = [log_file.rename(w) for w in summary["input"]["warnings"]]
    return pd.DataFrame(result["columns"], copy=False), summary


def _withhold_blocks(withhold: Union[bool, Tuple[float, float]]) -> Tuple[Optional[float], ...]:
    """(block_s, period_s) for evaluate_withheld; (None, None): the command's default blocks."""
    if withhold is True:
        return None, None
    try:
        if isinstance(withhold, (str, bytes)):
            raise TypeError
        block_s, period_s = withhold  # type: ignore[misc]
        return float(block_s), float(period_s)
    except (TypeError, ValueError):
        raise InputError("withhold: expected True or (block_s, period_s), got "
                         f"{withhold!r}") from None


def evaluate(log: Any, config: ConfigLike = None, *, compare_measurements: bool = False,
             withhold: Union[None, bool, Tuple[float, float]] = None,
             warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie evaluate --json``: RMS errors against the log's ground truth, as a dict.

    With ``compare_measurements`` the dict is ``{"gps_difference": ..., "sog": ...}``. With
    ``withhold`` (``True``, or ``(block_s, period_s)`` for ``--withhold-blocks``) a log without
    truth is scored against its own fixes hidden in blocks, as ``evaluate --withhold --json``.
    The human-readable table is under the key ``"table"``."""
    cfg = _config(config)
    withheld = withhold is not None and withhold is not False
    if withheld and compare_measurements:
        raise InputError("compare_measurements: not with withhold, which scores the "
                         "configuration's surge measurement alone")
    blocks = _withhold_blocks(withhold) if withheld else None
    with _LogFile(log) as path:
        if blocks is not None:
            result = _core.evaluate_withheld(path, cfg, *blocks, warnings)
        else:
            result = _core.evaluate(path, cfg, compare_measurements, warnings)
    out = json.loads(result["json"])
    out["table"] = result["table"]
    return out


def _identify(step: bool, data: Any, input: Optional[float], column: Optional[str],
              t0: Optional[float], fit_initial_rate: bool, initial_rate: float,
              sigma: Optional[float], loss: str, loss_scale: Optional[float], gain: float,
              physical: bool, nominal_input: Optional[float],
              warnings: bool) -> Dict[str, Any]:
    arguments = _core.FitArguments()
    arguments.input, arguments.t0, arguments.sigma = input, t0, sigma
    arguments.loss, arguments.loss_scale, arguments.gain = loss, loss_scale, gain
    arguments.column, arguments.fit_initial_rate = column or "", fit_initial_rate
    arguments.initial_rate, arguments.physical = initial_rate, physical
    arguments.nominal_input = nominal_input
    if isinstance(data, (str, os.PathLike)):
        text = _core.identify(step, os.fspath(data), "", arguments)
    else:
        text = _core.identify(step, _DATAFRAME_SOURCE,
                              data.to_csv(index=False, lineterminator="\n"), arguments)
    report = json.loads(text)
    if warnings:  # as the command: on standard error, and in the report either way
        import sys

        for warning in report["warnings"]:
            print(f"jaia-aie: warning: {warning}", file=sys.stderr)
    return report


def identify_step(data: Any, *, input: Optional[float] = None, column: Optional[str] = None,
                  t0: Optional[float] = None, fit_initial_rate: bool = False,
                  initial_rate: float = 0.0, sigma: Optional[float] = None, loss: str = "none",
                  loss_scale: Optional[float] = None, gain: float = 1.0, physical: bool = False,
                  nominal_input: Optional[float] = None,
                  warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie identify step --json``: the surge model from a step test.

    ``data``: a CSV path or a DataFrame with ``time_s`` and ``speed_mps`` (or ``distance_m``).
    The arguments are the command's flags, in its units. Returns the report as a dict, plus
    ``"model_fragment"``: the configuration fragment ``-o`` writes. ``warnings`` prints the
    report's ``warnings`` (a negative b: docs/identification.md) to stderr, as the command does."""
    return _identify(True, data, input, column, t0, fit_initial_rate, initial_rate, sigma, loss,
                     loss_scale, gain, physical, nominal_input, warnings)


def identify_ramp(data: Any, *, input: Optional[float] = None, column: Optional[str] = None,
                  t0: Optional[float] = None, fit_initial_rate: bool = False,
                  initial_rate: float = 0.0, sigma: Optional[float] = None, loss: str = "none",
                  loss_scale: Optional[float] = None, gain: float = 1.0, physical: bool = False,
                  nominal_input: Optional[float] = None,
                  warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie identify ramp --json``: the heading model from a fixed-rudder ramp test.

    ``data``: a CSV path or a DataFrame with ``time_s`` and ``heading_deg`` (or
    ``yaw_rate_dps``); ``sigma``, ``loss_scale`` and ``initial_rate`` in degrees, as the
    command's flags."""
    return _identify(False, data, input, column, t0, fit_initial_rate, initial_rate, sigma, loss,
                     loss_scale, gain, physical, nominal_input, warnings)


def simulate(scenario: Any = None, *, seed: Optional[int] = None, mission: Optional[str] = None,
             duration_s: Optional[float] = None, time_us: bool = False,
             as_text: bool = False) -> Any:
    """``jaia-aie simulate``: a simulated log with ground truth, as a DataFrame.

    ``scenario``: None (defaults), a dict with the scenario file's keys or a path. ``as_text``
    returns the CSV text the command writes, byte for byte, instead."""
    import io

    from ._csv import read_csv_exact

    text = _core.simulate(scenario, seed, mission, duration_s, time_us)
    if as_text:
        return text
    return read_csv_exact(io.StringIO(text))


def tune(log: Any, config: ConfigLike = None, channels: Union[None, str, Iterable[str]] = None, *,
         keep_measurement: bool = False, lead: Optional[int] = None,
         warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie tune``: each channel's noise, AIE and augmented-KF settings from the log's own
    measurements (maximum predictive likelihood; no ground truth; docs/tuning.md).

    ``log``: a path or a DataFrame, as for ``replay``; ``config``: the base configuration;
    ``channels``: "surge", "heading", "nav", a comma-separated list or an iterable of names
    (default: as the command, both channels and the navigation filter when the log has 300
    fixes or more); ``keep_measurement`` and ``lead`` are the command's ``--keep-measurement`` and
    ``--lead`` (``None``: the command's default). Returns what ``tune --json`` prints
    (``channels``: per channel the ``chosen`` values, the ``objective`` before and after and the
    ``evaluations``; ``evaluations``;
    ``wall_time_s``) plus ``"config"``: the tuned configuration, equal to the file ``-o`` writes
    (``jaia_aie.Config(result["config"])`` or ``replay(log, result["config"])`` use it). A log
    with too few measurements of a channel (200) raises ``InputError``."""
    cfg = _config(config)
    if channels is None:
        names = ""  # the command's default: both channels, and nav when the log has enough fixes
    elif isinstance(channels, str):
        names = channels
    else:
        names = ",".join(channels)
    with _LogFile(log) as path:
        result = _core.tune(path, cfg, names, keep_measurement, lead, warnings)
    report = json.loads(result["report"])
    report["config"] = json.loads(result["config"])
    return report


def report(out_dir: Union[str, "os.PathLike[str]"],
           path: Union[None, str, "os.PathLike[str]"] = None) -> str:
    """``jaia-aie report OUT_DIR``: writes OUT_DIR/report.html (or ``path``), the interactive
    page of a replay's output directory (``jaia-aie replay -o OUT_DIR``; docs/report.md), and
    returns its path. Needs bokeh (the ``report`` extra). A directory that is not a finished
    replay raises ``InputError``."""
    import jaia_aie_report

    try:
        return str(jaia_aie_report.write_report(out_dir, path))
    except jaia_aie_report.ReportError as error:
        raise InputError(str(error)) from None
