#!/usr/bin/env python3
"""Could a domain-shape measure name the labyrinth (xii)? The measures of one pipeline's claimed
runs, beside the same frames with their types shuffled.

    .venv/bin/python benches/peers/phases_strand_aspect.py STORE PIPELINE [--shuffles 4] [--seed 1]
        [--pair SEGREGATION ASPECT]

For each simulation the paper's text claims a phase for (the pipeline's labels), takes the final
frame of blue and orange and measures, with scipy alone (cKDTree with the periodic box,
csgraph for components and hop distances):
- contacts per cell: pairs closer than 1.5, the model's interaction range and the annotator's
  contact distance (a close packing at the force law's rest spacing has 6);
- the first-shell segregation index `1 - h/h0` over each cell's 6 nearest contacts (h: the
  heterotypic share, h0 its value when the types are shuffled over the cells), and the share of
  blue and of orange cells with a cell of the other type among their 6 nearest (interface);
- the strand aspect of each type: over its domains of 3 or more cells (same-type contacts in
  which one cell is among the other's 6 nearest, as `phases.domain_shell`), the size-weighted
  mean of (d + 1)^2 / n, d the hop diameter, n the size. A compact round domain gives about 4/3,
  a strand l cells long and w wide about l / w however it bends.
Every measure is also taken on the same positions with the types shuffled (`--shuffles` draws,
seeded): random mixing, the null the labyrinth must stand out from. Every contact counts (the
stage's packed filter and its restriction to mixed clusters are left out: in the dense box
nearly every cell is in one mixed cluster). Prints one Markdown row per run and one per claimed
phase (ranges), to three decimals; with --pair, per claimed phase how many runs have a
first-shell segregation and an orange strand aspect at least those (the pair fitted to the
J_BO = 0.25 slice, 0.3 and 2, checked on another). Used in docs/results.md ("Labyrinths").
Opens the store read-only.
"""
import argparse
import os

import numpy as np
import polars as pl
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, shortest_path
from scipy.spatial import cKDTree

# The claimed runs and table printer of the script beside this one (on sys.path from this folder).
from annotator_names import claimed_runs, markdown

CONTACT, SHELL, MIN_DOMAIN = 1.5, 6, 3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("pipeline")
    parser.add_argument("--shuffles", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--pair", type=float, nargs=2, metavar=("SEGREGATION", "ASPECT"))
    args = parser.parse_args()
    runs = claimed_runs(args.store, args.pipeline).sort("j_bo", "j_bb", "j_oo")
    rng = np.random.default_rng(args.seed)
    rows = []
    for run in runs.iter_rows(named=True):
        positions = pl.read_parquet(os.path.join(args.store, run["positions_path"]))
        final = positions.filter((pl.col("frame") == positions["frame"].max()) & (pl.col("cell_type") < 2))
        points, types = final.select("x", "y").to_numpy(), final["cell_type"].to_numpy()
        frame = Frame(points, run["half_width"])
        observed = frame.measures(types)
        shuffled = [frame.measures(rng.permutation(types)) for _ in range(args.shuffles)]
        rows.append({"j_bo": run["j_bo"], "j_bb": run["j_bb"], "j_oo": run["j_oo"], "claim": run["claim"], "named": run["phase"],
                     "cells": len(types), "contacts per cell": frame.coordination, **observed,
                     **{f"{k} shuffled": float(np.mean([s[k] for s in shuffled])) for k in observed}})
    table = pl.DataFrame(rows)
    print(markdown(table))
    print()
    measures = [c for c in table.columns if c not in ("j_bo", "j_bb", "j_oo", "claim", "named")]
    ranges = table.group_by("claim").agg(pl.len().alias("runs"), *[pl.format("{}–{}", pl.col(c).min().round(2), pl.col(c).max().round(2)).alias(c) for c in measures]).sort("claim")
    print(markdown(ranges))
    if args.pair:
        segregation, aspect = args.pair
        passes = (pl.col("segregation (shell)") >= segregation) & (pl.col("orange strand aspect") >= aspect)
        print(f"\nsegregation (shell) >= {segregation} and orange strand aspect >= {aspect}:\n")
        print(markdown(table.group_by("claim").agg(pl.len().alias("runs"), passes.sum().alias("pass")).sort("claim")))


class Frame:
    """The contact graph of one frame's positions, which the measures of any type assignment share."""

    def __init__(self, points, half_width):
        side = 2 * half_width
        tree = cKDTree(points + half_width, boxsize=side)
        self.n = len(points)
        self.pairs = np.array(sorted(tree.query_pairs(CONTACT)), dtype=int).reshape(-1, 2)
        self.coordination = 2 * len(self.pairs) / self.n
        # Each cell's SHELL nearest contacts (the query's first column is the cell itself).
        distance, index = tree.query(points + half_width, k=SHELL + 1, distance_upper_bound=CONTACT)
        self.nearest = [set(j for j, d in zip(row_i[1:], row_d[1:]) if np.isfinite(d)) for row_i, row_d in zip(index, distance)]
        self.in_shell = np.array([j in self.nearest[i] or i in self.nearest[j] for i, j in self.pairs], dtype=bool)

    def measures(self, types):
        hetero_shell = [sum(types[j] != types[i] for j in self.nearest[i]) for i in range(self.n)]
        shell_total = sum(len(s) for s in self.nearest)
        counts = np.bincount(types, minlength=2)
        random_hetero = 1 - (counts * (counts - 1)).sum() / (self.n * (self.n - 1))
        interface = np.array([h > 0 for h in hetero_shell])
        out = {"segregation (shell)": 1 - sum(hetero_shell) / shell_total / random_hetero}
        same = (types[self.pairs[:, 0]] == types[self.pairs[:, 1]]) & self.in_shell
        edges = self.pairs[same]
        graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(self.n, self.n)).tocsr()
        _, domain = connected_components(graph, directed=False)
        for t, name in ((0, "blue"), (1, "orange")):
            out[f"{name} interface (shell)"] = float(interface[types == t].mean())
            weighted, weight = 0.0, 0
            for label in np.unique(domain[types == t]):
                members = np.flatnonzero(domain == label)
                if len(members) < MIN_DOMAIN:
                    continue
                hops = shortest_path(graph[members][:, members], directed=False, unweighted=True)
                weighted += (hops.max() + 1) ** 2
                weight += len(members)
            out[f"{name} strand aspect"] = weighted / weight if weight else 0.0
        return out


if __name__ == "__main__":
    main()
