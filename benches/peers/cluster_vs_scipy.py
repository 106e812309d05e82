"""Peer timings for benches/cluster_score.rs, in the same run.

    /work/scratch/cluster/.venv/bin/python benches/peers/cluster_vs_scipy.py

1. Generates the benchmark data (seeded numpy: 12 Gaussian blobs, n = 1,536, in 60 and
   600 dimensions), writes it to target/bench_data/ (raw little-endian f64 + labels)
   together with scipy's Ward linkage and sklearn's StratifiedKFold folds.
2. Times scipy `linkage(method="ward")` + `fcluster(maxclust=12)` and sklearn
   `SVC(C=1, gamma="scale")` 5-fold CV on those folds (best of 3, single thread, as
   scipy and libsvm are).
3. Runs `cargo bench --bench cluster_score` with RAYON_NUM_THREADS=1 and with the
   default thread count; the Rust bench reads the same data, checks its linkage
   against scipy's bit for bit and its CV predictions against sklearn's, and prints
   its table.
"""
import json
import os
import pathlib
import platform
import subprocess
import time

import numpy as np
import scipy
import sklearn
from scipy.cluster.hierarchy import fcluster, linkage
from sklearn.model_selection import StratifiedKFold
from sklearn.svm import SVC

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "target" / "bench_data"
DATA.mkdir(parents=True, exist_ok=True)
N, CLASSES, REPEATS = 1536, 12, 3


def best_of(function):
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


rng = np.random.default_rng(2024)
labels = np.repeat(np.arange(CLASSES), N // CLASSES)
rows = []
manifest = {"versions": {"scipy": scipy.__version__, "sklearn": sklearn.__version__, "numpy": np.__version__},
            "datasets": []}
for dim in (60, 600):
    centres = rng.normal(scale=1.0, size=(CLASSES, dim))
    x = centres[labels] + rng.normal(scale=2.0, size=(N, dim))
    name = f"blobs_{N}x{dim}"
    x.astype("<f8").tofile(DATA / f"{name}.f64")
    seconds, z = best_of(lambda: linkage(x, method="ward"))
    seconds_cut, _ = best_of(lambda: fcluster(z, CLASSES, criterion="maxclust"))
    z.astype("<f8").tofile(DATA / f"{name}.linkage.f64")
    rows.append((f"scipy ward linkage n={N} d={dim}", seconds))
    rows.append((f"scipy fcluster maxclust k={CLASSES} n={N}", seconds_cut))

    folds = [test.tolist() for _, test in StratifiedKFold(5, shuffle=True, random_state=0).split(x, labels)]

    def cross_validate():
        predictions = []
        for test in folds:
            train = np.setdiff1d(np.arange(N), test)
            model = SVC(C=1.0, kernel="rbf", gamma="scale", tol=1e-3).fit(x[train], labels[train])
            predictions.append(model.predict(x[test]).tolist())
        return predictions

    seconds, predictions = best_of(cross_validate)
    rows.append((f"sklearn SVC 5-fold C=1 n={N} d={dim}", seconds))
    accuracy = np.mean([np.mean(np.array(p) == labels[t]) for p, t in zip(predictions, folds)])
    manifest["datasets"].append({"name": name, "n": N, "dim": dim, "labels": labels.tolist(), "folds": folds,
                                 "sklearn_predictions": predictions, "sklearn_accuracy": accuracy})
(DATA / "manifest.json").write_text(json.dumps(manifest))

print(f"peer timings ({platform.processor() or platform.machine()}, {os.cpu_count()} logical CPUs, best of {REPEATS})")
print(f"{'what':<45} {'seconds':>10}")
for what, seconds in rows:
    print(f"{what:<45} {seconds:>10.4f}")
print()
for threads in ("1", None):
    env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / "target"), CELLTOPO_BENCH_DATA=str(DATA))
    if threads:
        env["RAYON_NUM_THREADS"] = threads
    else:
        env.pop("RAYON_NUM_THREADS", None)
    subprocess.run(["cargo", "bench", "--quiet", "--bench", "cluster_score"], cwd=ROOT, env=env, check=True)
