#!/usr/bin/env python3
"""The annotator's phase of every run of a side study, one row per adhesion point, one column
per value of the study's axis: the table of docs/results.md for the authors' proliferation-rate
and population-ratio studies (pipelines/proliferation-rate.yaml, population-ratio.yaml).

Usage: .venv/bin/python benches/peers/side_study_table.py STORE PIPELINE_NAME
  STORE          a store that ran the pipeline (`celltopo run pipelines/X.yaml --store STORE`)
  PIPELINE_NAME  its `name:` (proliferation-rate or population-ratio)

The axis is found from the catalog: `cycle_steps` when the runs proliferate ("off" for the run
without), else the orange fraction. Each cell is the phase, then for proliferating runs the final
number of cells, for the ratio study the fractions of blue and orange cells in clusters
(`blue_clustered`, `orange_clustered`: the paper's claim is that a larger share acts like a
stronger homotypic adhesion, so a type's clustered fraction should rise with its share).
Below the table: per adhesion point, whether every value of the axis gives the same phase.
"""
import pathlib
import sys

import polars as pl


def main(store: pathlib.Path, name: str) -> int:
    catalog_path = store / "pipelines" / name / "catalog.parquet"
    if not catalog_path.is_file():
        print(f"{catalog_path}: no catalog; run the pipeline into this store first", file=sys.stderr)
        return 1
    catalog = pl.read_parquet(catalog_path)
    rows = []
    for sim, phases_path in zip(catalog["sim"], catalog["phases_path"]):
        path = store / phases_path
        if path.is_file():
            rows.append(pl.read_parquet(path, columns=["sim", "phase", "n_blue", "n_orange", "blue_clustered", "orange_clustered"]))
    if not rows:
        print(f"{store}: none of {name}'s phase artifacts is in the store yet", file=sys.stderr)
        return 1
    table = catalog.join(pl.concat(rows), on="sim", how="inner")
    proliferating = table["proliferation"].any()
    if proliferating:
        table = table.with_columns(pl.col("cycle_steps").cast(pl.Utf8).fill_null("off").alias("axis"))
        order = ["off"] + [str(v) for v in sorted(table["cycle_steps"].drop_nulls().unique())]
        heading = "cycle (steps)"
        cell = lambda r: f"{r['phase']} ({int(r['n_blue'] + r['n_orange'])})"
    else:
        table = table.with_columns(pl.col("fractions").arr.get(1).round(2).cast(pl.Utf8).alias("axis"))
        order = sorted(table["axis"].unique(), key=float)
        heading = "orange share"
        cell = lambda r: f"{r['phase']}, b {r['blue_clustered']:.2f} / o {r['orange_clustered']:.2f}"
    print(f"{len(table)} of {len(catalog)} runs of {name} annotated\n")
    print(f"| J_BB, J_BO, J_OO \\ {heading} | " + " | ".join(order) + " |")
    print("|---|" + "---|" * len(order))
    same = 0
    points = table.group_by(["j_bb", "j_bo", "j_oo"], maintain_order=True).agg(pl.all()).sort(["j_bb", "j_bo", "j_oo"])
    for point in points.iter_rows(named=True):
        by_axis = {}
        for i, value in enumerate(point["axis"]):
            by_axis[value] = {k: point[k][i] for k in ["phase", "n_blue", "n_orange", "blue_clustered", "orange_clustered"]}
        cells = [cell(by_axis[v]) if v in by_axis else "–" for v in order]
        print(f"| {point['j_bb']:.2f}, {point['j_bo']:.2f}, {point['j_oo']:.2f} | " + " | ".join(cells) + " |")
        named = {by_axis[v]["phase"] for v in by_axis if not (proliferating and v == "off")}
        same += len(named) == 1
    compared = "cycle lengths" if proliferating else "ratios"
    print(f"\n{same} of {len(points)} adhesion points have one phase at every {compared[:-1]} ({compared} compared: {len(order) - int(proliferating)})")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(pathlib.Path(sys.argv[1]), sys.argv[2]))
