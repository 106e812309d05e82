"""Times the reference tools on the inputs that `cargo bench --bench embed_methods` just wrote.

    cargo bench --bench embed_methods && .venv/bin/python benches/peers/embed_reference.py [600 60000]
    EMBED_BENCH_METHODS=pca ...   # a subset of pca,umap,phate (as for the Rust half)

sklearn PCA (default solver, as a user would call it: "auto", which is randomized at both sizes,
and "full" for reference at 600 features), umap-learn (classic pipeline,
compatibility_layout=True) and phate (defaults), all to 20 dimensions on 1,536 rows. The first
call of umap-learn/phate includes numba's JIT compilation, so each is run once untimed on a small
input first. Peak MB is the peak of Python-tracked allocations during the call (tracemalloc;
numpy reports its buffers to it), the input excluded.
"""

import os
import sys
import tempfile
import time
import tracemalloc
import warnings

import numpy as np

warnings.filterwarnings("ignore")
import phate  # noqa: E402
import sklearn  # noqa: E402
import umap  # noqa: E402
from sklearn.decomposition import PCA  # noqa: E402

ROWS = 1536


def run(name, fn, x):
    tracemalloc.start()
    start = time.perf_counter()
    fn(x)
    wall = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    print(f"| {name} | {x.shape[0]} × {x.shape[1]} | 20 | {wall:.2f} | {peak:.0f} |", flush=True)


def main():
    sizes = [int(s) for s in sys.argv[1:]] or [600, 60000]
    print(f"scikit-learn {sklearn.__version__}, umap-learn {umap.__version__}, phate {phate.__version__}")
    wanted = os.environ.get("EMBED_BENCH_METHODS", "pca,umap,phate").split(",")
    warm = np.random.default_rng(0).normal(size=(200, 10)).astype(np.float32)
    if "umap" in wanted:
        umap.UMAP(n_components=2, compatibility_layout=True, random_state=0).fit_transform(warm)
    if "phate" in wanted:
        phate.PHATE(n_components=2, verbose=0, random_state=0).fit_transform(warm)
    print("| tool | rows × cols | dims | wall s | peak MB |")
    print("|---|---|---|---|---|")
    for cols in sizes:
        path = os.path.join(tempfile.gettempdir(), f"celltopo_embed_bench_{cols}.f32")
        x = np.fromfile(path, dtype="<f4").reshape(ROWS, cols)
        if "pca" in wanted:
            run("sklearn PCA (auto = randomized)", lambda d: PCA(n_components=20, random_state=0).fit_transform(d), x)
            # The full LAPACK SVD of 1,536 × 60,000 takes minutes (147 s on one shared core).
            if cols <= 1000:
                run("sklearn PCA (full)", lambda d: PCA(n_components=20, svd_solver="full").fit_transform(d), x)
        if "umap" in wanted:
            run("umap-learn", lambda d: umap.UMAP(n_components=20, compatibility_layout=True, random_state=0).fit_transform(d), x)
        if "phate" in wanted:
            run("phate", lambda d: phate.PHATE(n_components=20, verbose=0, random_state=0).fit_transform(d), x)


if __name__ == "__main__":
    main()
