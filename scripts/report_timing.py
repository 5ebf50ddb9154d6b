#!/usr/bin/env python3
"""How long a report.html takes to open (docs/report.md, "Display only: decimation"): loads the
page N times in Debian's headless Chromium (selenium through /usr/bin/chromedriver, nothing
downloaded) and prints, per load, the wall time until Bokeh's document is idle (every plot
drawn) and the CPU time the browser's processes used over it, then the medians, the page's size, its plot count
and the machine's load average.

Usage: scripts/report_timing.py REPORT.html [--loads N]   (needs selenium; the test extra)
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


def load_once(browser, page: pathlib.Path):
    browser.get("about:blank")
    cpu_before = renderer_cpu_s(browser)
    start = time.perf_counter()
    browser.get(page.as_uri())
    while time.perf_counter() - start < TIMEOUT_S:
        if browser.execute_script("return !!(window.Bokeh && Bokeh.documents.length && "
                                  "Bokeh.documents[0].is_idle)"):
            wall = time.perf_counter() - start
            return wall, renderer_cpu_s(browser) - cpu_before
        time.sleep(0.1)
    sys.exit(f"report_timing.py: {page}: not drawn after {TIMEOUT_S} s")


def plot_count(browser) -> int:
    return browser.execute_script(
        "return [...Bokeh.documents[0].all_models].filter(m => m.type === 'Figure').length")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page", type=pathlib.Path)
    parser.add_argument("--loads", type=int, default=7)
    args = parser.parse_args()
    page = args.page.resolve()
    if not page.is_file():
        sys.exit(f"report_timing.py: {page}: no such file")
    browser = open_browser()
    try:
        load_once(browser, page)  # warm-up: the browser's own start-up is not the page's
        walls, cpus = [], []
        for n in range(args.loads):
            wall, cpu = load_once(browser, page)
            walls.append(wall)
            cpus.append(cpu)
            print(f"load {n + 1}: {wall:.2f} s wall, {cpu:.2f} s browser CPU, "
                  f"load average {os.getloadavg()[0]:.1f}")
        plots = plot_count(browser)
    finally:
        browser.quit()
    print(f"{page.name}: {page.stat().st_size / 1e6:.2f} MB, {plots} plots; median "
          f"{statistics.median(walls):.2f} s wall, {statistics.median(cpus):.2f} s browser CPU "
          f"over {args.loads} loads; load average {' '.join(f'{v:.1f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
