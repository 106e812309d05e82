#!/usr/bin/env python3
"""Every score row of one pipeline in a celltopo store, with its per-slice and per-phase breakdown.

    .venv/bin/python benches/peers/score_rows.py STORE PIPELINE [--reduction none] [--feature h0+h1]
        [--cell-types blue+orange] [--family images] [--phases]

Reads the pipeline's state.json (written by its last `celltopo run`) for the keys of its score
tasks, i.e. the rows its `results.md` shows, and keeps those whose combination matches the
filters (a filter left out matches everything). Prints Markdown: one row per
combination (group, family, cell types, feature, reduction, k, n scored, one-to-one and
many-to-one accuracy, ARI, NMI, then one-to-one accuracy per J_BO slice); with --phases also each
phase's recall and the clusters it went to. Opens the store read-only.
"""
import argparse
import json
import os

import polars as pl


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("pipeline")
    parser.add_argument("--reduction")
    parser.add_argument("--feature")
    parser.add_argument("--cell-types")
    parser.add_argument("--family")
    parser.add_argument("--phases", action="store_true")
    args = parser.parse_args()

    tasks = pipeline_tasks(args.store, args.pipeline)
    rows = []
    for name in sorted(name for name in tasks if name.startswith("score[")):
        for row in artifact(args.store, tasks[name]).iter_rows(named=True):
            if all(
                value is None or row[column] == value
                for column, value in [
                    ("reduction", args.reduction),
                    ("feature", args.feature),
                    ("cell_types", args.cell_types),
                    ("family", args.family),
                ]
            ):
                rows.append(row)
    rows.sort(key=lambda r: (r["group"], r["family"], r["cell_types"], r["feature"], r["reduction"]))
    if not rows:
        raise SystemExit(f"no score rows of {args.pipeline} match the filters")
    slices = sorted({s["j_bo"] for r in rows for s in json.loads(r["breakdown"])["slices"]})
    print("| group | family | cell types | feature | reduction | k | scored | one-to-one | many-to-one | ARI | NMI | "
          + " | ".join(f"J_BO {s}" for s in slices) + " |")
    print("|" + "---|" * (11 + len(slices)))
    for r in rows:
        per_slice = {s["j_bo"]: s["accuracy"] for s in json.loads(r["breakdown"])["slices"]}
        cells = [r["group"] or "all", r["family"], r["cell_types"], r["feature"], r["reduction"], str(r["k"]), str(r["n_scored"]),
                 *(decimals(r[m]) for m in ["accuracy", "accuracy_many_to_one", "ari", "nmi"])]
        cells += [f"{per_slice[s]:.2f}" if s in per_slice else "–" for s in slices]
        print("| " + " | ".join(cells) + " |")
    if args.phases:
        for r in rows:
            print(f"\n{r['group']} {r['family']} {r['cell_types']} {r['feature']} {r['reduction']}:")
            for phase in json.loads(r["breakdown"])["phases"]:
                went = ", ".join(f"cluster {c}: {n}" for c, n in phase["clusters"])
                print(f"- {phase['phase']}: n {phase['n']}, recall {phase['recall']:.2f} ({went})")


def decimals(value):
    """A score to two decimals; "–" for a null (a group with no labelled simulation)."""
    return "–" if value is None else f"{value:.2f}"


def pipeline_tasks(store, pipeline):
    """The pipeline's tasks, name to artifact key, from the state.json its last run wrote."""
    return json.load(open(os.path.join(store, "pipelines", pipeline, "state.json")))["tasks"]


def artifact(store, key):
    """The Parquet artifact stored under `key`."""
    return pl.read_parquet(os.path.join(store, "objects", key[:2], key + ".parquet"))


if __name__ == "__main__":
    main()
