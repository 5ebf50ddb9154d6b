"""jaia_aie_report: the HTML report of a `jaia-aie replay` output directory (docs/report.md).

    write_report("out/lake_turns")                  # out/lake_turns/report.html
    write_fleet(["out/a", "out/b"])                 # each report.html, and out/fleet.html

Reads only the files a replay wrote (estimates.csv, summary.json, navigation_samples.csv with
--every-sample, and the log itself for truth and commands), never the compiled extension: it
runs from any Python with bokeh and pandas (the `report` extra). `jaia-aie report` and
`jaia_aie.report` call it; so does `python -m jaia_aie_report DIR...`.
"""
from ._errors import ReportError


def write_report(out_dir, path=None):
    """Writes OUT_DIR/report.html (or `path`) for one replay; returns the path written."""
    from ._page import write_report as write

    return write(out_dir, path)


def write_fleet(directories, path=None, reports=True):
    """Writes each directory's report.html and one sortable fleet page linking them (default:
    fleet.html in their common parent); returns the fleet page's path."""
    from ._fleet import write_fleet as write

    return write(directories, path, reports)


__all__ = ["ReportError", "write_fleet", "write_report"]
