"""Reruns a finished pipeline's SVM checks with scikit-learn, on the same embeddings and labels.

    python3 -m venv /tmp/sk && /tmp/sk/bin/pip install scikit-learn==1.9.1 polars==2.2.0 pyarrow==26.0.1
    /tmp/sk/bin/python benches/peers/svm_vs_sklearn.py --store DIR --pipeline NAME [--max-features 10000]

For every `svm[...]` task of the pipeline's last run (its `state.json`) it reads the task's
embedding and labels artifacts, as a user would in Polars, and runs sklearn's
`SVC(kernel="rbf", gamma="scale")` for each C in a stratified 5-fold cross-validation with its
own shuffle (`random_state=0`). Our folds come from our own seeded shuffle, so the two are two
draws of the same estimate, not the same computation (tests/score_svm.rs checks the SVM itself
against sklearn fold by fold). The table prints our strict accuracy beside sklearn's.

Embeddings wider than --max-features are skipped (sklearn's SVC on 187 × 60,000 raw H1 images
ran for over 7 minutes here before it was stopped); the table says which.
"""
import argparse
import json
import pathlib

import numpy as np
import polars as pl
from sklearn.model_selection import StratifiedKFold, cross_val_score
from sklearn.svm import SVC


def artifact(store: pathlib.Path, key: str) -> pl.DataFrame:
    return pl.read_parquet(store / "objects" / key[:2] / f"{key}.parquet")


def inputs(store: pathlib.Path, key: str) -> tuple[dict, dict]:
    """The task's input keys by role, and its parameters."""
    record = json.loads((store / "objects" / key[:2] / f"{key}.json").read_text())
    return {i["role"]: i["key"] for i in record["preimage"]["inputs"]}, record["preimage"]["params"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--store", type=pathlib.Path, required=True)
    parser.add_argument("--pipeline", required=True, help="the pipeline's name (its folder under pipelines/)")
    parser.add_argument("--max-features", type=int, default=10_000)
    args = parser.parse_args()
    tasks = json.loads((args.store / "pipelines" / args.pipeline / "state.json").read_text())["tasks"]
    print("| combination | n | ours C=0.5 / 1 / 2 | sklearn C=0.5 / 1 / 2 | largest |Δ| |")
    print("|---|---:|---|---|---:|")
    for task, key in sorted(tasks.items()):
        if not task.startswith("svm["):
            continue
        roles, params = inputs(args.store, key)
        ours = artifact(args.store, key).sort("c")
        labels = artifact(args.store, roles["labels"]).filter(pl.col("phase").is_not_null())
        table = artifact(args.store, roles["embedding"]).join(labels, on="sim")
        x = np.stack(table["embedding"].to_numpy()).astype(np.float64)
        y = table["phase"].to_numpy()
        combination = task[len("svm["):-1]
        ours_text = " / ".join(f"{v:.2f}" for v in ours["strict_accuracy"])
        if x.shape[1] > args.max_features:
            print(f"| {combination} | {len(y)} | {ours_text} | skipped ({x.shape[1]} features) | |")
            continue
        folds = StratifiedKFold(params["folds"], shuffle=True, random_state=0)
        theirs = [cross_val_score(SVC(C=c, kernel="rbf", gamma="scale"), x, y, cv=folds).mean() for c in ours["c"]]
        delta = max(abs(a - b) for a, b in zip(ours["strict_accuracy"], theirs))
        print(f"| {combination} | {len(y)} | {ours_text} | {' / '.join(f'{v:.2f}' for v in theirs)} | {delta:.2f} |")


if __name__ == "__main__":
    import warnings

    # sklearn warns once per fold when a phase has fewer members than folds; the table is the point.
    warnings.filterwarnings("ignore", message="The least populated class")
    main()
