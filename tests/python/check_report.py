"""Opens a celltopo report in headless Chromium (Debian's, through Playwright) as a reader would.

Usage: check_report.py REPORT_FOLDER SCREENSHOT.png
Fails (exit 1) on any console error, page error or failed request, on an image that does not
decode (naturalWidth 0), on a referenced file that is missing, or on a blank screenshot.
"""
import pathlib
import sys

from PIL import Image, ImageStat
from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def main(folder: pathlib.Path, screenshot: pathlib.Path) -> int:
    page_path = folder / "index.html"
    problems = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1200, "height": 1600})
        page.on("console", lambda m: problems.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
        page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
        page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url} {r.failure}"))
        page.goto(page_path.resolve().as_uri(), wait_until="load")
        images = page.eval_on_selector_all("img", "els => els.map(e => [e.getAttribute('src'), e.complete, e.naturalWidth])")
        for src, complete, width in images:
            if not (folder / src).is_file():
                problems.append(f"missing file {src}")
            if not complete or width == 0:
                problems.append(f"image does not decode: {src}")
        page.screenshot(path=str(screenshot), full_page=False)
        browser.close()
    stat = ImageStat.Stat(Image.open(screenshot).convert("L"))
    if stat.stddev[0] < 5:
        problems.append(f"screenshot looks blank (grey-level std {stat.stddev[0]:.2f})")
    for problem in problems:
        print(problem, file=sys.stderr)
    print(f"{len(images)} images checked, {len(problems)} problems")
    return 1 if problems or not images else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])))
