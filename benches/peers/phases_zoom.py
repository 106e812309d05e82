#!/usr/bin/env python3
"""Zoomed views of the largest cluster of selected simulations (cells drawn at their true
diameter ~1), to judge by eye what the annotator's measures see.

Usage: .venv/bin/python benches/peers/phases_zoom.py J_BO [DATA_DIR] [LABELS_CSV] [J_BB,J_OO ...]
Writes DATA_DIR/zoom_jbo_<J_BO>.png (all sims of the slice when no points are given).
"""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import EllipseCollection
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from phases_slice import arguments, save_sheet, slice_rows, title_panel

j_bo, data, labels, points = arguments()
wanted = [tuple(p.split(",")) for p in points]
rows = [r for r in slice_rows(data, j_bo) if not wanted or (r["j_bb"], r["j_oo"]) in wanted]
rows.sort(key=lambda r: (r["j_bb"], r["j_oo"]))
cols = 8
nrows = max(1, (len(rows) + cols - 1) // cols)
fig, axes = plt.subplots(nrows, cols, figsize=(3 * cols, 3 * nrows), squeeze=False)
for ax in axes.flat:
    ax.set_xticks([]); ax.set_yticks([])
for ax, r in zip(axes.flat, rows):
    cells = np.loadtxt(os.path.join(data, r["file"]), delimiter=",", skiprows=1)
    types, pts = cells[:, 1].astype(int), cells[:, 2:4]
    L = float(r["half_width"])
    pairs = np.array(sorted(cKDTree(pts + L, boxsize=2 * L).query_pairs(1.5)))
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(pts),) * 2)
    _, lab = connected_components(g, directed=False)
    big = np.bincount(lab).argmax()
    anchor = pts[np.flatnonzero(lab == big)[0]]
    rel = (pts - anchor + L) % (2 * L) - L  # periodic view centred on the cluster
    centre = rel[lab == big].mean(axis=0)
    for t, colour in ((0, "tab:blue"), (1, "tab:orange")):
        sel = types == t
        ax.add_collection(EllipseCollection(np.ones(sel.sum()), np.ones(sel.sum()), 0, units="xy",
                                            offsets=rel[sel], transOffset=ax.transData,
                                            facecolors=colour, edgecolors="k", linewidths=0.3, alpha=0.8))
    ax.set_xlim(centre[0] - 7, centre[0] + 7); ax.set_ylim(centre[1] - 7, centre[1] + 7)
    ax.set_aspect("equal")
    title_panel(ax, r, labels, 10)
fig.suptitle(f"J_BO = {j_bo}: largest cluster (cells at diameter 1); title paper/ours", fontsize=14)
save_sheet(fig, data, f"zoom_jbo_{j_bo}.png", 55)
