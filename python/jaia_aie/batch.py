"""Fleet batches on Dask: replay, evaluate or tune many logs, one DataFrame keyed by log.

    from jaia_aie import batch
    table = batch.replay(sorted(glob.glob("fleet/*.csv")))             # a local cluster
    table = batch.evaluate(logs, address="tcp://scheduler:8786")       # a real cluster
    table, configs = batch.tune(logs, configs=True)                    # one tuned config per log
    page = batch.report(sorted(glob.glob("out/*/")))   # each report.html and out/fleet.html

Each log is one task; the C++ work releases the GIL, so threads of one worker run in parallel.
With no ``client`` or ``address`` a ``distributed.LocalCluster`` is started for the call and
closed after it. ``report`` runs in this process (it reads files and writes pages).
"""
from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Tuple, Union

import pandas as pd

import jaia_aie

Logs = Union[Iterable[Any], Mapping[str, Any]]


def _keyed(logs: Logs) -> List[Tuple[str, Any]]:
    """(key, log) pairs: a mapping as given, paths keyed by their text."""
    if isinstance(logs, Mapping):
        return [(str(key), log) for key, log in logs.items()]
    pairs = []
    for log in logs:
        if not isinstance(log, (str, os.PathLike)):
            raise TypeError("batch: give paths, or a mapping {key: path or DataFrame}")
        pairs.append((os.fspath(log), log))
    return pairs


def _portable_config(config: Any) -> Any:
    """A value every worker can rebuild the configuration from (a Config does not pickle)."""
    if isinstance(config, jaia_aie.Config):
        return json.loads(config.to_json())
    if isinstance(config, os.PathLike):
        return os.fspath(config)
    return config


def _flatten(document: Dict[str, Any]) -> Dict[str, Any]:
    """Nested dicts as dotted columns ("innovation_rms.aie.surge")."""
    return pd.json_normalize(document, sep=".").iloc[0].to_dict()


#: The parts of summary.json that describe a replay's result (the rest repeats the inputs).
SUMMARY_PARTS = ("grid", "steps_without_measurement", "innovation_rms", "status_counts", "truth")
#: Of its navigation section, the results per log: the log-likelihood (to compare configurations
#: log by log), the divergences, and per sensor these (its noise and times repeat the inputs).
NAVIGATION_SENSOR_RESULTS = ("fused", "rejected", "mean_nis", "log_likelihood")


def _navigation_results(navigation: Dict[str, Any]) -> Dict[str, Any]:
    out = {"log_likelihood": navigation.get("log_likelihood"),
           "divergence": {"count": (navigation.get("divergence") or {}).get("count")},
           "sensors": {name: {k: sensor.get(k) for k in NAVIGATION_SENSOR_RESULTS}
                       for name, sensor in (navigation.get("sensors") or {}).items()}}
    return {k: v for k, v in out.items() if v is not None}


def _error_text(error: Exception) -> str:
    """An InputError's message as it is; any other error with its type, so it is not taken for
    a bad log's message."""
    if isinstance(error, jaia_aie.InputError):
        return str(error)
    return f"{type(error).__name__}: {error}"


class StoppedByInterrupt(Exception):
    """A cluster task stopped by a Ctrl-C of the calling thread (_run asks the C++ work to stop).
    The C++ work raises KeyboardInterrupt, a BaseException, which would take down the cluster's
    worker thread or event loop, and closing the cluster would then wait for ever: in the
    cluster it is this ordinary error; the calling thread raises KeyboardInterrupt."""


def _replay_task(key: str, log: Any, config: Any, estimates: bool, errors: str) -> Any:
    try:
        frame, summary = jaia_aie.replay(log, config, warnings=False)
    except KeyboardInterrupt:
        raise StoppedByInterrupt(key) from None
    except Exception as error:  # recorded per log: one bad log never loses the batch
        if errors == "raise":
            raise
        return {"error": _error_text(error)}, None
    parts = {part: summary[part] for part in SUMMARY_PARTS if part in summary}
    if "navigation" in summary:
        parts["navigation"] = _navigation_results(summary["navigation"])
    row = _flatten(parts)
    row["input.rows"] = summary["input"]["rows"]
    row["input.fixes"] = summary["input"]["fixes"]
    row["warnings"] = len(summary["input"]["warnings"]) + len(summary["warnings"])
    return row, (frame if estimates else None)


def _evaluate_task(key: str, log: Any, config: Any, compare: bool, withhold: Any,
                   errors: str) -> Any:
    try:
        result = jaia_aie.evaluate(log, config, compare_measurements=compare, withhold=withhold,
                                   warnings=False)
    except KeyboardInterrupt:
        raise StoppedByInterrupt(key) from None
    except Exception as error:  # recorded per log: one bad log never loses the batch
        if errors == "raise":
            raise
        return {"error": _error_text(error)}, None
    result.pop("table")
    row = _flatten(result)
    for key in [key for key in row if key.split(".")[-1] == "warnings"]:
        row[key] = len(row[key])  # a count per log, as the replay rows' "warnings"
    return row, None


def _tune_task(key: str, log: Any, config: Any, channels: Any, keep_measurement: bool,
               lead: Optional[int], errors: str) -> Any:
    try:
        result = jaia_aie.tune(log, config, channels, keep_measurement=keep_measurement,
                               lead=lead, warnings=False)
    except KeyboardInterrupt:
        raise StoppedByInterrupt(key) from None
    except Exception as error:  # recorded per log: one bad log never loses the batch
        if errors == "raise":
            raise
        return {"error": _error_text(error)}, None
    tuned = result.pop("config")
    return _flatten(result), tuned


