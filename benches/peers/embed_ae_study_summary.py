"""Summarises the tables printed by `cargo bench --bench embed_ae_study` (one or more saved outputs):
one row per configuration, with the mean over seeds.  python3 benches/peers/embed_ae_study_summary.py OUT..."""
import sys, collections, statistics as st
rows = collections.OrderedDict()
for path in sys.argv[1:]:
    for line in open(path):
        if not line.startswith("| h"): continue
        c = [x.strip() for x in line.strip().strip("|").split("|")]
        block = c[0].split()[0]
        if c[1].startswith("PCA"):
            key = (block, "PCA-20", "", "", "", "")
            if key not in rows: rows[key] = [(float(c[9]), float(c[10]), float("nan"), float(c[12]), "–")]
            continue
        key = (block, c[1], c[2], c[3], c[4], c[5] + (" val " + c[6] if c[6] != "none" else ""))
        rows.setdefault(key, []).append((float(c[9]), float(c[10]), float(c[11]), float(c[12]), c[8]))
print("| block | config | hidden | epochs | batch | lr (+ early stopping) | seeds | Ward acc mean (per seed) | ARI mean | final train MSE mean | wall s mean | epochs run |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for k, v in rows.items():
    acc = [x[0] for x in v]; ari = [x[1] for x in v]; mse = [x[2] for x in v]; wall = [x[3] for x in v]
    per = ", ".join(f"{a:.3f}" for a in acc)
    mse_s = "–" if k[1] == "PCA-20" else f"{st.mean(mse):.2e}"
    print(f"| {k[0]} | {k[1]} | {k[2]} | {k[3]} | {k[4]} | {k[5]} | {len(v)} | {st.mean(acc):.3f} ({per}) | {st.mean(ari):.3f} | {mse_s} | {st.mean(wall):.1f} | {', '.join(x[4] for x in v)} |")
