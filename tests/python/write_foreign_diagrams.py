"""Writes one persistence diagram as other tools would: Python Polars with its defaults (zstd),
pyarrow with each of its other codecs, and a CSV, all holding only `dim, birth, death`.

Usage: write_foreign_diagrams.py FOLDER
The diagram: H0 bars (0, 0.5), (0, 1.25), (0, inf); H1 bars (1.0, 1.4), (2.0, 3.5).
"""
import pathlib
import sys

import polars as pl
import pyarrow.parquet as pq

folder = pathlib.Path(sys.argv[1])
frame = pl.DataFrame(
    {
        "dim": pl.Series([0, 0, 0, 1, 1], dtype=pl.UInt8),
        "birth": [0.0, 0.0, 0.0, 1.0, 2.0],
        "death": [0.5, 1.25, float("inf"), 1.4, 3.5],
    }
)
frame.write_parquet(folder / "polars_default.parquet")
for codec in ["gzip", "lz4", "brotli", "snappy", "none"]:
    pq.write_table(frame.to_arrow(), folder / f"pyarrow_{codec}.parquet", compression=codec)
frame.write_csv(folder / "diagram.csv")
print(pq.ParquetFile(folder / "polars_default.parquet").metadata.row_group(0).column(0).compression)
