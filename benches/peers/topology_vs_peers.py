"""Benchmark: celltopo's rips_persistence vs ripser.py, giotto-ph and holos-tda, in the same run.

Usage (from the crate root, with the venv that has ripser and giotto-ph):
    cargo bench --no-run --bench topology_rips
    CARGO_TARGET_DIR=target/holos cargo build --release --manifest-path benches/peers/holos_runner/Cargo.toml  # optional
    python benches/peers/topology_vs_peers.py [--sizes 200,1000,2000,3000] [--repeat 3] [--out table.md]

Clouds (threshold 20, maxdim 1, Euclidean), written to target/bench_clouds/*.csv so every tool
times the very same points:
  clustered: hexagonal sites at spacing 1 (jitter 0.1) nearest to N/100 random centres, in a
             40 x 40 box up to N = 1000 and a box of the same density (side 40*sqrt(N/1000)) beyond;
  uniform:   N uniform points in the same box.
Each measurement runs in its own process, so peak RSS (VmHWM of that process, so the Python
rows include the interpreter and numpy, ~30-60 MB) is per tool and cloud; times are the median of --repeat runs inside that process, after one warm-up run for
the Python tools (imports and first-call costs excluded). Every tool is single-threaded.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
CLOUDS = ROOT / "target" / "bench_clouds"

PEER_SNIPPET = r"""
import json, sys, time
import numpy as np
tool, path, repeat = sys.argv[1], sys.argv[2], int(sys.argv[3])
X = np.loadtxt(path, delimiter=",", ndmin=2)
if tool == "ripser.py":
    from ripser import ripser
    run = lambda: ripser(X, maxdim=1, thresh=20.0)["dgms"]
else:
    from gph import ripser_parallel
    collapse = tool.endswith("collapse")
    run = lambda: ripser_parallel(X, maxdim=1, thresh=20.0, n_threads=1, collapse_edges=collapse)["dgms"]
dgms = run()
times, cpu = [], []
for _ in range(repeat):
    t, c = time.perf_counter(), time.process_time()
    dgms = run()
    times.append((time.perf_counter() - t) * 1e3)
    cpu.append((time.process_time() - c) * 1e3)
times.sort()
cpu.sort()
hwm = [l for l in open("/proc/self/status") if l.startswith("VmHWM:")][0].split()[1]
print(json.dumps(dict(median_ms=times[len(times) // 2], median_cpu_ms=cpu[len(cpu) // 2], h0=len(dgms[0]), h1=len(dgms[1]), peak_rss_kb=int(hwm))))
"""


def clustered(rng, n):
    side = 40.0 * np.sqrt(max(n, 1000) / 1000.0)
    centres = rng.uniform(0, side, size=(max(n // 100, 2), 2))
    row_h = np.sqrt(3) / 2
    rows, cols = int(side / row_h), int(side)
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    x = (c + 0.5 * (r % 2)).ravel().astype(float)
    y = (r * row_h).ravel()
    nearest = np.min(np.hypot(x[:, None] - centres[None, :, 0], y[:, None] - centres[None, :, 1]), axis=1)
    order = np.argsort(nearest, kind="stable")[:n]
    jitter = 0.1 * (rng.uniform(size=(n, 2)) - 0.5)
    return np.column_stack([x[order], y[order]]) + jitter


def uniform(rng, n):
    side = 40.0 * np.sqrt(max(n, 1000) / 1000.0)
    return rng.uniform(0, side, size=(n, 2))


def measured(cmd):
    """Runs one tool on one cloud in a fresh process; its JSON line includes its own VmHWM."""
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    result["peak_mb"] = result["peak_rss_kb"] / 1024.0
    return result


def rust_binary():
    candidates = [p for p in glob.glob(str(ROOT / "target" / "release" / "deps" / "topology_rips-*"))
                  if os.access(p, os.X_OK) and not p.endswith(".d")]
    if not candidates:
        sys.exit("build first: cargo bench --no-run --bench topology_rips")
    return max(candidates, key=os.path.getmtime)


HOLOS = ROOT / "target" / "holos" / "release" / "holos_runner"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="200,1000,2000,3000")
    ap.add_argument("--shapes", default="clustered,uniform")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--big-repeat", type=int, default=1, help="repeats for N >= 2000 (peers take seconds)")
    ap.add_argument("--tools", default="celltopo,ripser.py,giotto-ph,giotto-ph+collapse,holos-tda,holos-tda+collapse",
                    help="holos-tda needs: CARGO_TARGET_DIR=target/holos cargo build --release "
                         "--manifest-path benches/peers/holos_runner/Cargo.toml")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    import ripser, gph  # noqa: F401  (versions for the table header)
    from importlib.metadata import version

    CLOUDS.mkdir(parents=True, exist_ok=True)
    binary = rust_binary()
    tools = args.tools.split(",")
    if any(t.startswith("holos") for t in tools) and not HOLOS.exists():
        print(f"skipping holos-tda: {HOLOS} not built", file=sys.stderr)
        tools = [t for t in tools if not t.startswith("holos")]
    lines = [
        f"ripser.py {version('ripser')}, giotto-ph {version('giotto-ph')}, numpy {np.__version__}; "
        f"threshold 20, maxdim 1, single thread; median of {args.repeat} runs ({args.big_repeat} for N >= 2000) "
        "after one warm-up run, each cell 'wall / CPU' ms; "
        "peak RSS = VmHWM of each tool's own process (Python rows include the interpreter).",
        "",
        "| cloud | N | " + " | ".join(f"{t} ms" for t in tools) + " | " + " | ".join(f"{t} MB" for t in tools)
        + " | speed-up vs fastest peer (wall / CPU) |",
        "|---|---:|" + "---:|" * (2 * len(tools) + 1),
    ]
    print("\n".join(lines), flush=True)
    for shape in args.shapes.split(","):
        for n in map(int, args.sizes.split(",")):
            rng = np.random.default_rng(1000 + n)
            pts = clustered(rng, n) if shape == "clustered" else uniform(rng, n)
            path = CLOUDS / f"{shape}_{n}.csv"
            np.savetxt(path, pts, delimiter=",", fmt="%.17g")
            repeat = args.repeat if n < 2000 else args.big_repeat
            results = {}
            for tool in tools:
                if tool == "celltopo":
                    cmd = [binary, "--points", str(path), "--repeat", str(repeat)]
                elif tool.startswith("holos"):
                    cmd = [str(HOLOS), str(path), str(repeat)] + (["collapse"] if "collapse" in tool else [])
                else:
                    cmd = [sys.executable, "-c", PEER_SNIPPET, tool, str(path), str(repeat)]
                results[tool] = measured(cmd)
            counts = {(r["h0"], r["h1"]) for r in results.values()}

            def speedup(field):
                peers = [results[t][field] for t in tools if t != "celltopo"]
                return min(peers) / results["celltopo"][field] if peers and "celltopo" in results else float("nan")

            row = (f"| {shape} | {n} | "
                   + " | ".join(f"{results[t]['median_ms']:.1f} / {results[t]['median_cpu_ms']:.1f}" for t in tools)
                   + " | " + " | ".join(f"{results[t]['peak_mb']:.0f}" for t in tools)
                   + f" | {speedup('median_ms'):.1f}x / {speedup('median_cpu_ms'):.1f}x |")
            if len(counts) != 1:
                row += f" bar counts differ: {[(t, results[t]['h0'], results[t]['h1']) for t in tools]}"
            lines.append(row)
            print(row, flush=True)
    if args.out:
        Path(args.out).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
