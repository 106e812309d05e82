#!/usr/bin/env python3
"""Render the extracted final frames of one J_BO slice as an 8x8 grid of panels (J_BB rows,
J_OO columns) for eyeballing the annotator's labels against the pictures.

Usage: .venv/bin/python benches/peers/phases_render.py J_BO [DATA_DIR] [LABELS_CSV]
Writes DATA_DIR/render_jbo_<J_BO>.png. With LABELS_CSV (the `--csv` output of
examples/phases_agreement.rs) each panel title shows paper label / our label.
"""
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from phases_slice import arguments, save_sheet, slice_rows, title_panel

j_bo, data, labels, _ = arguments()
grid = ["0.00", "0.01", "0.05", "0.09", "0.13", "0.17", "0.21", "0.25"]
rows = slice_rows(data, j_bo)
fig, axes = plt.subplots(8, 8, figsize=(24, 24))
for ax in axes.flat:
    ax.set_xticks([]); ax.set_yticks([])
for r in rows:
    ax = axes[grid.index(r["j_bb"]), grid.index(r["j_oo"])]
    with open(os.path.join(data, r["file"]), newline="") as f:
        cells = list(csv.DictReader(f))
    L = float(r["half_width"])
    for t, colour in (("0", "tab:blue"), ("1", "tab:orange")):
        xs = [float(c["x"]) for c in cells if c["cell_type"] == t]
        ys = [float(c["y"]) for c in cells if c["cell_type"] == t]
        ax.scatter(xs, ys, s=9, c=colour, linewidths=0)
    ax.set_xlim(-L, L); ax.set_ylim(-L, L); ax.set_aspect("equal")
    title_panel(ax, r, labels, 11)
fig.suptitle(f"J_BO = {j_bo}: rows J_BB, columns J_OO (title: paper/ours)", fontsize=16)
save_sheet(fig, data, f"render_jbo_{j_bo}.png", 50)
