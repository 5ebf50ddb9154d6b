"""The HTML report (docs/report.md): `jaia-aie report`, `replay --report`, jaia_aie.report and
batch.report, without a browser (test_report_browser.py opens the pages in Chromium)."""
import csv
import json
import os
import pathlib
import re
import shutil
import stat
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

import jaia_aie
from jaia_aie import batch

pytest.importorskip("bokeh")

from bokeh.models import Plot  # noqa: E402
from conftest import DATA  # noqa: E402
from jaia_aie_report import ReportError, write_report  # noqa: E402
from jaia_aie_report._data import (STATUS_BITS, angle_window,  # noqa: E402
                                   chi_square_quantile, minmax_indices, read_replay,
                                   status_runs)
from jaia_aie_report._figures import build  # noqa: E402
from jaia_aie_report._page import number  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def report_python():
    """The command runs the report with this interpreter (it has bokeh)."""
    previous = os.environ.get("JAIA_AIE_PYTHON")
    os.environ["JAIA_AIE_PYTHON"] = sys.executable
    yield
    if previous is None:
        del os.environ["JAIA_AIE_PYTHON"]
    else:
        os.environ["JAIA_AIE_PYTHON"] = previous


@pytest.fixture(scope="module")
def lake(cli, tmp_path_factory):
    directory = tmp_path_factory.mktemp("report") / "lake_turns"
    done = cli("replay", DATA / "lake_turns.csv", "-o", directory, "--trace", "--every-sample",
               "--report")
    assert f"jaia-aie: report in {directory / 'report.html'}" in done.stdout
    return directory


def figure_names(page: str):
    """The names of the Bokeh figures in a page (its document's JSON)."""
    return set(re.findall(r'"type":"object","name":"Figure","id":"[^"]+","attributes":\{'
                          r'"name":"([^"]+)"', page))


def test_status_bits_are_the_extensions():
    # The report cannot import the extension, so it has its own copy of the table: the same.
    assert STATUS_BITS == {bit.bit_length() - 1: name
                           for name, bit in jaia_aie._core.STATUS_BITS.items()}


def test_replay_report_is_one_offline_page(lake):
    page = (lake / "report.html").read_text(encoding="utf-8")
    # Nothing fetched: no script, style sheet or image from anywhere (data URIs are inline).
    assert not re.search(r'<(script|link|img)[^>]+(src|href)\s*=', page, re.IGNORECASE)
    assert "Bokeh" in page and len(page) < 10e6
    names = figure_names(page)
    expected = {"track", "heading", "speed", "course", "increments_surge", "inputs_surge",
                "increments_heading", "inputs_heading", "innovation_gps", "nis_gps",
                "innovation_heading", "nis_heading", "innovation_velocity", "nis_velocity",
                "innovation_aie_surge", "innovation_aie_heading", "status", "paper_track",
                "paper_heading"}
    assert expected <= names, expected - names
    # navigation_samples.csv's per-update innovations replace the grid residuals, and the
    # updates above the gate the page marks are those of the file (counted here by csv).
    assert not {"residual_gps", "residual_heading"} & names
    with open(lake / "navigation_samples.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    above = sum(1 for row in rows
                if row["nis_gps"] and float(row["nis_gps"]) > float(row["gate_gps"]))
    assert above > 0 and f"above the gate ({above})" in page
    # The navigation leads, the paper's reconstructions come last.
    assert page.index("Navigation filter and smoother") < page.index("reconstructions (")
    # The header: the log, the sensors with their gates, the errors against truth.
    summary = json.loads((lake / "summary.json").read_text())
    assert str(summary["input"]["fixes"]) in page and "RMS error against truth" in page
    assert f"{chi_square_quantile(0.999, 2):.4g}" in page  # the GPS gate, 13.82
    # The configuration's sensor noises as the filter ran with them, the crab's σ among them.
    for key in ("gps_sd_m", "heading_sd_deg", "sog_sd_mps", "crab_sd_deg"):
        assert f"navigation {key}" in page, key
    assert "truth" in page and "logged throttle_pct" in page  # read from the log
    # The surge measurement the default "auto" took from this log, said to be its choice.
    assert "sog (the log&#x27;s, under the default &quot;auto&quot;)" in page


def test_chi_square_quantiles():
    # Tabulated values (any χ² table): 95 %, 2 dof 5.991; 99.9 %, 1 dof 10.828, 2 dof 13.816.
    assert chi_square_quantile(0.95, 2) == pytest.approx(5.9915, abs=1e-4)
    assert chi_square_quantile(0.999, 1) == pytest.approx(10.828, abs=1e-3)
    assert chi_square_quantile(0.999, 2) == pytest.approx(13.816, abs=1e-3)


