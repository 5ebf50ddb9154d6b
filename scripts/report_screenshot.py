#!/usr/bin/env python3
"""The README's screenshot (docs/report.md): the top of a full-page screenshot of a report,
cropped and halved into a small PNG.

Usage: scripts/report_screenshot.py FULL.png OUT.png   (FULL.png: build/report-screenshots/
report.png, written by python/tests/test_report_browser.py). Needs Pillow (bokeh brings it).
"""
import sys

from PIL import Image

WIDTH, HEIGHT = 1400, 2200  # the header, the track and the first time plots


def main(source: str, target: str) -> None:
    with Image.open(source) as image:
        top = image.crop((0, 0, min(WIDTH, image.width), min(HEIGHT, image.height)))
        small = top.resize((top.width // 2, top.height // 2), Image.LANCZOS).convert("RGB")
        # 256 colours keep the plots' lines and text legible at a fraction of the bytes.
        small.quantize(colors=256).save(target, optimize=True)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
