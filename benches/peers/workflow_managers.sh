#!/usr/bin/env bash
# The same sweep through the three routes of docs/cluster.md, on this machine: `celltopo run`,
# four `--shard` runs then the gather, and Snakemake on the exported workflow. Trivial
# simulations, so what is timed is each engine's own cost per task. Prints a Markdown table.
# Usage: bash benches/peers/workflow_managers.sh   (needs .venv with tests/requirements.txt, as .ci/run makes)
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
bin="$PWD/target/release/celltopo"
snakemake="$PWD/.venv/bin/snakemake"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
elapsed() { python3 -c "print(f'{$2 - $1:.2f}')"; }

# 8 × 8 × 2 = 128 simulations of 2 cells for 1 step, every per-simulation stage, no analysis.
cat > "$work/p.yaml" <<'YAML'
seed: 1
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.0, 0.1]
simulate:
  n_cells: 2
  steps: 1
  snapshot_every: 0
labels:
  source: none
YAML
tasks=$("$bin" plan "$work/p.yaml" --store "$work/a" | tail -1 | cut -d' ' -f3)

t0=$(now); "$bin" run "$work/p.yaml" --store "$work/a" --jobs 2 --no-progress > /dev/null; t1=$(now)
run=$(elapsed "$t0" "$t1")
t0=$(now); "$bin" run "$work/p.yaml" --store "$work/a" --jobs 2 --no-progress > /dev/null; t1=$(now)
run_noop=$(elapsed "$t0" "$t1")

t0=$(now)
for i in 0 1 2 3; do "$bin" run "$work/p.yaml" --store "$work/b" --jobs 1 --shard "$i/4" --no-progress > /dev/null & done
wait
"$bin" run "$work/p.yaml" --store "$work/b" --jobs 2 --no-progress > /dev/null
t1=$(now)
shards=$(elapsed "$t0" "$t1")

"$bin" export snakemake "$work/p.yaml" --store "$work/c" --out "$work/wf" > /dev/null
t0=$(now); (cd "$work/wf" && "$snakemake" --profile profiles/local --cores 2 --quiet > /dev/null 2>&1); t1=$(now)
sm=$(elapsed "$t0" "$t1")
t0=$(now); (cd "$work/wf" && "$snakemake" --profile profiles/local --cores 2 --quiet > /dev/null 2>&1); t1=$(now)
sm_noop=$(elapsed "$t0" "$t1")

for store in b c; do
  diff -r -x '*.run.json' -x '*.stat' -x '*.lock' "$work/a/objects" "$work/$store/objects" > /dev/null || { echo "store $store differs from celltopo run's"; exit 1; }
done
per() { python3 -c "print(f'{$1 / $tasks * 1000:.1f}')"; }
cat <<TABLE
| route ($tasks tasks, trivial simulations, $(nproc) cores) | first run (s) | per task (ms) | no-op rerun (s) |
|---|---:|---:|---:|
| celltopo run --jobs 2 | $run | $(per "$run") | $run_noop |
| 4 × celltopo run --shard I/4 (concurrent), then the gather | $shards | $(per "$shards") | |
| Snakemake $("$snakemake" --version) --cores 2 on \`export snakemake\` | $sm | $(per "$sm") | $sm_noop |

All three stores' artifacts are byte-identical (checked by the script).
TABLE
