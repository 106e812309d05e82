"""Writes the embedding of tests/fixtures/standalone/embedding.json as a user's Polars session
would, with Polars' default compression (zstd):

- embedding.parquet: `sim`, `embedding` as Array(Float64, 5);
- embedding_list.parquet: `name`, `vec` as List(Float32) (other column names, variable-length type);
- labels.parquet: `sim`, `phase` (String, nulls for the unlabelled);
- words.parquet: `sim`, `embedding` as String (a wrong schema).

Usage: write_foreign_embedding.py FIXTURE FOLDER
"""
import json
import pathlib
import sys

import polars as pl

fixture = json.loads(pathlib.Path(sys.argv[1]).read_text())
folder = pathlib.Path(sys.argv[2])
sims, embedding = fixture["sims"], fixture["embedding"]
pl.DataFrame({"sim": sims, "embedding": embedding}, schema={"sim": pl.String, "embedding": pl.Array(pl.Float64, 5)}).write_parquet(folder / "embedding.parquet")
pl.DataFrame({"name": sims, "vec": embedding}, schema={"name": pl.String, "vec": pl.List(pl.Float32)}).write_parquet(folder / "embedding_list.parquet")
pl.DataFrame({"sim": sims, "phase": fixture["phases"]}, schema={"sim": pl.String, "phase": pl.String}).write_parquet(folder / "labels.parquet")
pl.DataFrame({"sim": sims, "embedding": [str(v) for v in embedding]}).write_parquet(folder / "words.parquet")
