#!/usr/bin/env python3
"""Blue's share of the blue and orange cells in each run's final frame, per J_BO slice.

    .venv/bin/python benches/peers/phases_composition.py STORE PIPELINE

For the pipeline (read from the state.json its last `celltopo run` wrote), prints one Markdown
table per J_BO slice: rows J_BB, columns J_OO, each cell the final frame's blue share (from the
`n_blue` and `n_orange` columns of its `phases` artifact) and, in brackets, its number of blue
and orange cells. With proliferation the share can move from the starting one, which is what
the annotator's xiv / xv rule reads (docs/results.md, "xiv and xv"). With several replicates,
each cell is the mean share and the mean population. Opens the store read-only.
"""
import argparse

import polars as pl

# The store readers of the script beside this one (run from this folder, it is on sys.path).
from score_rows import artifact, pipeline_tasks


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("pipeline")
    args = parser.parse_args()
    tasks = pipeline_tasks(args.store, args.pipeline)
    catalog = artifact(args.store, tasks["catalog"]).select("sim", "j_bb", "j_oo", "j_bo")
    counts = pl.concat(
        [artifact(args.store, key).select("sim", "n_blue", "n_orange") for name, key in tasks.items() if name.startswith("phases[")]
    )
    runs = catalog.join(counts, on="sim").with_columns(cells=pl.col("n_blue") + pl.col("n_orange"))
    points = runs.group_by("j_bo", "j_bb", "j_oo").agg(
        share=(pl.col("n_blue") / pl.col("cells")).mean(), cells=pl.col("cells").mean()
    )
    for j_bo in sorted(points["j_bo"].unique()):
        slice_ = points.filter(pl.col("j_bo") == j_bo).with_columns(
            cell=pl.format("{} ({})", pl.col("share").round(2), pl.col("cells").round(0).cast(pl.Int64))
        )
        table = slice_.pivot(on="j_oo", index="j_bb", values="cell", sort_columns=True).sort("j_bb")
        print(f"\nJ_BO = {j_bo:.2f}: blue share (cells), rows J_BB, columns J_OO\n")
        print("| J_BB \\ J_OO | " + " | ".join(table.columns[1:]) + " |")
        print("|---|" + "---|" * (len(table.columns) - 1))
        for row in table.iter_rows():
            print(f"| {row[0]:.2f} | " + " | ".join(str(v) for v in row[1:]) + " |")


if __name__ == "__main__":
    main()
