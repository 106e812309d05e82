#!/usr/bin/env python3
"""What the phase annotator names each claimed simulation of one pipeline, beside the claim.

    .venv/bin/python benches/peers/annotator_names.py STORE PIPELINE [PIPELINE ...]

For each pipeline (read from the state.json its last `celltopo run` wrote), joins the catalog's
J_BO, the labels' phase (the paper's claim) and each final frame's `phases` row, keeps the
claimed simulations, and prints two Markdown tables (per population too where the sweep has
several):
- per J_BO and claim, the names the annotator gave and how many runs got each, with the mean
  heterotypic fraction (blue-orange contacts over all contacts between blue and orange cells;
  other types left out) of those runs;
- per J_BO and claim, the runs, how many the annotator named as claimed, and the mean
  heterotypic fraction.
Used in docs/results.md ("Three cell types") to see how a third type changes the blue-orange
pattern. Opens the store read-only.
"""
import argparse

import polars as pl

# The store readers of the script beside this one (run from this folder, it is on sys.path).
from score_rows import artifact, pipeline_tasks


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("pipelines", nargs="+")
    args = parser.parse_args()
    for pipeline in args.pipelines:
        claimed = claimed_runs(args.store, pipeline)
        # A sweep of several populations (three-types.yaml) is read per population.
        by = ["n_cells", "j_bo", "claim"] if claimed["n_cells"].n_unique() > 1 else ["j_bo", "claim"]
        print(f"\n## {pipeline}\n")
        names = (
            claimed.group_by(*by, "phase")
            .agg(pl.len().alias("runs"), pl.col("heterotypic_fraction").mean().alias("heterotypic"))
            .sort([*by, "runs", "phase"], descending=[False] * len(by) + [True, False])
        )
        print(markdown(names))
        print()
        per_claim = (
            claimed.group_by(*by)
            .agg(
                pl.len().alias("runs"),
                (pl.col("phase") == pl.col("claim")).sum().alias("named as claimed"),
                pl.col("heterotypic_fraction").mean().alias("heterotypic"),
            )
            .sort(by)
        )
        print(markdown(per_claim))


def claimed_runs(store, pipeline):
    """One row per claimed simulation: its catalog row, claim, the annotator's phase and heterotypic fraction."""
    tasks = pipeline_tasks(store, pipeline)
    catalog = artifact(store, tasks["catalog"])
    labels = artifact(store, tasks["labels"]).rename({"phase": "claim"})
    phases = pl.concat(
        [artifact(store, key).select("sim", "phase", "heterotypic_fraction") for name, key in tasks.items() if name.startswith("phases[")]
    )
    return catalog.join(labels, on="sim").join(phases, on="sim").filter(pl.col("claim").is_not_null())


def markdown(frame):
    """A frame as a Markdown table, floats to three decimals."""
    cells = lambda row: [f"{v:.3f}" if isinstance(v, float) else str(v) for v in row]
    lines = ["| " + " | ".join(frame.columns) + " |", "|" + "---|" * len(frame.columns)]
    lines += ["| " + " | ".join(cells(row)) + " |" for row in frame.iter_rows()]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
