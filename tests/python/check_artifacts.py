"""Reads every artifact of a celltopo store with Polars, as a user would, and checks dtypes.

Usage: check_artifacts.py STORE
Prints one line per artifact and exits non-zero on the first problem.
"""
import json
import pathlib
import sys

import polars as pl

# The schema each stage promises (column -> Polars dtype); vectors must be fixed-size arrays.
EXPECTED = {
    "simulate": {
        "sim": pl.String, "frame": pl.UInt32, "step": pl.UInt64, "cell": pl.UInt32,
        "cell_type": pl.UInt8, "x": pl.Float64, "y": pl.Float64,
    },
    "diagrams": {
        "sim": pl.String, "frame": pl.UInt32, "step": pl.UInt64, "subset": pl.String,
        "dim": pl.UInt8, "birth": pl.Float64, "death": pl.Float64,
    },
    "images": {
        "sim": pl.String, "subset": pl.String,
        "h0": pl.Array(pl.Float32, 200), "h1": pl.Array(pl.Float32, 20000),
    },
    "curves": {"sim": pl.String, "subset": pl.String, "h0": pl.Array(pl.Float32, 200), "h1": pl.Array(pl.Float32, 200)},
    "orderparams": {"sim": pl.String, "subset": pl.String, "rdf": pl.Array(pl.Float32, 200), "adf": pl.Array(pl.Float32, 100)},
    "labels": {"sim": pl.String, "phase": pl.String},
    "embed": {"sim": pl.String},
    "cluster": {"sim": pl.String, "cluster": pl.UInt32},
    "score": {"accuracy": pl.Float64, "ari": pl.Float64, "n_scored": pl.UInt64},
    "results": {"accuracy": pl.Float64, "paper_accuracy": pl.Float64, "paper_scope": pl.String, "svm_lenient_c0.5": pl.Float64},
    "svm": {"c": pl.Float64, "strict_accuracy": pl.Float64, "lenient_accuracy": pl.Float64},
    "report": {"path": pl.String, "bytes": pl.Binary},
    "steady": {"sim": pl.String, "steady_from": pl.UInt64, "steady": pl.Boolean},
    "phases": {
        "sim": pl.String, "phase": pl.String, "reason": pl.String, "n_blue": pl.Float64, "n_orange": pl.Float64,
        "segregation": pl.Float64, "radial_segregation": pl.Float64,
    },
    "catalog": {"sim": pl.String, "replicate": pl.UInt32, "seed": pl.UInt64, "label": pl.String},
}
MAX_COLUMNS = 64  # vectors are never spread over thousands of columns


def main(store: pathlib.Path) -> int:
    files = sorted(store.glob("objects/*/*.parquet"))
    files = [f for f in files if not f.name.startswith(".")]
    if not files:
        print(f"no artifacts under {store}", file=sys.stderr)
        return 1
    seen = {}
    for path in files:
        frame = pl.read_parquet(path)
        meta = pl.read_parquet_metadata(path)
        stage = meta.get("celltopo.stage")
        if stage is None:
            print(f"{path}: no celltopo.stage in the footer", file=sys.stderr)
            return 1
        json.loads(meta["celltopo.params"])
        if meta.get("celltopo.key") != path.stem:
            print(f"{path}: footer key {meta.get('celltopo.key')} is not the file's key", file=sys.stderr)
            return 1
        if frame.width > MAX_COLUMNS:
            print(f"{path}: {frame.width} columns", file=sys.stderr)
            return 1
        for column, dtype in frame.schema.items():
            if isinstance(dtype, pl.List):
                print(f"{path}: column {column} is a variable-length List, expected Array", file=sys.stderr)
                return 1
        if stage not in EXPECTED:
            print(f"{path}: stage {stage} has no expected schema here; add it to EXPECTED", file=sys.stderr)
            return 1
        for column, dtype in EXPECTED[stage].items():
            if frame.schema.get(column) != dtype:
                print(f"{path}: {stage}.{column} is {frame.schema.get(column)}, expected {dtype}", file=sys.stderr)
                return 1
        for column, dtype in frame.schema.items():
            if column in ("h0", "h1", "rdf", "adf", "embedding"):
                if not isinstance(dtype, pl.Array):
                    print(f"{path}: {column} is {dtype}, expected Array", file=sys.stderr)
                    return 1
        seen[stage] = seen.get(stage, 0) + 1
        print(f"{stage:12s} {frame.height:7d} rows {frame.width:3d} cols  {path.name[:16]}")
    print("stages read:", json.dumps(seen, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1])))
