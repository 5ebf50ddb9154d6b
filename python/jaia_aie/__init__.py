"""jaia_aie: adaptive input estimation for small marine vehicles, from Python.

The filters of the C++ header library (``AdaptiveInputEstimator``, ``KalmanFilter``,
``AugmentedKalmanFilter``, ``NavigationFilter``) and the commands of ``jaia-aie`` as functions:
``replay`` (a pandas DataFrame with the columns of estimates.csv, and summary.json as a dict),
``evaluate``, ``identify_step``, ``identify_ramp``, ``simulate`` and ``tune``; ``report``
writes the HTML page of a replay's output directory (``jaia-aie report``, docs/report.md). Bad input raises
``InputError`` (a ``ValueError``) with the command's message (``file:line:column: ...``).
Fleet batches on Dask: ``jaia_aie.batch``. See docs/python.md.
"""
from __future__ import annotations

import enum
import json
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

__all__ = [
    "AdaptiveInputEstimator", "AugmentedKalmanFilter", "Config", "InputError", "KalmanFilter",
    "NavigationFilter", "NavigationFilterWithCompassBias", "Status", "estimates_columns",
    "evaluate", "identify_ramp", "identify_step", "replay", "report", "simulate", "tune",
]
#: project(VERSION) in the repository's CMakeLists.txt, compiled into the extension module.
__version__ = _core.__version__

#: The status bits every step returns (jaia_aie/status.hpp): ``Status(aie.step(y))``.
Status = enum.IntFlag("Status", {name.upper(): bit for name, bit in _core.STATUS_BITS.items()})

ConfigLike = Union[None, dict, str, "os.PathLike[str]", Config]
_DATAFRAME_SOURCE = "<DataFrame>"


def _config(config: ConfigLike) -> Any:
    """Validates once (a Config passes through), so errors surface before any work."""
    return config if isinstance(config, Config) else Config(config)


class _LogFile:
    """A path as is, or a DataFrame written to a temporary CSV file (removed on exit).

    Errors that name the temporary file name ``<DataFrame>`` instead."""

    def __init__(self, log: Any):
        self.log, self.path, self._temporary = log, None, None

    def __enter__(self) -> str:
        if isinstance(self.log, (str, os.PathLike)):
            self.path = os.fspath(self.log)
        else:  # a pandas DataFrame (float repr round-trips every double exactly)
            handle, self._temporary = tempfile.mkstemp(prefix="jaia-aie-", suffix=".csv")
            with os.fdopen(handle, "w", newline="") as out:
                self.log.to_csv(out, index=False, lineterminator="\n")
            self.path = self._temporary
        return self.path

    def rename(self, text: str) -> str:
        return text.replace(self._temporary, _DATAFRAME_SOURCE) if self._temporary else text

    def __exit__(self, kind, error, traceback) -> bool:
        if self._temporary:
            os.unlink(self._temporary)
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
    stderr (they are in the summary either way).
    """
    import pandas as pd

    cfg = _config(config)
    with _LogFile(log) as path:
        result = _core.replay(path, cfg, trace, warnings)
    summary = json.loads(result["summary"])
    if not isinstance(log, (str, os.PathLike)):
        summary["input"]["file"] = _DATAFRAME_SOURCE
    summary["fault_warnings"] = list(result["fault_warnings"])
    return pd.DataFrame(result["columns"], copy=False), summary


def evaluate(log: Any, config: ConfigLike = None, *, compare_measurements: bool = False,
             warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie evaluate --json``: RMS errors against the log's ground truth, as a dict.

    With ``compare_measurements`` the dict is ``{"gps_difference": ..., "sog": ...}``. The
    human-readable table is under the key ``"table"``."""
    cfg = _config(config)
    with _LogFile(log) as path:
        result = _core.evaluate(path, cfg, compare_measurements, warnings)
    out = json.loads(result["json"])
    out["table"] = result["table"]
    return out


def _identify(step: bool, data: Any, input: Optional[float], column: Optional[str],
              t0: Optional[float], fit_initial_rate: bool, initial_rate: float,
              sigma: Optional[float], loss: str, loss_scale: Optional[float], gain: float,
              physical: bool, nominal_input: Optional[float]) -> Dict[str, Any]:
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
    return json.loads(text)


def identify_step(data: Any, *, input: Optional[float] = None, column: Optional[str] = None,
                  t0: Optional[float] = None, fit_initial_rate: bool = False,
                  initial_rate: float = 0.0, sigma: Optional[float] = None, loss: str = "none",
                  loss_scale: Optional[float] = None, gain: float = 1.0, physical: bool = False,
                  nominal_input: Optional[float] = None) -> Dict[str, Any]:
    """``jaia-aie identify step --json``: the surge model from a step test.

    ``data``: a CSV path or a DataFrame with ``time_s`` and ``speed_mps`` (or ``distance_m``).
    The arguments are the command's flags, in its units. Returns the report as a dict, plus
    ``"model_fragment"``: the configuration fragment ``-o`` writes."""
    return _identify(True, data, input, column, t0, fit_initial_rate, initial_rate, sigma, loss,
                     loss_scale, gain, physical, nominal_input)


def identify_ramp(data: Any, *, input: Optional[float] = None, column: Optional[str] = None,
                  t0: Optional[float] = None, fit_initial_rate: bool = False,
                  initial_rate: float = 0.0, sigma: Optional[float] = None, loss: str = "none",
                  loss_scale: Optional[float] = None, gain: float = 1.0, physical: bool = False,
                  nominal_input: Optional[float] = None) -> Dict[str, Any]:
    """``jaia-aie identify ramp --json``: the heading model from a fixed-rudder ramp test.

    ``data``: a CSV path or a DataFrame with ``time_s`` and ``heading_deg`` (or
    ``yaw_rate_dps``); ``sigma``, ``loss_scale`` and ``initial_rate`` in degrees, as the
    command's flags."""
    return _identify(False, data, input, column, t0, fit_initial_rate, initial_rate, sigma, loss,
                     loss_scale, gain, physical, nominal_input)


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
         keep_measurement: bool = False, lead: int = 1, warnings: bool = True) -> Dict[str, Any]:
    """``jaia-aie tune``: each channel's noise, AIE and augmented-KF settings from the log's own
    measurements (maximum predictive likelihood; no ground truth; docs/tuning.md).

    ``log``: a path or a DataFrame, as for ``replay``; ``config``: the base configuration;
    ``channels``: "surge", "heading", "nav", a comma-separated list or an iterable of names
    (default: as the command, both channels and the navigation filter when the log has 300
    fixes or more); ``keep_measurement`` and ``lead`` are the command's ``--keep-measurement`` and
    ``--lead``. Returns what ``tune --json`` prints (``channels``: per channel the ``chosen``
    values, the ``objective`` before and after and the ``evaluations``; ``evaluations``;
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
