"""Opens a celltopo report in headless Chromium (Debian's, through Playwright) as a reader would.

Usage: check_report.py REPORT_FOLDER SCREENSHOT.png
Fails (exit 1) on any console error, page error or failed request, on an image that the browser
does not decode (naturalWidth 0) or that Pillow cannot decode, on a referenced file that is
missing, or on a blank screenshot.

The folder is served over loopback HTTP, the way this machine kind is known to run browser tests.
One CI run saw Chromium fail six file:// image loads (net::ERR_FAILED) of files that were present
and decoded; the page is therefore loaded at most twice, in fresh browsers, and passes only if one
load is clean. The report's files are static, so a real fault (a missing or corrupt file, a bad
page) fails both loads; the first load's problems are printed either way.
"""
import functools
import http.server
import pathlib
import sys
import threading

from PIL import Image, ImageStat
from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"]
LOADS = 2


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        pass


def load_once(url: str, folder: pathlib.Path, screenshot: pathlib.Path) -> tuple[list[str], int]:
    """One page load in a fresh browser: the problems seen and the number of images."""
    problems = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1200, "height": 1600})
        page.on("console", lambda m: problems.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
        page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
        page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url} {r.failure}"))
        response = page.goto(url, wait_until="load")
        if response is None or not response.ok:
            problems.append(f"the page itself did not load: {response.status if response else 'no response'}")
        images = page.eval_on_selector_all("img", "els => els.map(e => [e.getAttribute('src'), e.complete, e.naturalWidth])")
        for src, complete, width in images:
            if not complete or width == 0:
                problems.append(f"image does not decode in the browser: {src}")
        page.screenshot(path=str(screenshot), full_page=False)
        browser.close()
    stat = ImageStat.Stat(Image.open(screenshot).convert("L"))
    if stat.stddev[0] < 5:
        problems.append(f"screenshot looks blank (grey-level std {stat.stddev[0]:.2f})")
    return problems, images


def file_problems(folder: pathlib.Path, images) -> list[str]:
    """Checks every referenced image on disk, independently of the browser."""
    problems = []
    for src, _, _ in images:
        path = folder / src
        if not path.is_file():
            problems.append(f"missing file {src}")
            continue
        try:
            with Image.open(path) as image:
                image.load()
        except Exception as e:  # Pillow raises several types for a corrupt file.
            problems.append(f"Pillow cannot decode {src}: {e}")
    return problems


def main(folder: pathlib.Path, screenshot: pathlib.Path) -> int:
    handler = functools.partial(QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
    try:
        for attempt in range(1, LOADS + 1):
            problems, images = load_once(url, folder, screenshot)
            problems += file_problems(folder, images)
            for problem in problems:
                print(f"load {attempt}: {problem}", file=sys.stderr)
            if not problems and images:
                break
    finally:
        server.shutdown()
    print(f"{len(images)} images checked, {len(problems)} problems (load {attempt} of at most {LOADS})")
    return 1 if problems or not images else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2])))
