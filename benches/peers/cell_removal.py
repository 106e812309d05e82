#!/usr/bin/env python3
"""Does a classification lose because cells are missing? Re-scores a pipeline's final frames with cells taken out.

    .venv/bin/python benches/peers/cell_removal.py STORE PIPELINE [--remove none|random|patches]
        [--count 20] [--patches 4] [--seeds 5] [--split 0.1] [--n-cells N] [--bin target/release]

The three-type study's blue+orange images classify worse than its two-type baseline's, also
where the annotator finds the same patterns (docs/results.md, "Three cell types, N = 100: the
whole half"). Two causes are possible: the pair has 80 cells where the baseline has 100, and
green's clusters leave gaps in the pair's point cloud. This script takes a pipeline's final
frames from a celltopo store (read-only), keeps the first two types only (for a three-type
sweep: the blue+orange pair), takes cells out, and runs them through the stage binaries the
pipeline uses (`diagrams --frame final`, `images`, `embed --method none` over the blocks all,
blue, orange × H0, H1, `cluster` on the scored runs, `score`), at the defaults the pipeline's
tasks record. `--remove`:

- `none`: nothing taken out. It must reproduce the pipeline's own score (a check of this path);
- `random`: `--count` cells drawn uniformly, each type in proportion to its share (fewer cells,
  no gaps);
- `patches`: `--count` cells in `--patches` contiguous patches (each the cells nearest a randomly
  drawn cell), as clusters of a third type would leave gaps.

With more than two types, prints first how the other types' cells lie per J_BO slice (their
components, the largest, and how many touch both of the pair's types). Then one row per seed
and feature (h0+h1, h0, h1): one-to-one and many-to-one accuracy, ARI, one-to-one accuracy per
J_BO slice and pooled below and above `--split`; then each feature's mean over the seeds.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import polars as pl
from scipy.sparse.csgraph import connected_components
from scipy.spatial.distance import pdist, squareform

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score_rows import artifact, pipeline_tasks  # noqa: E402

TYPES = ["blue", "orange"]
FEATURES = {"h0+h1": ["h0", "h1"], "h0": ["h0"], "h1": ["h1"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("pipeline")
    parser.add_argument("--remove", choices=["none", "random", "patches"], default="none")
    parser.add_argument("--count", type=int, default=20, help="cells taken out of each frame")
    parser.add_argument("--patches", type=int, default=4, help="patches the cells come from (--remove patches)")
    parser.add_argument("--seeds", type=int, default=5, help="draws of the cells taken out (seeds 0, 1, …), then their mean")
    parser.add_argument("--split", type=float, default=0.1,
                        help="J_BO where the pooled columns divide (0.1: the three-type preset's green adheres to both types at 0.05)")
    parser.add_argument("--n-cells", type=int,
                        help="keep the runs of this population only, as `analysis.group_by: n_cells` analyses each (three-types.yaml)")
    parser.add_argument("--bin", default="target/release", help="folder of the stage binaries")
    args = parser.parse_args()

    tasks = pipeline_tasks(args.store, args.pipeline)
    # In the catalog's order, which is the order the pipeline clusters in (Ward breaks ties by it).
    catalog = artifact(args.store, tasks["catalog"])
    if args.n_cells is not None:
        catalog = catalog.filter(pl.col("n_cells") == args.n_cells)
        if catalog.is_empty():
            raise SystemExit(f"{args.pipeline} has no simulation with n_cells = {args.n_cells}")
    every_type = []
    for path in catalog["positions_path"]:
        positions = pl.read_parquet(os.path.join(args.store, path))
        every_type.append(positions.filter(pl.col("frame") == positions["frame"].max()))
    if any((final["cell_type"] >= len(TYPES)).any() for final in every_type):
        describe_others(every_type, catalog["j_bo"])
    finals = [final.filter(pl.col("cell_type") < len(TYPES)) for final in every_type]
    slices = sorted(float(j) for j in catalog["j_bo"].unique())
    print(f"{args.pipeline}" + ("" if args.n_cells is None else f", --n-cells {args.n_cells}") + f", --remove {args.remove}" + ("" if args.remove == "none" else f" --count {args.count}")
          + (f" --patches {args.patches}" if args.remove == "patches" else ""))
    print("| seed | feature | k | scored | one-to-one | many-to-one | ARI | " + " | ".join(f"J_BO {s}" for s in slices)
          + f" | J_BO < {args.split} | J_BO > {args.split} |")
    print("|" + "---|" * (9 + len(slices)))
    seeds = [0] if args.remove == "none" else range(args.seeds)
    rows = {feature: [] for feature in FEATURES}
    for seed in seeds:
        rng = np.random.default_rng(seed)
        frames = [take_out(final, args, rng) for final in finals]
        for feature, row in scores(frames, catalog, tasks, args).items():
            rows[feature].append(row)
            print(f"| {seed} | {feature} | " + " | ".join(cells(row, slices, args.split)) + " |")
    if len(seeds) > 1:
        for feature, all_seeds in rows.items():
            mean = {key: np.mean([row[key] for row in all_seeds]) for key in all_seeds[0] if key != "slices"}
            mean["slices"] = [{**s, "accuracy": np.mean([row["slices"][i]["accuracy"] for row in all_seeds])} for i, s in enumerate(all_seeds[0]["slices"])]
            low, high = min(r["accuracy"] for r in all_seeds), max(r["accuracy"] for r in all_seeds)
            print(f"| mean of {len(seeds)} (one-to-one {low:.2f}–{high:.2f}) | {feature} | " + " | ".join(cells(mean, slices, args.split)) + " |")


def scores(frames, catalog, tasks, args):
    """Each feature's score row (k, n_scored, accuracy, accuracy_many_to_one, ari, slices) for these frames."""
    out = {}
    with tempfile.TemporaryDirectory() as work:
        def run(*command):
            subprocess.run([os.path.join(args.bin, command[0]), *command[1:]], check=True, capture_output=True)
        pl.concat(frames).select("sim", "frame", "step", "x", "y", "cell_type").write_parquet(f"{work}/positions.parquet")
        run("diagrams", "--input", f"{work}/positions.parquet", "--frame", "final", "--out", f"{work}/diagrams.parquet")
        run("images", "--input", f"{work}/diagrams.parquet", "--out", f"{work}/images.parquet")
        blocks(pl.read_parquet(f"{work}/images.parquet"), catalog["sim"]).write_parquet(f"{work}/features.parquet")
        labels = artifact(args.store, tasks["labels"])
        labels.filter(pl.col("sim").is_in(catalog["sim"].implode())).write_parquet(f"{work}/labels.parquet")
        catalog.select("sim", "j_bo").write_parquet(f"{work}/catalog.parquet")
        for feature, dims in FEATURES.items():
            columns = ",".join(f"{subset}_{dim}" for subset in ["all", *TYPES] for dim in dims)
            run("embed", "--input", f"{work}/features.parquet", "--columns", columns, "--method", "none", "--out", f"{work}/embedding.parquet")
            run("cluster", "--input", f"{work}/embedding.parquet", "--labels", f"{work}/labels.parquet", "--on", "scored",
                "--out", f"{work}/clusters.parquet")
            run("score", "--clusters", f"{work}/clusters.parquet", "--labels", f"{work}/labels.parquet",
                "--catalog", f"{work}/catalog.parquet", "--out", f"{work}/score.parquet")
            row = pl.read_parquet(f"{work}/score.parquet").row(0, named=True)
            out[feature] = {key: row[key] for key in ["k", "n_scored", "accuracy", "accuracy_many_to_one", "ari"]}
            out[feature]["slices"] = json.loads(row["breakdown"])["slices"]
    return out