def _run(task: Callable, logs: Logs, arguments: Tuple, client: Any, address: Optional[str],
         cluster_options: Optional[Dict[str, Any]]) -> List[Tuple[str, Any]]:
    from distributed import Client, LocalCluster

    pairs = _keyed(logs)
    own_cluster = None
    if client is None:
        if address is not None:
            client = Client(address)
        else:
            options = {"processes": False, "dashboard_address": "127.0.0.1:0"}
            options.update(cluster_options or {})
            own_cluster = LocalCluster(**options)
            client = Client(own_cluster)
    futures: List[Any] = []
    try:
        futures = [client.submit(task, key, log, *arguments, key=f"jaia-aie-{i}-{key}",
                                 pure=False) for i, (key, log) in enumerate(pairs)]
        results = client.gather(futures)
    except KeyboardInterrupt:
        # Ctrl-C reaches this thread only: the C++ work in the cluster's threads is told to stop
        # too, so closing the cluster does not wait for whole tunes; the tasks not yet started are
        # cancelled first (one started after the request would run whole).
        client.cancel(futures)
        jaia_aie._core.request_interrupt()
        raise
    finally:
        if own_cluster is not None or address is not None:
            client.close()
        if own_cluster is not None:
            own_cluster.close()
    return [(key, result) for (key, _), result in zip(pairs, results)]


def _table(results: List[Tuple[str, Any]]) -> pd.DataFrame:
    rows = {key: row for key, (row, _) in results}
    table = pd.DataFrame.from_dict(rows, orient="index")
    table.index.name = "log"
    return table


def replay(logs: Logs, config: Any = None, *, estimates: bool = False, client: Any = None,
           address: Optional[str] = None, errors: str = "raise",
           cluster_options: Optional[Dict[str, Any]] = None) -> Any:
    """Replays every log on Dask; one row per log (index ``log``), summary.json's results as
    dotted columns (``grid.steps``, ``innovation_rms.aie.surge``, ``truth.rmse...``).

    ``logs``: paths, or a mapping {key: path or DataFrame}. ``config`` as for
    ``jaia_aie.replay`` (one for all logs). ``client``: a ``distributed.Client`` to use;
    ``address``: a scheduler to connect to; neither: a ``LocalCluster(**cluster_options)``
    (threads; dashboard on a free loopback port) for this call. ``errors="record"`` puts a log's error (its InputError's
    message, or any other exception as ``Type: message``) in an ``error`` column instead of
    raising. ``estimates=True`` returns ``(table, estimates)`` with
    every log's estimates concatenated, indexed by (log, row)."""
    results = _run(_replay_task, logs, (_portable_config(config), estimates, errors), client,
                   address, cluster_options)
    table = _table(results)
    if not estimates:
        return table
    frames = {key: frame for key, (_, frame) in results if frame is not None}
    combined = pd.concat(frames, names=["log", "row"]) if frames else pd.DataFrame()
    return table, combined


def evaluate(logs: Logs, config: Any = None, *, compare_measurements: bool = False,
             withhold: Any = None, client: Any = None, address: Optional[str] = None,
             errors: str = "raise",
             cluster_options: Optional[Dict[str, Any]] = None) -> pd.DataFrame:
    """Evaluates every log against its ground truth on Dask; one row per log, the JSON of
    ``jaia-aie evaluate --json`` as dotted columns (``rmse.dS_m.aie``, ...); with ``withhold``
    (as for ``jaia_aie.evaluate``) against each log's own hidden fixes
    (``withheld.position_rmse_m.nav``, ...). Other arguments as for ``replay``."""
    results = _run(_evaluate_task, logs,
                   (_portable_config(config), compare_measurements, withhold, errors), client,
                   address, cluster_options)
    return _table(results)


def tune(logs: Logs, config: Any = None, channels: Any = None, *, keep_measurement: bool = False,
         lead: Optional[int] = None, configs: bool = False, client: Any = None,
         address: Optional[str] = None, errors: str = "raise",
         cluster_options: Optional[Dict[str, Any]] = None) -> Any:
    """Tunes every log on Dask (``jaia_aie.tune``, one task per log); one row per log, what
    ``jaia-aie tune --json`` prints as dotted columns (``channels.surge.chosen.aie.Rd``,
    ``channels.heading.objective.aie.after``, ``evaluations``, ``wall_time_s``; a list such as
    V1 stays one cell). ``config`` is the base configuration of every log; ``channels``,
    ``keep_measurement`` and ``lead`` as for ``jaia_aie.tune``. ``configs=True`` returns
    ``(table, {log: tuned configuration dict})``, each equal to what ``tune -o`` writes; a log
    whose error was recorded has none. Other arguments as for ``replay``."""
    results = _run(_tune_task, logs,
                   (_portable_config(config), channels, keep_measurement, lead, errors), client,
                   address, cluster_options)
    table = _table(results)
    if not configs:
        return table
    return table, {key: tuned for key, (_, tuned) in results if tuned is not None}


def report(out_dirs: Iterable[Any], path: Any = None) -> str:
    """The fleet page (``jaia-aie report DIR...``, docs/report.md): writes each replay output
    directory's report.html and one sortable page with a row per log (key figures, warnings)
    linking to them; by default fleet.html in the directories' common parent. Returns its path.
    Directories that cannot be read get a row with their error, and then ``InputError`` is
    raised naming them (after the page is written)."""
    import jaia_aie_report

    try:
        return str(jaia_aie_report.write_fleet([os.fspath(d) for d in out_dirs], path))
    except jaia_aie_report.ReportError as error:
        raise jaia_aie.InputError(str(error)) from None
