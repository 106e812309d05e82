#!/usr/bin/env python3
"""Extract the final frame of every finished `simulate` artifact of a celltopo store into CSVs.

Usage: /work/main/.venv/bin/python benches/peers/phases_agreement.py [STORE] [OUT_DIR]
  STORE   default /work/runs/store (opened read-only; nothing is ever written there)
  OUT_DIR default data/ next to this script's crate

Only constant-population two-type simulations are extracted (the claims the example scores are
of such runs).
A simulation is "finished" when its parquet file has its sibling `<key>.json` record (a parquet
file without the record is still being written). For each one this writes
  OUT_DIR/frames/<j_bb>_<j_oo>_<j_bo>_<key8>.csv   columns cell,cell_type,x,y (final frame)
and OUT_DIR/index.csv with one row per simulation:
  file,key,j_bb,j_oo,j_bo,half_width,n_cells,frame,step,seed
(seed: the simulation's own seed, from which the example tells replicates apart).
Already extracted keys are skipped, so the script can be rerun while a sweep is running.
Then `cargo run --release --example phases_agreement -- OUT_DIR` classifies them.
"""
import csv
import glob
import json
import os
import sys

import pyarrow.parquet as pq
import pyarrow.compute as pc

CRATE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
store = sys.argv[1] if len(sys.argv) > 1 else "/work/runs/store"
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(CRATE, "data")
frames_dir = os.path.join(out, "frames")
os.makedirs(frames_dir, exist_ok=True)
index_path = os.path.join(out, "index.csv")
FIELDS = ["file", "key", "j_bb", "j_oo", "j_bo", "half_width", "n_cells", "frame", "step", "seed"]

rows = {}
if os.path.exists(index_path):
    with open(index_path, newline="") as f:
        for row in csv.DictReader(f):
            rows[row["key"]] = row

new = 0
for path in sorted(glob.glob(os.path.join(store, "objects", "*", "*.parquet"))):
    key = os.path.basename(path)[: -len(".parquet")]
    if key in rows or not os.path.exists(path[: -len(".parquet")] + ".json"):
        continue
    meta = pq.read_metadata(path).metadata or {}
    if meta.get(b"celltopo.stage") != b"simulate":
        continue
    params = json.loads(meta[b"celltopo.params"])
    model = params["model"]
    if len(model["adhesion"]) != 2 or model.get("proliferation"):
        continue  # the claims are of constant two-type runs; other runs' are not comparable
    (j_bb, j_bo), (j_ob, j_oo) = model["adhesion"]
    assert j_bo == j_ob, f"{path}: asymmetric adhesion {model['adhesion']}"
    table = pq.read_table(path, columns=["frame", "step", "cell", "cell_type", "x", "y"])
    last = pc.max(table["frame"]).as_py()
    final = table.filter(pc.equal(table["frame"], last)).sort_by("cell")
    name = f"{j_bb:.2f}_{j_oo:.2f}_{j_bo:.2f}_{key[:8]}.csv"
    with open(os.path.join(frames_dir, name), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["cell", "cell_type", "x", "y"])
        for c, t, x, y in zip(*(final[k].to_pylist() for k in ["cell", "cell_type", "x", "y"])):
            w.writerow([c, t, repr(x), repr(y)])
    rows[key] = {
        "file": os.path.join("frames", name), "key": key,
        "j_bb": f"{j_bb:.2f}", "j_oo": f"{j_oo:.2f}", "j_bo": f"{j_bo:.2f}",
        "half_width": model["half_width"], "n_cells": final.num_rows,
        "frame": last, "step": final["step"][0].as_py(), "seed": params["seed"],
    }
    new += 1

with open(index_path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=FIELDS)
    w.writeheader()
    for row in sorted(rows.values(), key=lambda r: (r["j_bo"], r["j_bb"], r["j_oo"])):
        w.writerow(row)
print(f"{new} new, {len(rows)} simulations in {index_path}")