def cells(row, slices, split):
    """A score row's table cells; the pooled columns weigh each slice by its scored runs."""
    per_slice = {float(s["j_bo"]): s for s in row["slices"]}
    pooled = []
    for side in [lambda j: j < split, lambda j: j > split]:
        chosen = [per_slice[j] for j in slices if side(j) and j in per_slice]
        scored = sum(s["n_scored"] for s in chosen)
        pooled.append(f"{sum(s['accuracy'] * s['n_scored'] for s in chosen) / scored:.2f}" if scored else "–")
    return [f"{row['k']:.0f}", f"{row['n_scored']:.0f}", *(f"{row[m]:.2f}" for m in ["accuracy", "accuracy_many_to_one", "ari"]),
            *(f"{per_slice[j]['accuracy']:.2f}" if j in per_slice else "–" for j in slices), *pooled]


def describe_others(finals, j_bo, link=1.5):
    """How the cells of the types left out lie, per J_BO slice: the holes they leave in the
    pair's cloud, which `--count` and `--patches` imitate, and whether they sit at the pair's
    interfaces. Cells closer than `link` (the model's interaction range r_max) touch;
    components are those of the touching graph."""
    rows = {}
    for final, j in zip(finals, j_bo):
        types = final["cell_type"].to_numpy()
        touching = squareform(pdist(final.select("x", "y").to_numpy())) < link
        np.fill_diagonal(touching, False)
        others, pair = types >= len(TYPES), types < len(TYPES)
        _, labels = connected_components(touching[np.ix_(others, others)], directed=False)
        sizes = np.bincount(labels)
        touches = [touching[:, types == t].any(axis=1) for t in range(len(TYPES))]
        at_interface = np.where(types == 0, touches[1], touches[0])
        rows.setdefault(float(j), []).append([others.sum(), len(sizes), (sizes >= 2).sum(), sizes.max(),
                                              (touches[0] & touches[1])[others].mean(), at_interface[pair].mean()])
    print("| J_BO | other cells | components | of 2 cells or more | largest | other cells touching both types | pair cells touching the other type |")
    print("|---|---|---|---|---|---|---|")
    for j, values in sorted(rows.items()):
        mean = np.mean(values, axis=0)
        print(f"| {j} | {mean[0]:.1f} | {mean[1]:.1f} | {mean[2]:.1f} | {mean[3]:.1f} | {mean[4]:.2f} | {mean[5]:.2f} |")
    print()


