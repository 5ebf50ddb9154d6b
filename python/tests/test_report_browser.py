"""The report in a real browser: Debian's headless Chromium, driven by selenium through Debian's
chromedriver (nothing downloaded). The shipped sample's report and a fleet page load with no
console error and nothing fetched, every plot is drawn on a canvas of non-zero size, zooming one
time axis redraws the others, and screenshots are written for a person to look at
($JAIA_AIE_SCREENSHOT_DIR, default build/report-screenshots).

Without chromium the test skips, except in CI ($CI set), where scripts/common.sh installs it."""
import os
import pathlib
import sys
import time

import pytest

from conftest import DATA, ROOT

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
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
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1000", "--hide-scrollbars"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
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


# Every plot's view, through BokehJS's own view tree (the canvases live in shadow DOM).
PLOT_VIEWS = """
function views(v, acc) { acc.push(v); for (const c of (v.child_views ?? [])) views(c, acc);
                         return acc; }
const plots = [...Bokeh.index.roots].flatMap(v => views(v, []))
  .filter(v => v.model.type === 'Figure');
"""


def load(browser, path: pathlib.Path) -> float:
    """Opens the page; returns the seconds until Bokeh's document was idle (all drawn)."""
    browser.get_log("browser")  # drop what an earlier page logged
    start = time.perf_counter()
    browser.get(path.as_uri())
    return wait_drawn(browser, path, start)


def wait_drawn(browser, path, start) -> float:
    deadline = start + RENDER_TIMEOUT_S
    while time.perf_counter() < deadline:
        if browser.execute_script("return !!(window.Bokeh && Bokeh.documents.length && "
                                  "Bokeh.documents[0].is_idle)"):
            return time.perf_counter() - start
        time.sleep(0.05)
    pytest.fail(f"{path}: Bokeh's document not idle after {RENDER_TIMEOUT_S} s")


def console_errors(browser):
    return [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]


def fetched(browser):
    """Every resource the page loaded other than itself (an offline page loads none)."""
    return browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
        ".filter(n => !n.startsWith('data:'))")


def full_page_screenshot(browser, path: pathlib.Path):
    height = browser.execute_script("return document.documentElement.scrollHeight")
    browser.set_window_size(1400, max(700, min(height, 12000)))
    time.sleep(0.5)  # the plots re-layout to the new window before they are shot
    browser.save_screenshot(str(path))
    browser.set_window_size(1400, 1000)
    assert path.stat().st_size > 10_000


def test_report_renders_and_zoom_is_linked(browser, pages):
    report = pages / "lake_turns" / "report.html"
    seconds = load(browser, report)
    print(f"report.html: {report.stat().st_size / 1e6:.2f} MB, drawn in {seconds:.2f} s")
    assert console_errors(browser) == []
    assert fetched(browser) == []
    sizes = browser.execute_script(PLOT_VIEWS + """
      return plots.map(v => { const c = v.canvas_view.primary.canvas;
                              return [v.model.name, c.width, c.height]; });""")
    names = [name for name, _, _ in sizes]
    assert len(sizes) >= 12 and {"track", "heading", "speed", "status", "paper_track"} <= set(names)
    assert all(w > 0 and h > 0 for _, w, h in sizes), sizes

    # Zoom the heading plot's time axis through BokehJS; the speed plot must be redrawn over
    # the same interval: its own scale (recomputed when it renders) maps its frame's left and
    # right edges to the new start and end, and its pixels change.
    def speed_state():
        return browser.execute_script(PLOT_VIEWS + """
          const v = plots.find(p => p.model.name === 'speed');
          const f = v.frame, s = f.x_scale;
          return [s.invert(f.bbox.left), s.invert(f.bbox.right),
                  v.canvas_view.primary.canvas.toDataURL()];""")

    before = speed_state()
    browser.execute_script("""
      const heading = Bokeh.documents[0].get_model_by_name('heading');
      heading.x_range.setv({start: 100, end: 200});""")
    deadline = time.perf_counter() + 10
    while time.perf_counter() < deadline:
        after = speed_state()
        if abs(after[0] - 100) < 1e-6 and abs(after[1] - 200) < 1e-6 and after[2] != before[2]:
            break
        time.sleep(0.1)
    assert after[:2] == pytest.approx([100, 200], abs=1e-6)
    assert after[2] != before[2]
    browser.execute_script("""
      const heading = Bokeh.documents[0].get_model_by_name('heading');
      heading.x_range.setv({start: 60, end: 240});""")
    assert console_errors(browser) == []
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
