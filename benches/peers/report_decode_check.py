"""Decodes every PNG of a demo report with Pillow (an independent decoder) and prints a table.

Run after `REPORT_DEMO_DIR=DIR cargo test --test main report_demo_page`:
    .venv/bin/python benches/peers/report_decode_check.py DIR
Fails (exit 1) if an image does not decode, is blank, or an <img> of index.html is missing.
"""
import pathlib
import re
import sys

import PIL
from PIL import Image, ImageStat

root = pathlib.Path(sys.argv[1])
html = (root / "index.html").read_text()
sources = re.findall(r'<img src="([^"]+)"', html)
print(f"Pillow {PIL.__version__}; {len(sources)} images in index.html")
print(f"{'file':40} {'size':>11} {'frames':>6} {'grey stddev':>11} {'bytes':>8}")
failed = False
for source in sources:
    path = root / source
    if not path.exists():
        print(f"{source}: MISSING")
        failed = True
        continue
    with Image.open(path) as image:
        frames = getattr(image, "n_frames", 1)
        image.load()
        stddev = ImageStat.Stat(image.convert("L")).stddev[0]
        print(f"{source:40} {image.size[0]:>5}x{image.size[1]:<5} {frames:>6} {stddev:>11.1f} {path.stat().st_size:>8}")
        if stddev < 3:
            failed = True
sys.exit(1 if failed else 0)
