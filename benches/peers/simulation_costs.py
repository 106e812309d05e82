#!/usr/bin/env python3
"""What each finished simulation of a celltopo store cost and how many cells it ended with.

    .venv/bin/python benches/peers/simulation_costs.py STORE [--proliferating] [--half-width L]

One row per `simulate` artifact (its record `<key>.json` and run record `<key>.run.json`, both
written only once the artifact is complete): J_BB, J_OO, J_BO, L, N at the start, the division
order (proliferating runs), wall seconds, and the final frame's cells per type. Then the mean
and total wall time per group (proliferating or not, L). The store is only read.
"""
import argparse
import glob
import json
import os
import statistics

import pyarrow.compute as pc
import pyarrow.parquet as pq

parser = argparse.ArgumentParser()
parser.add_argument("store")
parser.add_argument("--proliferating", action="store_true", help="only proliferating runs")
parser.add_argument("--half-width", type=float, help="only this box")
args = parser.parse_args()

rows = []
for record_path in sorted(glob.glob(os.path.join(args.store, "objects", "*", "*.json"))):
    name = os.path.basename(record_path)
    if name.startswith(".tmp") or name.endswith(".run.json") or name.endswith(".task.json"):
        continue
    with open(record_path) as f:
        record = json.load(f)
    if record.get("preimage", {}).get("stage") != "simulate":
        continue
    base = record_path[: -len(".json")]
    if not (os.path.exists(base + ".run.json") and os.path.exists(base + ".parquet")):
        continue
    model = record["preimage"]["params"]["model"]
    proliferation = model.get("proliferation")
    if args.proliferating and not proliferation:
        continue
    if args.half_width is not None and model["half_width"] != args.half_width:
        continue
    with open(base + ".run.json") as f:
        wall = json.load(f)["wall_seconds"]
    table = pq.read_table(base + ".parquet", columns=["frame", "cell_type"])
    last = table.filter(pc.equal(table["frame"], pc.max(table["frame"])))
    types = last["cell_type"].to_pylist()
    a = model["adhesion"]
    rows.append({
        "j_bb": a[0][0], "j_oo": a[1][1], "j_bo": a[0][1], "L": model["half_width"], "n0": model["n_cells"],
        "order": proliferation.get("division_order", "synchronous") if proliferation else "-",
        "wall_s": wall, "final": len(types), "per_type": [types.count(t) for t in range(len(a))],
    })

print("| J_BB | J_OO | J_BO | L | N0 | division | wall s | final N (per type) |")
print("|---|---|---|---|---|---|---:|---|")
for r in sorted(rows, key=lambda r: (r["L"], r["order"], r["j_bo"], r["j_bb"], r["j_oo"])):
    per_type = " / ".join(str(n) for n in r["per_type"])
    print(f"| {r['j_bb']} | {r['j_oo']} | {r['j_bo']} | {r['L']:g} | {r['n0']} | {r['order']} | {r['wall_s']:.0f} | {r['final']} ({per_type}) |")
groups = {}
for r in rows:
    groups.setdefault((r["order"], r["L"]), []).append(r)
print()
for (order, box), group in sorted(groups.items()):
    walls = [r["wall_s"] for r in group]
    finals = [r["final"] for r in group]
    print(f"division {order}, L = {box:g}: {len(group)} runs, wall mean {statistics.mean(walls):.0f} s, "
          f"total {sum(walls) / 3600:.2f} h; final N {min(finals)}-{max(finals)}")