def test_decimation_keeps_extremes_and_gaps():
    rng = np.random.default_rng(7)
    values = rng.normal(size=100_000)
    values[12_345] = 50.0  # a spike
    values[40_000:41_000] = np.nan  # a gap longer than a bucket (100_000 / 1000 = 100)
    keep = minmax_indices(values, 1000)
    assert len(keep) <= 3000
    assert 12_345 in keep and np.nanmax(values[keep]) == 50.0
    assert np.nanmin(values[keep]) == np.nanmin(values)
    assert np.isnan(values[keep]).any()  # the line breaks across the gap


def test_angle_window_puts_the_seam_where_no_angle_is():
    about_north = np.r_[340.0:360.0:0.5, 0.0:25.0:0.5]
    low = angle_window(about_north, [np.nan])
    drawn = (about_north - low) % 360.0 + low
    assert drawn.max() - drawn.min() == pytest.approx(44.5)  # one band, not two at 0 and 360
    assert low == pytest.approx(182.5 - 360.0)  # the middle of the free arc 25°–340°
    assert angle_window(np.r_[100.0:200.0]) == pytest.approx(330.0 - 360.0)
    assert angle_window(np.r_[0.0:360.0:5.0]) == 0.0  # every way: [0, 360) as before
    assert angle_window(np.r_[0.0:360.0:30.0]) == pytest.approx(15.0, abs=1.0)  # 29° arcs: free
    assert angle_window(np.r_[0.0:360.0:30.0], min_gap_deg=30.0) == 0.0
    assert angle_window() == 0.0 and angle_window([np.nan]) == 0.0


def test_a_heading_about_north_is_one_band(lake, tmp_path):
    """Headings that cross north are drawn about 0°, the axis labelled 340, 350, 0, 10: no line
    breaks at the seam and no band spans the plot (before: two bands, at 0 and at 360)."""
    target = tmp_path / "north"
    target.mkdir()
    shutil.copy(lake / "summary.json", target)
    frame = pd.read_csv(lake / "estimates.csv")
    swing = 15.0 * np.sin(frame["t_s"].to_numpy() / 20.0)
    for name in ("heading_meas_deg", "heading_nav_deg", "heading_smooth_deg", "true_heading_deg",
                 "course_nav_deg", "course_smooth_deg"):
        frame[name] = (swing + (3.0 if "meas" in name else 0.0)) % 360.0
    frame.to_csv(target / "estimates.csv", index=False)
    [heading] = build(read_replay(target))["navigation"].select({"name": "heading"})
    assert "% 360" in heading.yaxis[0].formatter.code
    drawn = [(r.glyph.__class__.__name__, r.data_source.data) for r in heading.renderers
             if r.name != "gps_dropouts"]
    assert sorted(kind for kind, _ in drawn) == ["Line", "Line", "Line", "Scatter", "VArea"]
    for kind, data in drawn:
        for y in ([data["y1"], data["y2"]] if kind == "VArea" else [data["y"]]):
            y = np.asarray(y, float)  # NaN only where the log has no heading
            assert np.isfinite(y).mean() > 0.9 and -25.0 < np.nanmin(y) < np.nanmax(y) < 25.0
    # A boat circling: the window stays [0, 360) and every wrap breaks the lines and the band.
    frame["heading_smooth_deg"] = frame["heading_nav_deg"] = (frame["t_s"] * 7.0) % 360.0
    frame.to_csv(target / "estimates.csv", index=False)
    [circling] = build(read_replay(target))["navigation"].select({"name": "heading"})
    for kind, data in [(r.glyph.__class__.__name__, r.data_source.data)
                       for r in circling.renderers if r.name != "gps_dropouts"]:
        if kind == "VArea":
            low, high = np.asarray(data["y1"], float), np.asarray(data["y2"], float)
            assert np.nanmax(high - low) < 90.0
            assert np.nanmax(np.abs(np.diff(0.5 * (low + high)))) < 180.0
        elif kind == "Line":
            assert np.nanmax(np.abs(np.diff(np.asarray(data["y"], float)))) < 180.0
    [course] = build(read_replay(target))["navigation"].select({"name": "course"})
    lines = [r.data_source.data["y"] for r in course.renderers
             if r.glyph.__class__.__name__ == "Line"]
    assert lines and all(np.ptp(np.asarray(y, float)) < 31.0 for y in lines)


