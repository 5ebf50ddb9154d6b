#!/usr/bin/env python3
"""How long a report.html takes to open (docs/report.md, "Opening the page"): loads the page N
times in Debian's headless Chromium (selenium through /usr/bin/chromedriver, nothing downloaded)
in a 1400 x 1000 window and prints, per load, the wall time until the first view is drawn (the
sections the page drew at open, their documents idle; any other Bokeh page: its documents idle)
and the CPU time the browser's processes used over it; with --rest, also the time to draw every
other section after that (what scrolling through the whole page costs); then the medians, the
page's size, the plots drawn at open and in all, and the machine's load average. With --zoom,
at the end (every section drawn, the window at the navigation section) ten zooms of the time
axis, each until the browser has drawn two frames after it: the wall and CPU time per zoom,
what panning and zooming feel like.

Usage: scripts/report_timing.py REPORT.html [--loads N] [--rest] [--zoom]   (needs selenium)
"""
import argparse
import os
import pathlib
import statistics
import sys
import time

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
TIMEOUT_S = 120


def open_browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1000", "--disable-cache", "--incognito"):
        options.add_argument(argument)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def descendants(pid: int):
    """pid and every process below it (chromedriver -> chromium -> its renderer, GPU, ...)."""
    children = {}
    for entry in pathlib.Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(children.get(p, []))
    return out


def renderer_cpu_s(browser) -> float:
    """CPU seconds (user + system) used so far by the browser's processes: the page's cost
    whatever the other processes on the machine do to its wall time."""
    ticks = os.sysconf("SC_CLK_TCK")
    total = 0
    for pid in descendants(browser.service.process.pid):
        try:
            fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += int(fields[11]) + int(fields[12])  # utime, stime
    return total / ticks


#: True when what the page has asked for is drawn: a report's own handle (docs/report.md), or
#: for any other Bokeh page its documents idle.
DRAWN = """return window.jaiaReport ? jaiaReport.idle() :
                  !!(window.Bokeh && Bokeh.documents.length &&
                     Bokeh.documents.every(d => d.is_idle));"""


def wait_drawn(browser, page, start, cpu_before):
    while time.perf_counter() - start < TIMEOUT_S:
        if browser.execute_script(DRAWN):
            return time.perf_counter() - start, renderer_cpu_s(browser) - cpu_before
        time.sleep(0.05)
    sys.exit(f"report_timing.py: {page}: not drawn after {TIMEOUT_S} s")


def load_once(browser, page: pathlib.Path, rest: bool):
    """(wall, CPU) to the first view drawn, the plots it drew, and with rest (wall, CPU) to draw
    the others."""
    browser.get("about:blank")
    cpu_before = renderer_cpu_s(browser)
    start = time.perf_counter()
    browser.get(page.as_uri())
    first = wait_drawn(browser, page, start, cpu_before)
    opened = plot_count(browser)
    if not rest:
        return first, opened, None
    cpu_before, start = renderer_cpu_s(browser), time.perf_counter()
    browser.execute_script("if (window.jaiaReport) jaiaReport.drawAll();")
    return first, opened, wait_drawn(browser, page, start, cpu_before)


#: Ten zooms in and out of the time axis (any section's: the page keeps them in step), each
#: resolved after two animation frames, by when BokehJS has painted what the zoom changed.
ZOOMS = """
const done = arguments[arguments.length - 1];
const range = Bokeh.documents.map(d => d.get_model_by_name("time")).find(r => r != null);
const [a, b] = [range.start, range.end];
let i = 0;
function step() {
  if (i === 10) { range.setv({start: a, end: b}); done(true); return; }
  const width = (b - a) * (i % 2 ? 0.9 : 0.2), start = a + (b - a - width) * i / 10;
  range.setv({start, end: start + width});
  i += 1;
  requestAnimationFrame(() => requestAnimationFrame(step));
}
step();
"""


def zoom_cost(browser):
    """(wall, CPU) per zoom with every section drawn."""
    browser.set_script_timeout(TIMEOUT_S)
    # In view, as a reader zooms (a report redraws the sections in view at once).
    browser.execute_script("document.getElementById('section-navigation')?.scrollIntoView()")
    time.sleep(1.0)
    cpu_before, start = renderer_cpu_s(browser), time.perf_counter()
    browser.execute_async_script(ZOOMS)
    return (time.perf_counter() - start) / 10, (renderer_cpu_s(browser) - cpu_before) / 10


def plot_count(browser) -> int:
    return browser.execute_script(
        "return Bokeh.documents.flatMap(d => [...d.all_models])"
        ".filter(m => m.type === 'Figure').length")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page", type=pathlib.Path)
    parser.add_argument("--loads", type=int, default=7)
    parser.add_argument("--rest", action="store_true",
                        help="after the first view, draw every other section and time that too")
    parser.add_argument("--zoom", action="store_true",
                        help="at the end, time ten zooms of the time axis (every section drawn)")
    args = parser.parse_args()
    page = args.page.resolve()
    if not page.is_file():
        sys.exit(f"report_timing.py: {page}: no such file")
    browser = open_browser()
    try:
        load_once(browser, page, False)  # warm-up: the browser's start-up is not the page's
        firsts, rests = [], []
        for n in range(args.loads):
            first, opened, rest = load_once(browser, page, args.rest)
            firsts.append(first)
            if rest:
                rests.append(rest)
            print(f"load {n + 1}: first view {first[0]:.2f} s wall, {first[1]:.2f} s browser CPU"
                  + (f"; the rest {rest[0]:.2f} s wall, {rest[1]:.2f} s CPU" if rest else "")
                  + f"; load average {os.getloadavg()[0]:.1f}")
        browser.execute_script("if (window.jaiaReport) jaiaReport.drawAll();")
        wait_drawn(browser, page, time.perf_counter(), 0.0)
        plots = plot_count(browser)
        zoom = zoom_cost(browser) if args.zoom else None
    finally:
        browser.quit()

    def median(pairs, i):
        return statistics.median(p[i] for p in pairs)

    print(f"{page.name}: {page.stat().st_size / 1e6:.2f} MB, {opened} of {plots} plots drawn at "
          f"open; first view: median {median(firsts, 0):.2f} s wall, {median(firsts, 1):.2f} s "
          f"browser CPU over {args.loads} loads"
          + (f"; the rest: {median(rests, 0):.2f} s wall, {median(rests, 1):.2f} s CPU"
             if rests else "")
          + f"; load average {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
    if zoom:
        print(f"a zoom with every section drawn: {zoom[0]:.2f} s wall, {zoom[1]:.2f} s CPU")


if __name__ == "__main__":
    main()
