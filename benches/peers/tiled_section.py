"""Writes the issue-18 test cloud of 10^6 cells (half uniform, half in clumps of 50 with
sigma 0.7, unit density, two types) for the tiled-diagrams benchmark in BENCHMARKS.md.
Usage: .venv/bin/python benches/peers/tiled_section.py OUT.parquet"""
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

rng = np.random.default_rng(1)
n = 1_000_000
xy = np.empty((n, 2))
uniform = n // 2
xy[:uniform] = rng.uniform(0, 1000, size=(uniform, 2))
centres = rng.uniform(0, 1000, size=((n - uniform) // 50, 2))
xy[uniform:] = np.repeat(centres, 50, axis=0) + rng.normal(scale=0.7, size=(n - uniform, 2))
cell_type = rng.integers(0, 2, size=n).astype(np.uint8)
pq.write_table(pa.table({"x": xy[:, 0], "y": xy[:, 1], "cell_type": cell_type}), sys.argv[1])