def test_status_runs_merge_consecutive_steps():
    t = np.arange(10) * 0.5
    words = [0, 2048, 2048, 0, 0, 2048 | 1, 0, 0, 0, 1 << 15]
    runs = status_runs(t, words, 0.5, 0.0)
    assert runs[11] == [(0.5, 1.5), (2.5, 3.0)]
    assert runs[15] == [(4.5, 5.0)] and runs[0] == [(2.5, 3.0)]


def test_paths_as_given(cli, tmp_path, monkeypatch):
    """scripts/demo.sh's commands, from a copy of the repository's layout: the page shows the
    log and the output directory as given (relative), not where this checkout happens to be
    (docs/images/report.png is that page)."""
    (tmp_path / "data").mkdir()
    shutil.copy(DATA / "lake_turns.csv", tmp_path / "data")
    monkeypatch.chdir(tmp_path)
    cli("replay", "data/lake_turns.csv", "-o", "out/lake_turns", "-q")
    cli("report", "out/lake_turns", "-q")
    page = (tmp_path / "out" / "lake_turns" / "report.html").read_text(encoding="utf-8")
    assert "<p class=note>Replay outputs in out/lake_turns; " in page
    assert "<th>file</th><td>data/lake_turns.csv</td>" in page
    assert str(tmp_path) not in page


def test_robust_to_absent_and_extra_columns(lake, tmp_path):
    """A replay without the navigation columns, with a column nobody knows and with per-update
    NIS columns without their innovations still gives a page, drawing what is there."""
    target = tmp_path / "reduced"
    target.mkdir()
    shutil.copy(lake / "summary.json", target)
    frame = pd.read_csv(lake / "estimates.csv")
    frame = frame.drop(columns=[c for c in frame.columns if "_smooth" in c or "_augkf" in c])
    frame["crab_nav_deg"] = 2.0
    frame["nis_gps"] = np.linspace(0, 20, len(frame))
    frame["something_new"] = 1.0
    frame.to_csv(target / "estimates.csv", index=False)
    samples = pd.read_csv(lake / "navigation_samples.csv")
    # The heading's NIS alone (no innovation, σ or gate columns): its NIS plot, nothing else.
    samples = samples.drop(columns=[c for c in samples.columns if "heading" in c and
                                    c != "nis_heading" and c.endswith(("_deg", "heading"))])
    samples.to_csv(target / "navigation_samples.csv", index=False)
    page = write_report(target).read_text(encoding="utf-8")
    names = figure_names(page)
    assert {"track", "heading", "nis_heading", "innovation_gps", "nis_gps"} <= names
    assert "innovation_heading" not in names and "residual_gps" not in names
    assert "crab_nav_deg" in page
    assert "GPS drop-out (smoothed across)" not in page and "GPS reset" not in page


def test_marks_the_mean_nis_replay_warned_of(lake, tmp_path):
    """A sensor's mean NIS is marked exactly when it lies outside summary.json's bounds per
    degree of freedom (replay's warning); without the bounds nothing is marked. The gate column
    is summary.json's too (the velocity's is a 2-degree-of-freedom gate)."""
    summary = json.loads((lake / "summary.json").read_text())
    sensors = summary["navigation"]["sensors"]
    low, high = summary["navigation"]["mean_nis_bounds_per_dof"]
    assert sensors["gps"]["degrees_of_freedom"] == 2 and sensors["heading"]["degrees_of_freedom"] == 1
    assert sensors["velocity"]["gate"] == sensors["gps"]["gate"] == 13.82
    sensors["gps"]["mean_nis"] = 2 * high * 1.01     # outside: marked
    sensors["heading"]["mean_nis"] = low * 1.01      # inside, though under half of 1: not
    sensors["velocity"]["mean_nis"] = 2 * low * 0.99  # outside, 2 degrees of freedom: marked

    def marked(summary_json):
        target = tmp_path / "nis"
        shutil.rmtree(target, ignore_errors=True)
        target.mkdir()
        shutil.copy(lake / "estimates.csv", target)
        (target / "summary.json").write_text(json.dumps(summary_json))
        page = write_report(target).read_text(encoding="utf-8")
        [velocity_row] = re.findall(r"<tr><td>velocity</td>.*?</tr>", page)
        assert velocity_row.endswith(f">{number(sensors['velocity']['gate'])}</td><td class=n>"
                                     f"{number(sensors['velocity']['log_likelihood'], 6)}</td></tr>")
        return re.findall(r'<span class="warn">([^<]*)</span> \(expect', page)

    assert marked(summary) == [number(sensors[name]["mean_nis"]) for name in ("gps", "velocity")]
    del summary["navigation"]["mean_nis_bounds_per_dof"]
    assert marked(summary) == []


