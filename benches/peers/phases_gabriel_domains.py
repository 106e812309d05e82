#!/usr/bin/env python3
"""Experiment (docs/results.md, section 5; needs numpy, scipy, polars): a scale-free rule for the annotator's same-type
domains, tested against the paper's text claims in both boxes.

Usage: python3 benches/peers/phases_gabriel_domains.py STORE PIPELINE [PIPELINE ...]
  STORE     a celltopo store (read only), e.g. /work/runs/store
  PIPELINE  the name of a pipeline run in it with labels.source: paper and its phases stage,
            e.g. box3-L10-text-scored box3-L20-text-scored

Rule tested: two same-type cells in contact (the stage's packed contact graph) join a domain
only when no cell of the other type lies in the disc on their segment (a Gabriel test against
the other type), so that a hexagonal array of single orange cells in blue breaks into single
cells at any compression. The script recomputes the domain radius and matrix fractions under
that rule from each simulation's final frame, keeps the stage's other measures, and re-runs
the classification rules (a port of src/phases/classify.rs with the default thresholds; the
`port_ok` column checks that the port gives the stage's names from the stage's measures).
Prints, per J_BO slice, how many claimed points the stage and the variant name as claimed.
"""
import collections
import csv
import os
import sys

import numpy as np
import polars as pl
from scipy.spatial import cKDTree

CRATE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

P = dict(f=0.5, sep_mixed=0.5, overlap=0.2, sep_seg=0.6, core=0.4, spot=0.6, matrix=0.5, stripe_if=0.8, stripe_el=0.8, tight=9.0, single=0.25)

def frame_measures(pos, types, L, packed_min, d=1.5):
    n = len(pos); box = 2 * L
    tree = cKDTree(pos + L, boxsize=box)
    pairs = tree.query_pairs(d, output_type="ndarray")
    deg = np.bincount(pairs.ravel(), minlength=n)
    packed = deg >= packed_min
    pairs = pairs[packed[pairs[:, 0]] | packed[pairs[:, 1]]]
    disp = lambda a, b: (pos[b] - pos[a] + L) % box - L
    nbrs = [[] for _ in range(n)]
    for i, j in pairs:
        nbrs[i].append(j); nbrs[j].append(i)
    # clusters
    lab = np.arange(n)
    def find(x):
        while lab[x] != x:
            lab[x] = lab[lab[x]]; x = lab[x]
        return x
    for i, j in pairs:
        a, b = find(i), find(j)
        if a != b: lab[max(a, b)] = min(a, b)
    cl = np.array([find(i) for i in range(n)])
    comp = {}
    for i in range(n):
        comp.setdefault(cl[i], [0, 0])[types[i]] += 1
    size = {k: v[0] + v[1] for k, v in comp.items()}
    mixed = np.array([size[cl[i]] >= 3 and comp[cl[i]][0] >= 3 and comp[cl[i]][1] >= 3 for i in range(n)])
    # Gabriel-blocked same-type edges
    dl = np.arange(n)
    def dfind(x):
        while dl[x] != x:
            dl[x] = dl[dl[x]]; x = dl[x]
        return x
    adj = [[] for _ in range(n)]
    for i, j in pairs:
        if types[i] != types[j]: continue
        v = disp(i, j); mid = pos[i] + v / 2; r2 = (v @ v) / 4
        blocked = False
        for k in nbrs[i]:
            if types[k] == types[i]: continue
            w = (pos[k] - mid + L) % box - L
            if w @ w < r2: blocked = True; break
        if not blocked:
            a, b = dfind(i), dfind(j)
            if a != b: dl[max(a, b)] = min(a, b)
            adj[i].append(j); adj[j].append(i)
    dom = np.array([dfind(i) for i in range(n)])
    out = {}
    for t, name in ((0, "blue"), (1, "orange")):
        members = [i for i in range(n) if types[i] == t and mixed[i]]
        if not members:
            out[f"{name}_domain_radius"] = 0.0; out[f"{name}_matrix"] = 0.0; continue
        rw = 0.0; mat = 0
        for r in set(dom[members]):
            cells = [i for i in members if dom[i] == r]
            # unwrap by BFS over domain edges
            p = {cells[0]: pos[cells[0]]}; q = [cells[0]]
            while q:
                a = q.pop()
                for b in adj[a]:
                    if b not in p: p[b] = p[a] + disp(a, b); q.append(b)
            xy = np.array([p[c] for c in cells])
            rad = np.sqrt(((xy - xy.mean(0)) ** 2).sum(1).mean()) if len(cells) > 1 else 0.0
            rw += rad * len(cells)
            if rad > P["spot"]: mat += len(cells)
        out[f"{name}_domain_radius"] = rw / len(members); out[f"{name}_matrix"] = mat / len(members)
    return out

