"""Times the reference tools on the inputs that `cargo bench --bench embed_methods` just wrote.

    cargo bench --bench embed_methods && .venv/bin/python bench/embed_reference.py [600 60000]

sklearn PCA (default solver, as a user would call it), umap-learn (classic pipeline,
compatibility_layout=True) and phate (defaults), all to 20 dimensions on 1,536 rows. The first
call of umap-learn/phate includes numba's JIT compilation, so each is run once untimed on a small
input first.
"""

import os
import sys
import tempfile
import time
import warnings

import numpy as np

warnings.filterwarnings("ignore")
import phate  # noqa: E402
import sklearn  # noqa: E402
import umap  # noqa: E402
from sklearn.decomposition import PCA  # noqa: E402

ROWS = 1536


def run(name, fn, x):
    start = time.perf_counter()
    fn(x)
    print(f"| {name} | {x.shape[0]} × {x.shape[1]} | 20 | {time.perf_counter() - start:.2f} |", flush=True)


def main():
    sizes = [int(s) for s in sys.argv[1:]] or [600, 60000]
    print(f"scikit-learn {sklearn.__version__}, umap-learn {umap.__version__}, phate {phate.__version__}")
    warm = np.random.default_rng(0).normal(size=(200, 10)).astype(np.float32)
    umap.UMAP(n_components=2, compatibility_layout=True, random_state=0).fit_transform(warm)
    phate.PHATE(n_components=2, verbose=0, random_state=0).fit_transform(warm)
    print("| tool | rows × cols | dims | wall s |")
    print("|---|---|---|---|")
    for cols in sizes:
        path = os.path.join(tempfile.gettempdir(), f"celltopo_embed_bench_{cols}.f32")
        x = np.fromfile(path, dtype="<f4").reshape(ROWS, cols)
        run("sklearn PCA", lambda d: PCA(n_components=20).fit_transform(d), x)
        run("umap-learn", lambda d: umap.UMAP(n_components=20, compatibility_layout=True, random_state=0).fit_transform(d), x)
        run("phate", lambda d: phate.PHATE(n_components=20, verbose=0, random_state=0).fit_transform(d), x)


if __name__ == "__main__":
    main()
