#!/usr/bin/env python3
"""The `steady` stage's per-frame cost: celltopo's Rips on the torus (and on the same points
Euclidean) against ripser.py on the torus distance matrix, threshold 20, maxdim 1, CPU ms
(median of 3).

Usage: python3 benches/peers/rips_torus_frames.py HALF_WIDTH FRAME.csv [FRAME.csv ...]
  FRAME.csv  a final frame as benches/peers/phases_agreement.py writes them (columns
             cell,cell_type,x,y), from a box [-HALF_WIDTH, HALF_WIDTH)^2
Needs numpy, ripser (0.6.15 was measured) and `cargo bench --bench topology_rips --no-run`.
"""
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from ripser import ripser

CRATE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def bench_binary():
    found = [p for p in glob.glob(os.path.join(CRATE, "target", "release", "deps", "topology_rips-*")) if os.access(p, os.X_OK) and not p.endswith(".d")]
    if not found:
        sys.exit("build it first: cargo bench --bench topology_rips --no-run")
    return max(found, key=os.path.getmtime)


def main():
    half_width, frames = float(sys.argv[1]), sys.argv[2:]
    binary = bench_binary()
    print("| frame | celltopo torus ms | celltopo Euclidean ms | ripser.py torus ms | H1 bars (torus) |")
    print("|---|---:|---:|---:|---:|")
    for frame in frames:
        table = np.genfromtxt(frame, delimiter=",", names=True)
        points = np.column_stack([table["x"], table["y"]])
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write("x,y\n" + "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in points))
            cloud = f.name
        run = lambda *extra: json.loads(subprocess.run([binary, "--points", cloud, "--repeat", "3", *extra], capture_output=True, text=True, check=True).stdout)
        torus, euclidean = run("--torus", str(half_width)), run()
        os.unlink(cloud)
        gap = np.abs(points[:, None, :] - points[None, :, :])
        gap = np.minimum(gap, 2 * half_width - gap)
        distances = np.sqrt((gap**2).sum(-1))
        times = []
        for _ in range(3):
            start = time.process_time()
            result = ripser(distances, distance_matrix=True, maxdim=1, thresh=20.0)
            times.append(time.process_time() - start)
        assert len(result["dgms"][1]) == torus["h1"], f"{frame}: H1 bar counts differ"
        print(f"| {os.path.basename(frame)} | {torus['median_cpu_ms']:.1f} | {euclidean['median_cpu_ms']:.1f} | {1e3 * np.median(times):.1f} | {torus['h1']} |")


if __name__ == "__main__":
    main()
