#!/usr/bin/env python3
"""AnnData (.h5ad) to the positions table that `diagrams`, `phases` and `orderparams` read.

Reads the cells' coordinates from `obsm[SPATIAL_KEY]` (default `spatial`, as Squidpy, Scanpy
and most spatial-omics readers store them) and their types from the `obs` column
`--type-column`, with the real `anndata` package, and writes a Parquet file with columns
`x`, `y`, `cell_type` (the type names as text), and `sim` (one diagram set per sample) when
`--sample-column` names an `obs` column such as `library_id`. Rows keep the file's cell order.

Example (in the project's venv: `.venv/bin/pip install anndata`):

    .venv/bin/python scripts/h5ad_to_parquet.py section.h5ad section.parquet --type-column cell_type
    target/release/diagrams --input section.parquet --cell-types auto --out section.diagrams.parquet

Errors name the file and the key or column, and nothing is written: the output appears only
when it is whole (written to a temporary file beside it, then renamed).
"""
import argparse
import os
import pathlib
import sys
import tempfile

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq


def fail(message: str) -> None:
    print(f"h5ad_to_parquet: {message}", file=sys.stderr)
    sys.exit(2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input", type=pathlib.Path, help="the .h5ad file")
    parser.add_argument("output", type=pathlib.Path, help="the Parquet file to write")
    parser.add_argument("--type-column", required=True, help="the obs column of cell-type annotations")
    parser.add_argument("--spatial-key", default="spatial", help="the obsm key of the coordinates (default: spatial)")
    parser.add_argument("--sample-column", help="an obs column that splits the cells into samples (written as `sim`)")
    args = parser.parse_args()
    try:
        import anndata
    except ImportError:
        fail("the `anndata` package is missing: .venv/bin/pip install anndata")
    if args.output.resolve() == args.input.resolve():
        fail(f"{args.output}: the output would overwrite the input")
    try:
        adata = anndata.read_h5ad(args.input, backed="r")
    except (OSError, ValueError, KeyError) as error:
        fail(f"{args.input}: not a readable .h5ad file ({error})")
    where = f"{args.input}"
    if args.spatial_key not in adata.obsm:
        fail(f"{where}: obsm has no key {args.spatial_key!r} (keys present: {', '.join(adata.obsm.keys()) or 'none'}); set --spatial-key")
    coordinates = np.asarray(adata.obsm[args.spatial_key], dtype=np.float64)
    if coordinates.ndim != 2 or coordinates.shape[1] < 2:
        fail(f"{where}: obsm[{args.spatial_key!r}] has shape {coordinates.shape}; expected (cells, 2) or more columns, of which x and y are the first two")
    bad = np.flatnonzero(~np.isfinite(coordinates[:, :2]).all(axis=1))
    if bad.size:
        fail(f"{where}: obsm[{args.spatial_key!r}], cell {adata.obs_names[bad[0]]!r} (row {bad[0]}): a coordinate is not a finite number ({bad.size} such cells)")
    columns = {"x": coordinates[:, 0], "y": coordinates[:, 1]}
    for option, name, output in [("--type-column", args.type_column, "cell_type"), ("--sample-column", args.sample_column, "sim")]:
        if name is None:
            continue
        if name not in adata.obs.columns:
            fail(f"{where}: obs has no column {name!r} (columns present: {', '.join(map(str, adata.obs.columns)) or 'none'}); set {option}")
        values = adata.obs[name]
        missing = np.flatnonzero(values.isna().to_numpy())
        if missing.size:
            fail(f"{where}: obs[{name!r}], cell {adata.obs_names[missing[0]]!r} (row {missing[0]}): no value ({missing.size} such cells)")
        columns[output] = pa.array(values.astype(str).to_numpy(), type=pa.string())
    table = pa.table(columns)
    directory = args.output.resolve().parent
    handle, temporary = tempfile.mkstemp(prefix=f".tmp-{args.output.name}-", suffix=".parquet", dir=directory)
    os.close(handle)
    try:
        pq.write_table(table, temporary)
        os.replace(temporary, args.output)
    except BaseException:
        os.unlink(temporary)
        raise
    print(f"wrote {args.output} ({table.num_rows} cells)", file=sys.stderr)


if __name__ == "__main__":
    main()
