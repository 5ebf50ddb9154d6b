"""One replay's report.html: a header of tables from summary.json, then the figures, in one file
with Bokeh's JavaScript inlined (it opens offline and fetches nothing)."""
from __future__ import annotations

import html
import json
import math
import os
import pathlib
import tempfile
from typing import Dict, Iterable, List, Optional

from ._data import Replay, read_replay

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.2em 2em; color: #222; }
h1 { font-size: 1.4em; margin-bottom: 0.2em; }
h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.meta { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
table.kv, table.grid { border-collapse: collapse; font-size: 0.85em; }
table.kv td, table.kv th, table.grid td, table.grid th { border: 1px solid #ddd;
  padding: 2px 6px; text-align: left; }
table.grid td.n, table.grid th.n { text-align: right; }
table caption { font-weight: bold; text-align: left; padding-bottom: 2px; }
.warn { color: #a40000; }
.note { color: #555; font-size: 0.85em; max-width: 70em; }
details { font-size: 0.85em; }
th.sortable { cursor: pointer; user-select: none; }
th.sortable:after { content: " \\2195"; color: #aaa; }
"""

#: Mean NIS of a consistent filter: a fix's two axes, the other sensors' one.


def esc(value) -> str:
    return html.escape(str(value))


def number(value, digits: int = 4) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "—" if not math.isfinite(value) else f"{value:.{digits}g}"
    return esc(value)


def key_values(caption: str, rows: Iterable) -> str:
    body = "".join(f"<tr><th>{esc(k)}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<table class="kv"><caption>{esc(caption)}</caption>{body}</table>'


def grid_table(caption: str, header: List[str], rows: List[List], numeric_from: int = 1,
               attributes: str = "") -> str:
    def cell(tag, i, text):
        return f'<{tag}{" class=n" if i >= numeric_from else ""}>{text}</{tag}>'
    head = "".join(cell("th", i, esc(h)) for i, h in enumerate(header))
    body = "".join("<tr>" + "".join(cell("td", i, v) for i, v in enumerate(row)) + "</tr>"
                   for row in rows)
    return (f'<table class="grid"{attributes}><caption>{esc(caption)}</caption>'
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")


def warnings_of(summary: Dict) -> List[str]:
    """Every warning summary.json records: the reader's, and any other *warnings list."""
    found = list(summary.get("input", {}).get("warnings") or [])
    for key, value in summary.items():
        if key.endswith("warnings") and isinstance(value, list):
            found.extend(value)
    return [str(w) for w in found]


def _provenance(summary: Dict) -> List:
    rows = []
    files = summary.get("config_files")
    if files is None:
        rows.append(("configuration", "not recorded in summary.json (an older replay; the full "
                     "configuration used is below)"))
    elif not files:
        rows.append(("configuration", "built-in defaults (no -c file)"))
    else:
        rows.append(("configuration files", esc(", ".join(files)) + " (later files override "
                     "earlier ones; the full configuration used is below)"))
    navigation = summary.get("navigation", {})
    measurement = esc(summary.get("surge_measurement", "—"))
    if (summary.get("config") or {}).get("surge", {}).get("measurement") == "auto":
        measurement += esc(" (the log's, under the default \"auto\")")
    rows.append(("surge measurement", measurement))
    for channel, source in (navigation.get("input_source") or {}).items():
        rows.append((f"navigation input ({channel})", esc(source)))
    noise = navigation.get("noise") or {}
    for key in ("gps_sd_m", "heading_sd_deg", "sog_sd_mps", "crab_sd_deg"):
        if key in noise:
            rows.append((f"navigation {key}", number(noise[key])))
    return rows


def header(replay: Replay) -> str:
    s = replay.summary
    source, grid = s.get("input", {}), s.get("grid", {})
    duration = grid.get("duration_s")

    def rate(count):
        if isinstance(count, (int, float)) and duration:
            return f"{count} ({count / duration:.3g} Hz)"
        return number(count)

    log_rows = [("file", esc(source.get("file", "—"))), ("format", esc(source.get("format", "—"))),
                ("rows / bytes", f"{number(source.get('rows'))} / {number(source.get('bytes'))}"),
                ("duration", f"{number(duration)} s ({number(grid.get('steps'))} steps of "
                             f"{number(grid.get('step_s'))} s)"),
                ("GPS fixes", rate(source.get("fixes"))), ("headings", rate(source.get("headings"))),
                ("fixes rejected (gps_mode)", number(source.get("fixes_rejected_gps_mode"))),
                ("gaps / grid steps skipped", f"{number(source.get('gaps'))} / "
                                              f"{number(source.get('grid_steps_skipped'))}"),
                ("held copies", esc(json.dumps(source.get("held_copies", {})))),
                ("origin", esc(json.dumps(source.get("origin", {}))))]
    parts = [key_values("Log", log_rows), key_values("Configuration", _provenance(s))]
    sensors = (s.get("navigation") or {}).get("sensors") or {}
    units = (s.get("navigation") or {}).get("innovation_units") or {}
    # The replay's own warning bounds (summary.json), so that a value is marked exactly when
    # replay warned of it; a summary without them marks nothing.
    bounds = (s.get("navigation") or {}).get("mean_nis_bounds_per_dof")
    if sensors:
        rows = []
        for name, v in sensors.items():
            gate = v.get("gate")  # the sensor's χ² gate (configurable), as replay ran it
            nis, expected = v.get("mean_nis"), v.get("degrees_of_freedom")
            far = (isinstance(nis, (int, float)) and isinstance(expected, int) and expected > 0
                   and isinstance(bounds, list) and len(bounds) == 2
                   and not bounds[0] * expected <= nis <= bounds[1] * expected)
            rms = f"{number(v.get('innovation_rms'))} {esc(units.get(name, ''))}"
            frame = v.get("heading_frame")  # the velocity's, along and across the heading
            if isinstance(frame, dict):
                rms += (f"; along / across the heading {number(frame.get('innovation_rms_along'), 2)}"
                        f" / {number(frame.get('innovation_rms_across'), 2)} (predicted σ "
                        f"{number(frame.get('predicted_sd_along'), 2)} / "
                        f"{number(frame.get('predicted_sd_across'), 2)})")
            rows.append([esc(name), number(v.get("fused")), number(v.get("rejected")),
                         number(v.get("reset")), number(v.get("skipped")), rms,
                         (f'<span class="warn">{number(nis)}</span>' if far else number(nis)) +
                         (f" (expect {expected})" if expected else ""), number(gate),
                         number(v.get("log_likelihood") if v.get("log_likelihood_terms")
                                else None, 6)])  # none formed: no value, not 0
        # The log's likelihood under the filter (summary.json): to compare configurations.
        total = ((s.get("navigation") or {}).get("log_likelihood") or {})
        caption = "Navigation sensors"
        if isinstance(total.get("total"), (int, float)) and total.get("terms"):
            caption += (f" (log-likelihood of the innovations {number(total['total'], 6)} over "
                        f"{number(total['terms'])} of them: higher fits this log better)")
        parts.append(grid_table(caption, ["sensor", "fused", "rejected", "reset", "skipped",
                                          "innovation RMS", "mean NIS", "gate", "log-likelihood"],
                                rows))
    counts = []
    for filt, channels in (s.get("status_counts") or {}).items():
        for channel, bits in channels.items():
            for bit, steps in bits.items():
                if steps and bit != "no_measurement":
                    counts.append([esc(f"{filt} {channel}"), esc(bit), number(steps)])
    smoother = (s.get("navigation") or {}).get("smoother_status") or {}
    for bit, steps in smoother.items():
        counts.append(["smoother", esc(bit), number(steps)])
    parts.append(grid_table("Status bits of the increment filters (steps)", ["filter", "bit", "steps"], counts,
                            numeric_from=2) if counts else
                 key_values("Status bits of the increment filters", [("faults", "none fired")]))
    truth = s.get("truth") or {}
    if truth.get("rmse"):
        estimators = ["meas", "nav", "smooth", "aie", "kf", "augkf"]
        rows = [[esc(q)] + [number(v.get(e), 3) for e in estimators]
                for q, v in truth["rmse"].items()]
        # The paper's filters estimate increments only: summed from the first fix, their track
        # drifts by design (docs/outputs.md), which a bare 183 m would not say.
        parts.append(grid_table("RMS error against truth (aie, kf, augkf: the paper's dead "
                                "reckoning, no fixes, so it drifts)", ["quantity"] + estimators, rows))
        consistency = truth.get("consistency") or {}
        if consistency:
            keys = sorted({k for v in consistency.values() for k in v})
            rows = [[esc(k)] + [number(consistency[f].get(k), 3) for f in consistency]
                    for k in keys]
            parts.append(grid_table("Truth inside the 95 % region (ideal 0.95)",
                                    ["fraction"] + list(consistency), rows))
        correlation = truth.get("input_correlation") or {}
        if correlation:
            rows = [[esc(c)] + [number(v.get(e), 3) for e in ("aie", "augkf")]
                    for c, v in correlation.items()]
            parts.append(grid_table("Input estimate vs true input (Pearson)",
                                    ["channel", "aie", "augkf"], rows))
    warnings = warnings_of(s)
    notes = "".join(f"<li>{esc(n)}</li>" for n in replay.notes)
    warning_html = ("<ul class=warn>" + "".join(f"<li>{esc(w)}</li>" for w in warnings) + "</ul>"
                    if warnings else "<p>No warnings in summary.json.</p>")
    config = esc(json.dumps(s.get("config", {}), indent=1))
    return (f'<div class="meta">{"".join(parts)}</div><h2>Warnings</h2>{warning_html}'
            + (f"<ul class=note>{notes}</ul>" if notes else "")
            + f"<details><summary>Full configuration (summary.json config)</summary>"
              f"<pre>{config}</pre></details>")


SECTIONS = [
    ("track", "Navigation filter and smoother: track",
     "GPS fixes (grey), the forward filter, the RTS smoother with its 95 % ellipses at intervals, "
     "truth when the log has it; rejected fixes, resets and drop-outs marked. Scroll to zoom."),
    ("navigation", "Heading, speed and course",
     "All time plots share one time axis: pan or zoom one and every other follows. Red shading: "
     "GPS drop-outs. Click a legend entry to hide its series."),
    ("inputs", "Increments and input estimates",
     "ΔS and Δθ of every filter, and the input estimates û with the logged commands on the right "
     "axis where the log has them."),
    ("diagnostics", "Innovations, residuals and status",
     "Measurement minus forward estimate per sensor (dashed: ±2σ of the sensor as the filter "
     "assumes it), the AIE's innovations (with replay --trace), per-update NIS with its gate "
     "where the outputs hold it, and each status bit as a timeline."),
    ("paper", "The paper's reconstructions (increment filters)",
     "Dead-reckoned tracks from the AIE, the KF with the nominal input and the augmented KF, as "
     "in the paper: they drift far from the fixes (compare the RMS table above); the navigation "
     "filter and smoother are the estimates to use."),
]


def render(replay: Replay) -> str:
    from bokeh.embed import json_item
    from bokeh.resources import INLINE

    from ._figures import build, drawn_height

    roots = build(replay)
    items = {key: json_item(root) for key, root in roots.items()}
    resources = _resources(list(roots.values()), INLINE)
    name = pathlib.Path(str(replay.summary.get("input", {}).get("file", replay.directory))).name
    body = []
    for key, title, note in SECTIONS:
        if key in items:
            # The section's document, parsed and drawn only when it comes into view
            # (DRAW_ON_DEMAND); until then its place is kept at the height it will have. No "<"
            # in a script element's text ("</script>" or "<!--" in a title would derail it).
            data = json.dumps(items[key], separators=(",", ":")).replace("<", "\\u003c")
            body.append(f"<h2>{esc(title)}</h2><p class=note>{esc(note)}</p>"
                        f'<div class="section" id="section-{key}" data-section="{key}" '
                        f'style="min-height: {drawn_height(roots[key])}px"></div>'
                        f'<script type="application/json" id="data-{key}">{data}</script>')
    return (f"<!DOCTYPE html><html lang=en><head><meta charset=utf-8>"
            f"<title>jaia-aie report: {esc(name)}</title>{resources}<style>{STYLE}</style>"
            f"</head><body><h1>jaia-aie report: {esc(name)}</h1>"
            f"<p class=note>Replay outputs in {esc(replay.directory)}; "
            f"docs/outputs.md explains every column. Plots are thinned for display (each "
            f"bucket keeps its extremes); the files hold every number. A section is drawn when "
            f"it comes into view.</p>"
            f"{header(replay)}{''.join(body)}<script>{DRAW_ON_DEMAND}</script></body></html>")


#: Draws each section (a Bokeh document of its own) when it comes within LOOKAHEAD of the view,
#: and keeps the sections' time ranges (each named "time") in step: a pan or zoom in one section
#: is copied at once to the others in view, and to any other when it comes into view (redrawing
#: plots nobody sees made each zoom cost every plot of the page); a section drawn later starts
#: at the current interval. A browser test drives it (python/tests/test_report_browser.py);
#: window.jaiaReport is its handle: idle() (every section asked for drawn, its document idle),
#: drawAll(), state.
DRAW_ON_DEMAND = """
(function () {
  const LOOKAHEAD = "0px 0px 300px 0px";
  const state = {}, ranges = {}, inView = new Set();
  let interval = null, copying = false, observed = false;
  function show(key) {  // the section's range set to the current interval
    const range = ranges[key];
    if (range == null || interval == null ||
        (range.start === interval[0] && range.end === interval[1])) return;
    copying = true;
    range.setv({start: interval[0], end: interval[1]});
    copying = false;
  }
  function follow(range) {
    if (copying) return;
    interval = [range.start, range.end];
    for (const key of inView) show(key);
  }
  async function draw(element) {
    const key = element.dataset.section;
    if (state[key]) return;
    state[key] = "drawing";
    try {
      const item = JSON.parse(document.getElementById("data-" + key).textContent);
      await Bokeh.embed.embed_item(item, element.id);
      const doc = Bokeh.documents.find(d => d.get_model_by_id(item.root_id) != null);
      const range = doc.get_model_by_name("time");
      if (range != null) {
        ranges[key] = range;
        show(key);
        range.connect(range.change, () => follow(range));
      }
      element.style.minHeight = "";
      state[key] = "drawn";
    } catch (error) {
      state[key] = "failed";
      console.error("jaia-aie report: section " + key + " not drawn:", error);
    }
  }
  const sections = [...document.querySelectorAll("div.section")];
  function drawAll() { return Promise.all(sections.map(draw)); }
  function idle() {
    return observed && Object.values(state).every(s => s === "drawn" || s === "failed") &&
           Bokeh.documents.every(d => d.is_idle);
  }
  window.jaiaReport = {state, idle, drawAll};
  if (!("IntersectionObserver" in window)) {
    observed = true;
    sections.forEach(s => inView.add(s.dataset.section));
    drawAll();
    return;
  }
  const observer = new IntersectionObserver(entries => {
    for (const entry of entries) {
      const key = entry.target.dataset.section;
      if (!entry.isIntersecting) { inView.delete(key); continue; }
      inView.add(key);
      if (state[key]) show(key); else draw(entry.target);
    }
    observed = true;
  }, {rootMargin: LOOKAHEAD});
  sections.forEach(s => observer.observe(s));
})();
"""


def _resources(roots, inline) -> str:
    """Only the Bokeh bundles these figures use, inlined (about 1 MB; all of them are 4 MB)."""
    try:
        from bokeh.embed.bundle import bundle_for_objs_and_resources

        bundle = bundle_for_objs_and_resources(roots, inline)
        if bundle.js_files or bundle.js_urls:  # not inline: fall back to everything inline
            raise TypeError("bundle not inline")
        return ("".join(f"<style>{css}</style>" for css in bundle.css_raw) +
                "".join(f'<script type="text/javascript">{js}</script>' for js in bundle.js_raw))
    except (ImportError, AttributeError, TypeError):  # another Bokeh's layout: all bundles
        return inline.render()


def write_atomic(path: pathlib.Path, text: str) -> None:
    """Written under a temporary name in the same directory, then renamed: a reader never sees
    half a page."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            out.write(text)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def write_report(out_dir, path: Optional[os.PathLike] = None) -> pathlib.Path:
    """Reads a replay's output directory and writes its report.html (or `path`); returns it."""
    replay = read_replay(out_dir)
    target = pathlib.Path(path) if path is not None else replay.directory / "report.html"
    write_atomic(target, render(replay))
    return target
