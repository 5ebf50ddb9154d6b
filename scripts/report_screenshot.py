#!/usr/bin/env python3
"""The README's screenshot (docs/report.md, "The README's screenshot"): the top of a report as a
reader first sees it, every plot in it drawn, cropped and halved into a small PNG.

Usage: scripts/report_screenshot.py [REPORT.html [OUT.png]]
  defaults: out/lake_turns/report.html (what scripts/demo.sh writes) and docs/images/report.png.
Needs selenium (the pyproject.toml `test` extra: build/python-venv/bin/python runs this), Pillow
(bokeh brings it) and Debian's chromium and chromium-driver. python/tests/test_report_browser.py
opens its browser with chromium() below.
"""
import io
import os
import pathlib
import sys
import time

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
WIDTH, HEIGHT = 1400, 2200  # the header, the track and the first time plots
ROOT = pathlib.Path(__file__).resolve().parents[1]
#: A page not drawn by then is broken, not slow (it takes a few seconds).
DRAW_TIMEOUT_S = 60


def chromium(height: int = 1000):
    """Headless Chromium through chromedriver (nothing downloaded), WIDTH pixels wide, its console
    kept for the caller to read."""
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     f"--window-size={WIDTH},{height}", "--hide-scrollbars"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def shoot(report: pathlib.Path, target: pathlib.Path) -> None:
    from PIL import Image

    if not report.is_file():
        sys.exit(f"{report}: no report there (scripts/demo.sh writes out/lake_turns/report.html)")
    browser = chromium()
    try:
        # A window as tall as the crop (plus the browser's frame): the page lays out as it does
        # for a reader, and every section in the crop comes into view and is drawn.
        browser.get(report.resolve().as_uri())
        frame = browser.execute_script("return window.outerHeight - window.innerHeight")
        browser.set_window_size(WIDTH, HEIGHT + frame)
        deadline = time.monotonic() + DRAW_TIMEOUT_S
        while not browser.execute_script("return !!window.jaiaReport && jaiaReport.idle()"):
            if time.monotonic() > deadline:
                sys.exit(f"{report}: not drawn after {DRAW_TIMEOUT_S} s")
            time.sleep(0.1)
        time.sleep(0.5)  # the canvases' last paint after the documents went idle
        state = browser.execute_script("return {...jaiaReport.state}")
        if "track" not in state or set(state.values()) != {"drawn"}:
            sys.exit(f"{report}: sections in view not all drawn: {state}")
        errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        if errors:
            sys.exit(f"{report}: the browser's console: {errors}")
        full = browser.get_screenshot_as_png()
    finally:
        browser.quit()
    with Image.open(io.BytesIO(full)) as image:
        top = image.crop((0, 0, min(WIDTH, image.width), min(HEIGHT, image.height)))
        small = top.resize((top.width // 2, top.height // 2), Image.LANCZOS).convert("RGB")
    # 256 colours keep the plots' lines and text legible at a fraction of the bytes. Written
    # under a temporary name and renamed: the old image stays whole until the new one is.
    temporary = target.with_name(f".{target.name}.tmp")
    small.quantize(colors=256).save(temporary, format="PNG", optimize=True)
    os.replace(temporary, target)
    print(f"{target}: {target.stat().st_size / 1e3:.0f} kB, sections drawn: {', '.join(state)}")


if __name__ == "__main__":
    if len(sys.argv) > 3 or any(a.startswith("-") for a in sys.argv[1:]):
        sys.exit(__doc__)
    arguments = sys.argv[1:] + [None, None]
    shoot(pathlib.Path(arguments[0] or ROOT / "out" / "lake_turns" / "report.html"),
          pathlib.Path(arguments[1] or ROOT / "docs" / "images" / "report.png"))
