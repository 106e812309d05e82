"""Writes `section.h5ad` with the real `anndata` package into the folder given: 120 cells of
two samples (obs `library_id`) in three types (obs `cell_type`, a pandas categorical), their
coordinates in obsm['spatial'] (with a third column, as some platforms add), and `cells.csv`,
the same cells written from the arrays here, as the converter test's reference
(tests/spatial_input.rs)."""
import pathlib
import sys

import anndata
import numpy as np
import pandas as pd

out = pathlib.Path(sys.argv[1])
rng = np.random.default_rng(7)
n = 120
types = np.array(["B cell", "T cell", "tumour"])[rng.integers(0, 3, size=n)]
samples = np.where(np.arange(n) < 70, "sample A", "sample B")
xy = rng.uniform(0, 12, size=(n, 2))
obs = pd.DataFrame({"cell_type": pd.Categorical(types), "library_id": pd.Categorical(samples)}, index=[f"cell{i}" for i in range(n)])
adata = anndata.AnnData(X=np.zeros((n, 3), dtype=np.float32), obs=obs)
adata.obsm["spatial"] = np.column_stack([xy, np.zeros(n)])
adata.write_h5ad(out / "section.h5ad")
pd.DataFrame({"sim": samples, "x": xy[:, 0], "y": xy[:, 1], "cell_type": types}).to_csv(out / "cells.csv", index=False, float_format="%.17g")