def test_the_velocity_row_shows_its_innovations_along_and_across_the_heading(lake, tmp_path):
    """summary.json's `heading_frame` of the velocity vector (replay's warning says the same) is
    in the velocity's row of the sensors table, and only there; the table's caption gives the
    log-likelihood of the innovations (summary.json's total)."""
    summary = json.loads((lake / "summary.json").read_text())
    frame = summary["navigation"]["sensors"]["velocity"]["heading_frame"]
    target = tmp_path / "frame"
    target.mkdir()
    shutil.copy(lake / "estimates.csv", target)
    (target / "summary.json").write_text(json.dumps(summary))
    page = write_report(target).read_text(encoding="utf-8")
    [velocity_row] = re.findall(r"<tr><td>velocity</td>.*?</tr>", page)
    shown = [number(frame[key], 2) for key in ("innovation_rms_along", "innovation_rms_across",
                                               "predicted_sd_along", "predicted_sd_across")]
    assert (f"along / across the heading {shown[0]} / {shown[1]} "
            f"(predicted σ {shown[2]} / {shown[3]})") in velocity_row
    assert page.count("along / across the heading") == 1
    [cog_row] = re.findall(r"<tr><td>cog</td>.*?</tr>", page)  # none formed on this log
    assert summary["navigation"]["sensors"]["cog"]["log_likelihood_terms"] == 0
    assert cog_row.endswith("<td class=n>—</td></tr>")
    total = summary["navigation"]["log_likelihood"]
    assert (f"log-likelihood of the innovations {number(total['total'], 6)} over "
            f"{total['terms']} of them") in page


def test_lists_what_replay_warned_of(cli, tmp_path):
    """Replay's warnings after the run (here: exact fixes where the filter assumes an M8's
    1.49 m, so the GPS mean NIS is far below its bound) are in summary.json's `warnings` and in
    the report's Warnings section, not only on stderr."""
    frame = pd.read_csv(DATA / "lake_turns.csv")
    fixes = frame["lat_deg"].notna()
    frame.loc[fixes, "lat_deg"] = frame.loc[fixes, "true_lat_deg"]
    frame.loc[fixes, "lon_deg"] = frame.loc[fixes, "true_lon_deg"]
    log = tmp_path / "exact_fixes.csv"
    frame.to_csv(log, index=False)
    directory = tmp_path / "exact"
    done = cli("replay", log, "-o", directory, "--report")
    warned = [line.removeprefix("jaia-aie: warning: ") for line in done.stderr.splitlines()
              if "mean NIS" in line]
    assert any(w.startswith("navigation gps: mean NIS") for w in warned), done.stderr
    summary = json.loads((directory / "summary.json").read_text())
    assert all(w in summary["warnings"] for w in warned)
    section = re.search(r"<h2>Warnings</h2>(.*?)</ul>", (directory / "report.html").read_text(
        encoding="utf-8"), re.S).group(1)
    for w in warned:
        assert w.replace("<", "&lt;") in section


def test_marks_dropouts_and_resets(lake, tmp_path):
    """A 30 s stretch without fixes is shaded and drawn on the track; a reset bit is marked."""
    target = tmp_path / "dropout"
    target.mkdir()
    shutil.copy(lake / "summary.json", target)
    frame = pd.read_csv(lake / "estimates.csv")
    inside = (frame["t_s"] > 100) & (frame["t_s"] < 130)
    frame.loc[inside, ["north_meas_m", "east_meas_m"]] = np.nan
    frame.loc[frame.index[200], "status_nav"] = 1 << 15  # gps_reset
    frame.to_csv(target / "estimates.csv", index=False)
    page = write_report(target).read_text(encoding="utf-8")
    assert "GPS drop-out (smoothed across)" in page and "GPS reset" in page
    assert "nav: gps_reset" in page  # its row of the status timeline
    # Shaded on every time plot (all but the status timeline): one strip glyph each, over the
    # stretch without fixes (to a grid step at each end: the strip spans the steps without one).
    step = json.loads((lake / "summary.json").read_text())["grid"]["step_s"]
    roots = build(read_replay(target))
    # On the track, the smoothed stretch across it: one line of the 30 s's grid steps.
    [across] = [r for r in roots["track"].renderers if r.glyph.__class__.__name__ == "MultiLine"]
    [xs] = across.data_source.data["xs"]
    assert abs(len(xs) - 30 / step) <= 2
    plots = [f for root in roots.values()
             for f in root.select({"type": Plot}) if f.x_range.name == "time"]
    assert len(plots) >= 12
    for fig in plots:
        strips = fig.select({"name": "gps_dropouts"})
        assert len(strips) == (0 if fig.name == "status" else 1), fig.name
        for strip in strips:
            assert list(strip.data_source.data["x0"]) == pytest.approx([100], abs=step)
            assert list(strip.data_source.data["x1"]) == pytest.approx([130], abs=step)


