#!/usr/bin/env bash
# Driver benchmark: per-task overhead, the no-op rerun of the paper's 1,536-simulation preset,
# and planning 10^5 tasks. Prints a Markdown table. Usage: bash benches/peers/driver.sh
# (DRIVER_BENCH_REPLICATES=1 times a third of the preset: 512 simulations).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
bin="$PWD/target/release/celltopo"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
elapsed() { python3 -c "print(f'{$2 - $1:.3f}')"; }

# The paper preset's per-simulation shape (1,536 simulations × 5 stages, the catalog and the
# report) with trivial simulations (2 cells, 2 steps: `steady` needs 3 frames) and no analysis grid, so that what is
# timed is the driver, not the science.
sed -e 's/steps: 5000000/steps: 2/' -e 's/snapshot_every: 50000/snapshot_every: 1/' \
    -e 's/n_cells: 200/n_cells: 2/' -e "s/replicates: 3/replicates: ${DRIVER_BENCH_REPLICATES:-3}/" \
    -e '/^analysis:/,$d' pipelines/paper-constant.yaml > "$work/paper.yaml"
printf 'labels:\n  source: none\n' >> "$work/paper.yaml"
tasks=$("$bin" plan "$work/paper.yaml" --store "$work/store" | tail -1 | cut -d' ' -f3)

# Per-task wall time, one job at a time: on the store's disk (4 fsyncs per publish), on the disk
# with --durability batch (one syncfs per run), and on tmpfs (what the driver itself costs,
# without the disk's fsync latency).
t0=$(now); "$bin" run "$work/paper.yaml" --store "$work/store" --jobs 1 --no-progress > /dev/null; t1=$(now)
first=$(elapsed "$t0" "$t1")
per_task=$(python3 -c "print(f'{($t1 - $t0) / $tasks * 1000:.2f}')")
t0=$(now); "$bin" run "$work/paper.yaml" --store "$work/store-batch" --jobs 1 --no-progress --durability batch > /dev/null; t1=$(now)
per_task_batch=$(python3 -c "print(f'{($t1 - $t0) / $tasks * 1000:.2f}')")
shm=$(mktemp -d /dev/shm/celltopo-bench.XXXX)
t0=$(now); "$bin" run "$work/paper.yaml" --store "$shm" --jobs 1 --no-progress > /dev/null; t1=$(now)
rm -rf "$shm"
per_task_tmpfs=$(python3 -c "print(f'{($t1 - $t0) / $tasks * 1000:.2f}')")

# The first rerun re-hashes artifacts published less than a second before (racily clean stat
# fingerprints); later ones trust the fingerprints.
"$bin" run "$work/paper.yaml" --store "$work/store" --no-progress > /dev/null
best=999
for _ in 1 2 3 4 5; do
  t0=$(now); "$bin" run "$work/paper.yaml" --store "$work/store" --no-progress > "$work/noop.txt"; t1=$(now)
  best=$(python3 -c "print(min($best, $t1 - $t0))")
done
grep -q ' 0 ran' "$work/noop.txt" || { echo "the rerun was not a no-op:"; cat "$work/noop.txt"; exit 1; }

# Planning cost is O(tasks): 46^3 = 97,336 simulations on an empty store (the limit is 100,000).
python3 - "$work/big.yaml" <<'PY'
import sys
values = ", ".join(f"{i * 0.25 / 45:.6f}" for i in range(46))
open(sys.argv[1], "w").write(f"seed: 1\nsweep:\n  j_bb: [{values}]\n  j_oo: [{values}]\n  j_bo: [{values}]\n")
PY
t0=$(now); "$bin" plan "$work/big.yaml" --store "$work/empty" > "$work/plan.txt"; t1=$(now)
plan=$(elapsed "$t0" "$t1")

cat <<TABLE
| measurement (release build, $(nproc) cores) | celltopo | target |
|---|---|---|
| first run of the 1,536-simulation preset ($tasks tasks), trivial simulations, --jobs 1 | ${first} s | |
| wall time per task, store on disk (spawn, task file, stage, hash, 4 fsyncs, publish) | ${per_task} ms | ≤ 5 ms driver overhead |
| the same with \`--durability batch\` (one syncfs at the end of the run) | ${per_task_batch} ms | ≤ 5 ms driver overhead |
| wall time per task, store on tmpfs (the same without the disk's fsync latency) | ${per_task_tmpfs} ms | ≤ 5 ms driver overhead |
| no-op rerun of the $tasks-task preset (best of 5) | $(python3 -c "print(f'{$best:.3f}')") s | ≤ 0.3 s |
| plan of $(tail -1 "$work/plan.txt" | cut -d' ' -f3) tasks on an empty store | ${plan} s | "seconds" |
TABLE
