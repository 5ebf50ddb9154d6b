"""The report in a real browser: Debian's headless Chromium, driven by selenium through Debian's
chromedriver (nothing downloaded). The shipped sample's report and a fleet page load with no
console error and nothing fetched; the report draws its first section at open and each other one
when scrolled to, every plot on a canvas of non-zero size; zooming one time axis redraws the
others, in its section and in the others (drawn before or after the zoom, out of view when it
happened); screenshots are
written for a person to look at ($JAIA_AIE_SCREENSHOT_DIR, default build/report-screenshots).

Without chromium the test skips, except in CI ($CI set), where scripts/common.sh installs it."""
import importlib.util
import os
import pathlib
import sys
import time

import pytest

from conftest import DATA, ROOT

# The browser's set-up is scripts/report_screenshot.py's (the README's screenshot), its one home.
_spec = importlib.util.spec_from_file_location("report_screenshot",
                                               ROOT / "scripts" / "report_screenshot.py")
_screenshot = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_screenshot)
CHROMIUM, CHROMEDRIVER = _screenshot.CHROMIUM, _screenshot.CHROMEDRIVER
#: Slack for a loaded machine (2 cores shared by the whole CI): a page that takes longer is
#: broken, not slow. docs/report.md gives the times measured on a quiet one.
RENDER_TIMEOUT_S = 60


def _need_browser():
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not os.access(p, os.X_OK)]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"CI: {', '.join(missing)} missing (scripts/common.sh installs Debian's "
                        "chromium and chromium-driver)")
        pytest.skip(f"no {', '.join(missing)} (apt-get install chromium chromium-driver)")


@pytest.fixture(scope="module")
def browser():
    _need_browser()
    pytest.importorskip("bokeh")
    pytest.importorskip("selenium.webdriver")
    driver = _screenshot.chromium()
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def pages(cli, tmp_path_factory):
    previous = os.environ.get("JAIA_AIE_PYTHON")
    os.environ["JAIA_AIE_PYTHON"] = sys.executable
    try:
        base = tmp_path_factory.mktemp("browser")
        cli("replay", DATA / "lake_turns.csv", "-o", base / "lake_turns", "--trace", "-q")
        cli("replay", DATA / "straight_run.csv", "-o", base / "straight_run", "-q")
        cli("report", base / "lake_turns", base / "straight_run", "-q")
    finally:
        if previous is None:
            os.environ.pop("JAIA_AIE_PYTHON", None)
        else:
            os.environ["JAIA_AIE_PYTHON"] = previous
    return base


def screenshot_dir() -> pathlib.Path:
    directory = pathlib.Path(os.environ.get("JAIA_AIE_SCREENSHOT_DIR",
                                            ROOT / "build" / "report-screenshots"))
    directory.mkdir(parents=True, exist_ok=True)
    return directory


# Every plot's view drawn so far, through BokehJS's own view tree (the canvases live in shadow
# DOM), and a model by name from whichever section's document holds it.
PLOT_VIEWS = """
function views(v, acc) { acc.push(v); for (const c of (v.child_views ?? [])) views(c, acc);
                         return acc; }
const plots = [...Bokeh.index.roots].flatMap(v => views(v, []))
  .filter(v => v.model.type === 'Figure');
const model = name => Bokeh.documents.map(d => d.get_model_by_name(name)).find(m => m != null);
"""
#: What the report has asked for is drawn (its handle, python/jaia_aie_report/_page.py); any
#: other page: Bokeh's documents idle.
DRAWN = """return window.jaiaReport ? jaiaReport.idle() :
                  !!(window.Bokeh && Bokeh.documents.length &&
                     Bokeh.documents.every(d => d.is_idle));"""


def load(browser, path: pathlib.Path) -> float:
    """Opens the page; returns the seconds until Bokeh's document was idle (all drawn)."""
    browser.get_log("browser")  # drop what an earlier page logged
    start = time.perf_counter()
    browser.get(path.as_uri())
    return wait_drawn(browser, path, start)


def wait_drawn(browser, path, start) -> float:
    deadline = start + RENDER_TIMEOUT_S
    while time.perf_counter() < deadline:
        if browser.execute_script(DRAWN):
            return time.perf_counter() - start
        time.sleep(0.05)
    pytest.fail(f"{path}: not drawn after {RENDER_TIMEOUT_S} s")


def console_errors(browser):
    return [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]


def fetched(browser):
    """Every resource the page loaded other than itself (an offline page loads none)."""
    return browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
        ".filter(n => !n.startsWith('data:'))")


def full_page_screenshot(browser, path: pathlib.Path):
    # The window's size includes the browser's frame (outer - inner height): without it the
    # bottom of the page was cut off.
    height, frame = browser.execute_script("return [document.documentElement.scrollHeight, "
                                           "window.outerHeight - window.innerHeight]")
    browser.set_window_size(1400, max(700, min(height + frame, 12000)))
    time.sleep(0.5)  # the plots re-layout to the new window before they are shot
    browser.save_screenshot(str(path))
    browser.set_window_size(1400, 1000)
    assert path.stat().st_size > 10_000


def sections_state(browser):
    return browser.execute_script("return {...jaiaReport.state}")