def test_python_functions(lake, tmp_path):
    path = jaia_aie.report(lake, tmp_path / "page.html")
    assert path == str(tmp_path / "page.html") and os.path.getsize(path) > 100_000
    with pytest.raises(jaia_aie.InputError, match="summary.json: not found"):
        jaia_aie.report(tmp_path)
    fleet = batch.report([lake], tmp_path / "fleet.html")
    text = pathlib.Path(fleet).read_text()
    assert os.path.relpath(lake / "report.html", tmp_path) in text and "lake_turns.csv" in text


def test_fleet_page_records_a_bad_directory(cli, lake, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    fleet = tmp_path / "fleet.html"
    done = cli("report", lake, empty, "--fleet", fleet, check=False)
    assert done.returncode == 1
    assert f"{empty / 'summary.json'}: not found" in done.stderr
    text = fleet.read_text()
    assert "lake_turns.csv" in text and "summary.json: not found" in text


def test_clear_errors(cli, lake, tmp_path, monkeypatch):
    # Not a replay's directory.
    done = cli("report", tmp_path, check=False)
    assert done.returncode == 1 and "summary.json: not found" in done.stderr
    # A summary that is not JSON: file, line and column.
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "summary.json").write_text('{"grid":\n  x}')
    done = cli("report", bad, check=False)
    assert done.returncode == 1 and f"{bad / 'summary.json'}:2:3: expected JSON" in done.stderr
    # No interpreter.
    monkeypatch.setenv("JAIA_AIE_PYTHON", str(tmp_path / "no-python"))
    done = cli("report", lake, check=False)
    assert done.returncode == 1 and "cannot run the Python interpreter" in done.stderr
    # An interpreter without bokeh and pandas (-S: no site-packages).
    wrapper = tmp_path / "bare-python"
    wrapper.write_text(f'#!/bin/sh\nexec "{sys.executable}" -S "$@"\n')
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setenv("JAIA_AIE_PYTHON", str(wrapper))
    done = cli("report", lake, check=False)
    assert done.returncode == 1 and "lacks bokeh, pandas" in done.stderr
    # Usage.
    done = cli("replay", DATA / "lake_turns.csv", "--stdout", "--report", check=False)
    assert done.returncode == 2


def tiled(lake: pathlib.Path, target: pathlib.Path, copies: int) -> pathlib.Path:
    """`copies` laps of the sample's outputs end to end: a long log's outputs, cheaply."""
    target.mkdir()
    summary = json.loads((lake / "summary.json").read_text())
    frame = pd.read_csv(lake / "estimates.csv")
    step = summary["grid"]["step_s"]
    laps = []
    for lap in range(copies):
        part = frame.copy()
        part["t_s"] += lap * len(frame) * step
        part["k"] += lap * len(frame)
        laps.append(part)
    pd.concat(laps).to_csv(target / "estimates.csv", index=False)
    summary["grid"]["steps"] = copies * len(frame)
    summary["grid"]["duration_s"] = (copies * len(frame) - 1) * step
    (target / "summary.json").write_text(json.dumps(summary))
    return target


def test_an_hour_stays_small(lake, tmp_path):
    """6 laps of the 10-minute sample: 1 h of outputs. Decimation keeps the page < 10 MB
    (the goal of issue 29) and about the size of the 10-minute one."""
    hour = tiled(lake, tmp_path / "hour", 6)
    start = time.perf_counter()
    path = write_report(hour)
    elapsed = time.perf_counter() - start
    size, ten_minutes = path.stat().st_size, (lake / "report.html").stat().st_size
    print(f"1 h page: {size / 1e6:.2f} MB in {elapsed:.1f} s (10 min: {ten_minutes / 1e6:.2f} MB)")
    assert size < 10e6
    assert size < 2.5 * ten_minutes
    replay = read_replay(hour)
    assert len(replay.estimates) == 6 * len(read_replay(lake).estimates)


def test_bad_estimates_file(lake, tmp_path):
    target = tmp_path / "x"
    target.mkdir()
    shutil.copy(lake / "summary.json", target)
    (target / "estimates.csv").write_text("k,dS_meas_m\n0,1\n")
    with pytest.raises(ReportError, match="no column 't_s'"):
        write_report(target)


def test_module_usage_error():
    done = subprocess.run([sys.executable, "-m", "jaia_aie_report"], capture_output=True,
                          text=True)
    assert done.returncode == 2 and "OUT_DIR" in done.stderr
