#!/usr/bin/env bash
# Driver benchmark: per-task overhead, the no-op rerun of the paper's 1,536-simulation preset,
# and planning 10^5 tasks. Prints a Markdown table. Usage: bash bench/driver.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin="$PWD/target/release/celltopo"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
elapsed() { python3 -c "print(f'{$2 - $1:.3f}')"; }

# The paper preset's exact shape (1,536 simulations + the catalog) with trivial simulations
# (2 cells, 1 step), so that what is timed is the driver, not the model.
sed -e 's/steps: 5000000/steps: 1/' -e 's/snapshot_every: 50000/snapshot_every: 0/' \
    -e 's/n_cells: 200/n_cells: 2/' pipelines/paper-constant.yaml > "$work/paper.yaml"

t0=$(now); "$bin" run "$work/paper.yaml" --store "$work/store" --jobs 1 --no-progress > /dev/null; t1=$(now)
first=$(elapsed "$t0" "$t1")
per_task=$(python3 -c "print(f'{($t1 - $t0) / 1537 * 1000:.2f}')")

best=999
for _ in 1 2 3 4 5; do
  t0=$(now); "$bin" run "$work/paper.yaml" --store "$work/store" --no-progress > "$work/noop.txt"; t1=$(now)
  best=$(python3 -c "print(min($best, $t1 - $t0))")
done
grep -q ' 0 ran' "$work/noop.txt" || { echo "the rerun was not a no-op:"; cat "$work/noop.txt"; exit 1; }

# Planning cost is O(tasks): 47^3 = 103,823 simulations on an empty store.
python3 - "$work/big.yaml" <<'PY'
import sys
values = ", ".join(f"{i * 0.25 / 46:.6f}" for i in range(47))
open(sys.argv[1], "w").write(f"seed: 1\nsweep:\n  j_bb: [{values}]\n  j_oo: [{values}]\n  j_bo: [{values}]\n")
PY
t0=$(now); "$bin" plan "$work/big.yaml" --store "$work/empty" > "$work/plan.txt"; t1=$(now)
plan=$(elapsed "$t0" "$t1")

cat <<TABLE
| measurement (release build, $(nproc) cores) | celltopo | target |
|---|---|---|
| first run of the 1,536-simulation preset, trivial simulations, --jobs 1 | ${first} s | |
| wall time per task (process spawn, task file, stage, hash, fsync, publish) | ${per_task} ms | ≤ 5 ms driver overhead |
| no-op rerun of the 1,537-task preset (best of 5) | $(python3 -c "print(f'{$best:.3f}')") s | ≤ 0.3 s |
| plan of $(tail -1 "$work/plan.txt" | cut -d' ' -f3) tasks on an empty store | ${plan} s | "seconds" |
TABLE