def take_out(frame, args, rng):
    """The frame less `args.count` cells, chosen as `args.remove` says."""
    if args.remove == "none":
        return frame
    n = frame.height
    if args.remove == "random":
        types = frame["cell_type"].to_numpy()
        # Each type loses its share of the count (largest remainders), so the ratio stays.
        shares = np.array([(types == i).sum() for i in range(len(TYPES))]) * args.count / n
        counts = np.floor(shares).astype(int)
        counts[np.argsort(counts - shares)[: args.count - counts.sum()]] += 1
        gone = np.concatenate([rng.choice(np.flatnonzero(types == i), c, replace=False) for i, c in enumerate(counts)])
    else:
        xy = frame.select("x", "y").to_numpy()
        gone = set()
        sizes = np.diff(np.linspace(0, args.count, args.patches + 1).round().astype(int))
        for size in sizes:
            left = np.array(sorted(set(range(n)) - gone))
            centre = xy[rng.choice(left)]
            nearest = left[np.argsort(np.linalg.norm(xy[left] - centre, axis=1), kind="stable")[:size]]
            gone.update(nearest.tolist())
        gone = np.array(sorted(gone))
    keep = np.ones(n, dtype=bool)
    keep[gone] = False
    return frame.filter(pl.Series(keep))


def blocks(images, order):
    """One row per simulation, a column per (subset, dimension): the embed stage's blocks."""
    columns = [images.filter(pl.col("subset") == subset).select("sim", pl.col("h0").alias(f"{subset}_h0"), pl.col("h1").alias(f"{subset}_h1"))
               for subset in ["all", *TYPES]]
    wide = columns[0]
    for other in columns[1:]:
        wide = wide.join(other, on="sim", how="inner")
    return pl.DataFrame({"sim": order}).join(wide, on="sim", how="left", maintain_order="left")


if __name__ == "__main__":
    main()
