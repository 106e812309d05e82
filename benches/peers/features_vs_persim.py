#!/usr/bin/env python3
"""Time celltopo's feature families against the peer tools on the same inputs, in one run.

    .venv/bin/python benches/peers/features_vs_persim.py            # from the crate root

Makes synthetic inputs (an 821-bar H1 diagram -- the size quoted in issue 5 -- a 199-bar H0
diagram, and cell clouds of N = 200 and 3000 at the paper's density), writes them to a JSON
file, times

* persim 0.4.1's PersistenceImager.transform, configured as the authors did (H1: birth
  [0, 20] x persistence [0, 10], pixel 0.1, sigma 0.05; H0: birth [0, 1] averaged);
* the authors' Gaussian persistence curve (`fast_gauss_persistence_curve`: scalar
  scipy.stats.norm.cdf calls) and a vectorised scipy version of the same formula;
* a vectorised numpy implementation of the order parameters (sorted distances + searchsorted;
  the authors' own loops are O(N^2 * n_r) in pure Python and far slower still);

then runs `cargo bench --bench features -- INPUT.json` on the same file and prints a
Markdown table. Everything is single-threaded; times are medians of thread CPU time.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from importlib.metadata import version

import numpy as np
from persim import PersistenceImager
from scipy import stats

RNG = np.random.default_rng(7)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def median_time(f, min_total=1.0, min_runs=3, max_runs=200):
    """Median thread CPU time of one call, in microseconds (the machine is shared, so wall
    time would mostly measure the other sessions; the Rust side measures the same way)."""
    f()  # warm-up
    samples = []
    start = time.perf_counter()
    while len(samples) < min_runs or (time.perf_counter() - start < min_total and len(samples) < max_runs):
        t = time.thread_time()
        f()
        samples.append(time.thread_time() - t)
    return float(np.median(samples)) * 1e6


def make_inputs():
    births = RNG.uniform(0, 16, 821)
    h1 = np.column_stack([births, births + 3.0 * RNG.uniform(size=821) * RNG.uniform(size=821)])
    h0 = np.column_stack([np.zeros(199), RNG.uniform(0, 4, 199)])
    cells = []
    for n in (200, 3000):
        half_width = 10.0 * math.sqrt(n / 200)
        cells.append({"name": f"N{n}", "x": RNG.uniform(-half_width, half_width, n).tolist(),
                      "y": RNG.uniform(-half_width, half_width, n).tolist(),
                      "cell_type": (RNG.uniform(size=n) < 0.4).astype(int).tolist()})
    return h1, h0, cells


def imager(birth_range, pers_range):
    pim = PersistenceImager()
    pim.pixel_size = 0.1
    pim.birth_range = birth_range
    pim.pers_range = pers_range
    pim.weight_params = {"n": 1}
    pim.kernel_params = {"sigma": 0.05}
    return pim


def authors_curve(barcode, delta_eps=0.1, eps_max=20.0, sigma=0.05):
    out = []
    for t in np.arange(0, eps_max, delta_eps):
        acc = 0.0
        for c, d in barcode:
            if d == float("inf"):
                continue
            acc += (d - c) * stats.norm.cdf(t, loc=c, scale=sigma) * (1.0 - stats.norm.cdf(t, loc=d, scale=sigma))
        out.append(acc / len(barcode) if len(barcode) else acc)
    return out


def vectorised_curve(barcode, delta_eps=0.1, eps_max=20.0, sigma=0.05):
    t = np.arange(0, eps_max, delta_eps)[:, None]
    b, d = barcode[:, 0][None, :], barcode[:, 1][None, :]
    return ((d - b) * stats.norm.cdf(t, loc=b, scale=sigma) * stats.norm.sf(t, loc=d, scale=sigma)).sum(axis=1) / len(barcode)


def numpy_order_params(x, y, types, r_grid=np.linspace(0, 20, 100), n_theta=100):
    """All three subsets' RDF and ADF blocks, vectorised (ordered pairs i != j)."""
    x, y, types = np.asarray(x), np.asarray(y), np.asarray(types)
    n = len(x)
    dx, dy = x[None, :] - x[:, None], y[None, :] - y[:, None]
    dist = np.hypot(dx, dy)
    off = ~np.eye(n, dtype=bool)
    ti, tj = types[:, None], types[None, :]
    rdf = {}
    for label, hom, het, het_norm in [
        ("all", off, off & (ti != tj), n * n),
        ("B", off & (tj == 0), off & (ti == 0) & (tj == 1), n * np.sum(types == 0)),
        ("O", off & (tj == 1), off & (ti == 1) & (tj == 0), n * np.sum(types == 1)),
    ]:
        rdf[label] = (np.searchsorted(np.sort(dist[hom]), r_grid, side="right") / (n * n),
                      np.searchsorted(np.sort(dist[het]), r_grid, side="right") / het_norm)
    return rdf


