"""Benchmark and cross-check: celltopo's planar H0 against GUDHI's alpha complex and ripser.py.

Usage (from the crate root; the venv needs ripser and gudhi, `pip install gudhi`):
    cargo bench --no-run --bench topology_planar_h0
    .venv/bin/python benches/peers/planar_h0_vs_peers.py [--sizes 1000,10000,100000,1000000]

The cloud is the one issue 18 names: half the points in clumps of sigma = 0.7, half uniform, at
unit density (a square of side sqrt(N)), written to target/bench_clouds/planar_N.csv so every
tool reads the same points. Each tool runs in its own process (CPU seconds of the computation,
peak RSS of the process: VmHWM, so the Python rows include the interpreter and numpy):
  celltopo  `topology_planar_h0 --points FILE`: exact Rips H0, threshold infinity;
  GUDHI     AlphaComplex + persistence (H0 and H1 of the alpha filtration, the nearest tool a
            biologist has for whole sections; it is Cech-like, not Rips);
  ripser.py maxdim 0, threshold infinity (exact Rips H0), up to 10,000 points (its edge list
            is quadratic).
Cross-check, at every size: the Euclidean minimum spanning tree is a subgraph of the Gabriel
graph, so the alpha filtration's H0 deaths are (d / 2)^2 of the Rips H0 deaths d; the script
compares the sorted lists (relative 1e-9) and ripser.py's (f32 rounding, relative 1e-6).
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
CLOUDS = ROOT / "target" / "bench_clouds"

PEER = r"""
import json, resource, sys, time
import numpy as np
tool, path = sys.argv[1], sys.argv[2]
X = np.loadtxt(path, delimiter=",", ndmin=2)
start = time.process_time()
if tool == "gudhi":
    import gudhi
    tree = gudhi.AlphaComplex(points=X).create_simplex_tree()
    pairs = tree.persistence()
    deaths = sorted(d for dim, (b, d) in pairs if dim == 0 and d != float("inf"))
    h1 = sum(1 for dim, _ in pairs if dim == 1)
else:
    from ripser import ripser
    dgm = ripser(X, maxdim=0)["dgms"][0]
    deaths = sorted(float(d) for b, d in dgm if np.isfinite(d))
    h1 = None
cpu = time.process_time() - start
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
np.savetxt(path + "." + tool + "_deaths", np.array(deaths))
print(json.dumps({"cpu_s": cpu, "peak_rss_kb": rss, "h1": h1}))
"""


def cloud(n: int) -> Path:
    CLOUDS.mkdir(parents=True, exist_ok=True)
    path = CLOUDS / f"planar_{n}.csv"
    if not path.exists():
        rng = np.random.default_rng(n)
        side = np.sqrt(n)
        uniform = rng.uniform(0, side, size=(n - n // 2, 2))
        centres = rng.uniform(0, side, size=(max(n // 100, 1), 2))
        clumps = centres[rng.integers(0, len(centres), n // 2)] + rng.normal(0, 0.7, size=(n // 2, 2))
        np.savetxt(path, np.vstack([clumps, uniform]), delimiter=",", fmt="%.17g")
    return path


def bench_binary() -> Path:
    found = sorted((ROOT / "target" / "release" / "deps").glob("topology_planar_h0-*"), key=lambda p: p.stat().st_mtime)
    found = [p for p in found if p.suffix == "" and p.is_file()]
    if not found:
        sys.exit("build it first: cargo bench --no-run --bench topology_planar_h0")
    return found[-1]


def same(ours, theirs, rel):
    return len(ours) == len(theirs) and np.allclose(ours, theirs, rtol=rel, atol=0)


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="1000,10000,100000,1000000")
    args = parser.parse_args()
    binary = bench_binary()
    print("| N | celltopo planar H0 (CPU s / peak MB) | GUDHI alpha H0+H1 (CPU s / peak MB) | ripser.py H0 (CPU s / peak MB) | GUDHI / celltopo | H0 equal |")
    print("|---:|---|---|---|---:|---|")
    for n in [int(s) for s in args.sizes.split(",")]:
        path = cloud(n)
        ours = json.loads(subprocess.run([str(binary), "--points", str(path)], capture_output=True, text=True, check=True).stdout)
        our_deaths = np.sort(np.loadtxt(ours["deaths"], ndmin=1))
        gudhi = json.loads(subprocess.run([sys.executable, "-c", PEER, "gudhi", str(path)], capture_output=True, text=True, check=True).stdout)
        gudhi_deaths = np.sort(np.loadtxt(str(path) + ".gudhi_deaths", ndmin=1))
        checks = ["alpha " + ("yes" if same((our_deaths / 2) ** 2, gudhi_deaths, 1e-9) else "**no**")]
        ripser_cell = "–"
        if n <= 10_000:
            rip = json.loads(subprocess.run([sys.executable, "-c", PEER, "ripser", str(path)], capture_output=True, text=True, check=True).stdout)
            rip_deaths = np.sort(np.loadtxt(str(path) + ".ripser_deaths", ndmin=1))
            checks.append("ripser.py " + ("yes" if same(our_deaths, rip_deaths, 1e-6) else "**no**"))
            ripser_cell = f"{rip['cpu_s']:.2f} / {rip['peak_rss_kb'] / 1024:.0f}"
        print(
            f"| {n:,} | {ours['cpu_s']:.3f} / {ours['peak_rss_kb'] / 1024:.0f} | {gudhi['cpu_s']:.2f} / {gudhi['peak_rss_kb'] / 1024:.0f} "
            f"| {ripser_cell} | {gudhi['cpu_s'] / ours['cpu_s']:.0f}× | {', '.join(checks)} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