def classify(m):
    bc, oc = m["blue_clustered"] > P["f"], m["orange_clustered"] > P["f"]
    if not bc and not oc: return "i"
    if bc and not oc: return "ii"
    if oc and not bc: return "iii"
    if m["mixed_fraction"] <= P["sep_mixed"] or m["interpenetration"] >= P["overlap"]: return "iv"
    spots = lambda r, mat: r <= P["spot"] and mat >= P["matrix"]
    if spots(m["orange_domain_radius"], m["blue_matrix"]):
        if m["orange_domain_radius"] <= P["single"]: return "xi"
        return "x" if m["blue_coordination"] >= P["tight"] else "vii"
    if spots(m["blue_domain_radius"], m["orange_matrix"]): return "viii"
    if m["radial_segregation"] >= P["core"]: return "ix"
    if not (m["blue_elongation"] >= P["stripe_el"] and m["orange_elongation"] >= P["stripe_el"]):
        return "iv" if m["mixed_segregation"] >= P["sep_seg"] else "v"
    thin = m["blue_interface"] >= P["stripe_if"] and m["orange_interface"] >= P["stripe_if"]
    return "vi" if thin else "xii"

def claims():
    """The paper's non-conflicting constant-population claims: (j_bb, j_oo, j_bo) -> phase."""
    found = collections.defaultdict(set)
    with open(os.path.join(CRATE, "reference", "paper_phase_claims.csv")) as f:
        for r in csv.DictReader(f):
            if r["population"] == "constant":
                found[(round(float(r["j_bb"]), 2), round(float(r["j_oo"]), 2), round(float(r["j_bo"]), 2))].add(r["phase"])
    return {k: next(iter(v)) for k, v in found.items() if len(v) == 1}


def main():
    store, pipelines = sys.argv[1], sys.argv[2:]
    claimed = claims()
    for pipeline in pipelines:
        cat = pl.read_parquet(os.path.join(store, "pipelines", pipeline, "catalog.parquet"))
        rows = []
        for c in cat.iter_rows(named=True):
            label = claimed.get((round(c["j_bb"], 2), round(c["j_oo"], 2), round(c["j_bo"], 2)))
            if label is None:
                continue
            stage = pl.read_parquet(os.path.join(store, c["phases_path"])).row(0, named=True)
            d = pl.read_parquet(os.path.join(store, c["positions_path"]))
            d = d.filter(pl.col("frame") == d["frame"].max())
            pos = np.stack([d["x"].to_numpy(), d["y"].to_numpy()], 1)
            types = d["cell_type"].to_numpy().astype(int)
            variant = dict(stage)
            variant.update(frame_measures(pos, types, float(c["half_width"]), stage["packed_min_contacts"]))
            rows.append(dict(j_bo=c["j_bo"], label=label, stage=stage["phase"], variant=classify(variant), port=classify(stage)))
        d = pl.DataFrame(rows)
        print(pipeline)
        print(d.group_by("j_bo").agg(
            (pl.col("stage") == pl.col("label")).sum().alias("stage_agrees"),
            (pl.col("variant") == pl.col("label")).sum().alias("variant_agrees"),
            (pl.col("port") == pl.col("stage")).mean().alias("port_ok"),
            pl.len().alias("claimed"),
        ).sort("j_bo"))


if __name__ == "__main__":
    main()