def scroll_to(browser, path, key: str):
    """Scrolls the section into view as a reader would, and waits until it is drawn."""
    browser.execute_script(f"document.getElementById('section-{key}').scrollIntoView()")
    deadline = time.perf_counter() + RENDER_TIMEOUT_S
    while sections_state(browser).get(key) != "drawn":
        assert time.perf_counter() < deadline, f"section {key} not drawn when scrolled to"
        time.sleep(0.05)
    wait_drawn(browser, path, time.perf_counter())


def plot_state(browser, name: str):
    """The plot's time interval as drawn (its own scale, recomputed when it renders, at its
    frame's left and right edges) and its pixels."""
    return browser.execute_script(PLOT_VIEWS + f"""
      const v = plots.find(p => p.model.name === '{name}');
      const f = v.frame, s = f.x_scale;
      return [s.invert(f.bbox.left), s.invert(f.bbox.right),
              v.canvas_view.primary.canvas.toDataURL()];""")


def zoom(browser, name: str, start: float, end: float):
    browser.execute_script(PLOT_VIEWS + f"model('{name}').x_range.setv({{start: {start}, "
                           f"end: {end}}});")


def wait_redrawn(browser, name, start, end, before):
    """Waits until the plot is drawn over [start, end] with other pixels than `before`."""
    deadline = time.perf_counter() + 10
    while time.perf_counter() < deadline:
        after = plot_state(browser, name)
        if abs(after[0] - start) < 1e-6 and abs(after[1] - end) < 1e-6 and after[2] != before:
            break
        time.sleep(0.1)
    assert after[:2] == pytest.approx([start, end], abs=1e-6), name
    assert after[2] != before, f"{name} not redrawn"


def test_report_draws_on_demand_and_zoom_is_linked(browser, pages):
    report = pages / "lake_turns" / "report.html"
    seconds = load(browser, report)
    print(f"report.html: {report.stat().st_size / 1e6:.2f} MB, first view in {seconds:.2f} s")
    assert console_errors(browser) == []
    assert fetched(browser) == []
    keys = browser.execute_script(
        "return [...document.querySelectorAll('div.section')].map(e => e.dataset.section)")
    assert keys == ["track", "navigation", "inputs", "diagnostics", "paper"]
    # At open (a 1400 x 1000 window) the first section is drawn, the last one (far below) not.
    state = sections_state(browser)
    assert state.get("track") == "drawn" and "paper" not in state, state

    # A time zoom in one plot redraws the others of its section over the same interval.
    scroll_to(browser, report, "navigation")
    before = plot_state(browser, "speed")[2]
    zoom(browser, "heading", 100, 200)
    wait_redrawn(browser, "speed", 100, 200, before)
    # A section drawn after the zoom starts at that interval; a zoom there moves the others.
    assert "diagnostics" not in sections_state(browser)
    scroll_to(browser, report, "diagnostics")
    assert plot_state(browser, "status")[:2] == pytest.approx([100, 200], abs=1e-6)
    before = plot_state(browser, "heading")[2]
    zoom(browser, "status", 60, 240)
    # The heading's section, out of view (the inputs' lie between), follows when scrolled to.
    assert browser.execute_script(PLOT_VIEWS + "const r = model('heading').x_range;"
                                  "return [r.start, r.end];") == [100, 200]
    scroll_to(browser, report, "navigation")
    wait_redrawn(browser, "heading", 60, 240, before)

    # Every section, scrolled to, draws every plot on a canvas of non-zero size.
    for key in keys:
        scroll_to(browser, report, key)
    assert set(sections_state(browser).values()) == {"drawn"}
    sizes = browser.execute_script(PLOT_VIEWS + """
      return plots.map(v => { const c = v.canvas_view.primary.canvas;
                              return [v.model.name, c.width, c.height]; });""")
    names = [name for name, _, _ in sizes]
    assert len(sizes) >= 12 and {"track", "heading", "speed", "status", "paper_track"} <= set(names)
    assert all(w > 0 and h > 0 for _, w, h in sizes), sizes
    assert plot_state(browser, "paper_heading")[:2] == pytest.approx([60, 240], abs=1e-6)
    assert console_errors(browser) == []
    browser.execute_script("window.scrollTo(0, 0)")
    full_page_screenshot(browser, screenshot_dir() / "report.png")


def test_fleet_page_sorts_and_links(browser, pages):
    from selenium.webdriver.common.by import By

    fleet = pages / "fleet.html"
    browser.get(fleet.as_uri())
    assert console_errors(browser) == [] and fetched(browser) == []
    logs = [a.text for a in browser.find_elements(By.CSS_SELECTOR, "table.fleet tbody a")]
    assert sorted(logs) == ["lake_turns.csv", "straight_run.csv"]
    header = browser.find_element(By.XPATH, "//table[contains(@class,'fleet')]//th[.='fixes']")
    column = int(browser.execute_script("return arguments[0].cellIndex", header))
    order = []
    for _ in range(2):
        header.click()
        values = [float(row.find_elements(By.TAG_NAME, "td")[column].text) for row in
                  browser.find_elements(By.CSS_SELECTOR, "table.fleet tbody tr")]
        order.append(values)
    assert order[0] == sorted(order[0]) and order[1] == sorted(order[1], reverse=True)
    full_page_screenshot(browser, screenshot_dir() / "fleet.png")
    browser.find_element(By.LINK_TEXT, "straight_run.csv").click()
    wait_drawn(browser, pages / "straight_run" / "report.html", time.perf_counter())
    assert browser.current_url == (pages / "straight_run" / "report.html").as_uri()
    assert console_errors(browser) == []
