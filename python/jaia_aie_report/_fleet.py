"""The fleet page: one sortable row per replay with its key figures and warnings, each linking to
that replay's report.html. Plain HTML and a few lines of inlined script: no plot, no fetch."""
from __future__ import annotations

import os
import pathlib
from typing import Dict, List, Optional, Sequence

from ._data import read_replay
from ._errors import ReportError
from ._page import STYLE, esc, number, warnings_of, write_atomic, write_report

# Click a header to sort by it (again: the other way); numbers sort as numbers, "—" last.
SORT_SCRIPT = """
document.querySelectorAll('table.fleet th').forEach(function (th, column) {
  th.classList.add('sortable');
  th.addEventListener('click', function () {
    var body = th.closest('table').tBodies[0];
    var up = th.dataset.order !== 'up';
    th.closest('tr').querySelectorAll('th').forEach(function (o) { delete o.dataset.order; });
    th.dataset.order = up ? 'up' : 'down';
    var key = function (row) {
      var text = row.cells[column].dataset.value || row.cells[column].textContent.trim();
      var x = parseFloat(text);
      return isNaN(x) ? text : x;
    };
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = key(a), y = key(b);
      if (typeof x !== typeof y) return typeof x === 'number' ? -1 : 1;
      return (x < y ? -1 : x > y ? 1 : 0) * (up ? 1 : -1);
    });
    rows.forEach(function (r) { body.appendChild(r); });
  });
});
"""

COLUMNS = ["log", "duration (s)", "fixes", "GPS rejected", "GPS resets", "heading rejected",
           "heading resets", "mean NIS GPS", "mean NIS heading", "fault steps",
           "position RMSE smooth (m)", "heading RMSE smooth (deg)", "warnings"]


def key_figures(summary: Dict) -> List:
    sensors = (summary.get("navigation") or {}).get("sensors") or {}
    gps, heading = sensors.get("gps", {}), sensors.get("heading", {})
    faults = sum(steps for channels in (summary.get("status_counts") or {}).values()
                 for bits in channels.values() for bit, steps in bits.items()
                 if bit != "no_measurement" and isinstance(steps, int))
    rmse = (summary.get("truth") or {}).get("rmse") or {}
    return [summary.get("grid", {}).get("duration_s"), summary.get("input", {}).get("fixes"),
            gps.get("rejected"), gps.get("reset"), heading.get("rejected"), heading.get("reset"),
            gps.get("mean_nis"), heading.get("mean_nis"), faults,
            (rmse.get("position_m") or {}).get("smooth"),
            (rmse.get("heading_deg") or {}).get("smooth")]


def write_fleet(directories: Sequence, path: Optional[os.PathLike] = None,
                reports: bool = True) -> pathlib.Path:
    """Writes each directory's report.html (unless `reports` is False) and one fleet page over
    them, by default fleet.html in the directories' common parent; returns its path. A directory
    that cannot be read gets a row with its error; ReportError is raised after the page is
    written if any could not."""
    directories = [pathlib.Path(d) for d in directories]
    if not directories:
        raise ReportError("no replay output directory given")
    if path is None:
        common = os.path.commonpath([str(d.resolve()) for d in directories])
        base = pathlib.Path(common)
        path = (base.parent if len(directories) == 1 else base) / "fleet.html"
    path = pathlib.Path(path)
    rows, errors = [], []
    for directory in directories:
        try:
            replay = read_replay(directory)
            report = write_report(directory) if reports else directory / "report.html"
        except ReportError as error:
            errors.append(str(error))
            rows.append(f'<tr><td>{esc(directory)}</td><td class=warn colspan={len(COLUMNS) - 1}>'
                        f"{esc(error)}</td></tr>")
            continue
        name = pathlib.Path(str(replay.summary.get("input", {}).get("file", directory))).name
        link = os.path.relpath(report.resolve(), path.resolve().parent)
        warnings = warnings_of(replay.summary)
        cells = [f'<td data-value="{esc(name)}"><a href="{esc(link)}">{esc(name)}</a><br>'
                 f'<small>{esc(directory)}</small></td>']
        cells += [f'<td class=n>{number(v)}</td>' for v in key_figures(replay.summary)]
        cells.append(f'<td data-value="{len(warnings)}" class="{"warn" if warnings else ""}">'
                     f"{len(warnings)}" + "".join(f"<br><small>{esc(w)}</small>"
                                                  for w in warnings[:3]) + "</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    head = "".join(f"<th>{esc(c)}</th>" for c in COLUMNS)
    page = (f"<!DOCTYPE html><html lang=en><head><meta charset=utf-8>"
            f"<title>jaia-aie fleet: {len(directories)} replays</title><style>{STYLE}</style>"
            f"</head><body><h1>jaia-aie fleet: {len(directories)} replays</h1>"
            f"<p class=note>One row per replay (summary.json); click a column's name to sort, a "
            f"log's name for its report. RMSE columns need a log with truth.</p>"
            f'<table class="grid fleet"><thead><tr>{head}</tr></thead>'
            f"<tbody>{''.join(rows)}</tbody></table><script>{SORT_SCRIPT}</script></body></html>")
    write_atomic(path, page)
    if errors:
        raise ReportError(f"fleet page {path} written, but {len(errors)} of {len(directories)} "
                          "directories failed:\n" + "\n".join(errors))
    return path