def numpy_angular(x, y, types, n_theta=100):
    x, y, types = np.asarray(x), np.asarray(y), np.asarray(types)
    n = len(x)
    angle = np.arctan2(y[None, :] - y[:, None], x[None, :] - x[:, None])
    angle = np.where(angle < 0, angle + 2 * np.pi, angle)
    width = 2 * np.pi / n_theta
    bins = np.floor(angle / width + 0.5).astype(int) % n_theta
    off = ~np.eye(n, dtype=bool)
    tj = np.broadcast_to(types[None, :], (n, n))
    return {label: np.bincount(bins[mask], minlength=n_theta) / (n * n)
            for label, mask in [("all", off), ("B", off & (tj == 0)), ("O", off & (tj == 1))]}


def main():
    h1, h0, cells = make_inputs()
    peer = {}
    pim1 = imager((0.0, 20.0), (0.0, 10.0))
    peer["h1_image"] = ("persim 0.4.1", median_time(lambda: pim1.transform(h1, skew=True)))
    pim0 = imager((0.0, 1.0), (0.0, 20.0))
    peer["h0_image"] = ("persim 0.4.1", median_time(lambda: pim0.transform(h0, skew=False).mean(axis=0)))
    # The authors' scalar loop is slow: one run is enough to time it.
    for key, dgm in (("curve_h1", h1), ("curve_h0", h0)):
        t = time.thread_time()
        authors_curve(dgm)
        authors_us = (time.thread_time() - t) * 1e6
        peer[key] = ("scipy, authors' loop / vectorised",
                     (authors_us, median_time(lambda: vectorised_curve(dgm))))
    for c in cells:
        peer[f"radial_{c['name']}"] = ("numpy vectorised", median_time(lambda: numpy_order_params(c["x"], c["y"], c["cell_type"]), min_total=0.5))
        peer[f"angular_{c['name']}"] = ("numpy vectorised", median_time(lambda: numpy_angular(c["x"], c["y"], c["cell_type"]), min_total=0.5))

    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as fh:
        json.dump({"h1": h1.tolist(), "h0": h0.tolist(), "cells": cells}, fh)
        path = fh.name
    env = dict(os.environ, CARGO_TARGET_DIR=os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
    out = subprocess.run(["cargo", "bench", "--bench", "features", "--", path], cwd=ROOT, env=env,
                         capture_output=True, text=True, check=True).stdout
    os.unlink(path)
    ours = {line.split()[1]: float(line.split()[2]) for line in out.splitlines() if line.startswith("RESULT ")}
    labels = [line.split("|")[1].strip() for line in out.splitlines() if line.startswith("| ") and "µs" in line]

    print(f"persim {version('persim')}, scipy {version('scipy')}, numpy {np.__version__}, python {sys.version.split()[0]}")
    print()
    print("| computation | celltopo | peer | peer time | speed-up |")
    print("|---|---|---|---|---|")
    for (key, us), label in zip(ours.items(), labels):
        tool, peer_us = peer[key]
        if isinstance(peer_us, tuple):
            times = " / ".join(f"{v / 1e3:.1f} ms" for v in peer_us)
            speedup = " / ".join(f"{v / us:.0f}x" for v in peer_us)
        else:
            times, speedup = f"{peer_us / 1e3:.2f} ms", f"{peer_us / us:.0f}x"
        print(f"| {label} | {us / 1e3:.3f} ms | {tool} | {times} | {speedup} |")


if __name__ == "__main__":
    main()
