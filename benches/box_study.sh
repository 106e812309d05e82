#!/usr/bin/env bash
# The box experiment of issue 13 (docs/results.md, "Where the 0.2 goes"), in one resumable command:
# the simulations of pipelines/box-L10.yaml and box-L20.yaml, then the four analysis variants of
# each box on them, then the side-by-side table (benches/peers/box_study_table.py).
#
#   benches/box_study.sh WORKDIR [10|20 ...]        # default: both boxes
#
# WORKDIR holds one store per box (store-L10, store-L20), the variant pipelines it writes and the
# logs. Every step is a `celltopo run`, so an interrupted study resumes where it stopped and a
# finished one reruns nothing. CELLTOPO (default: target/release/celltopo) picks the binaries:
# freeze a copy for a study that spans sessions, so every artifact has one set of stage versions.
#
# The variants differ only in the analysis (labels and which simulations Ward sees), so they
# share the box's simulations and per-simulation artifacts:
#   text-scored  labels: paper (the Results text's claims), Ward on the labelled ones (default)
#   text-all     labels: paper, Ward on all simulations (the old protocol)
#   grid         labels: grid, every grid point hand-labelled; Ward on all (the paper's protocol)
#   phases       labels: phases, the annotator's names of every final frame; Ward on all
set -euo pipefail

workdir=${1:?usage: benches/box_study.sh WORKDIR [10|20 ...]}
shift
boxes=("$@")
[ ${#boxes[@]} -gt 0 ] || boxes=(10 20)
repo=$(cd "$(dirname "$0")/.." && pwd)
celltopo=${CELLTOPO:-$repo/target/release/celltopo}
jobs=${JOBS:-2}
mkdir -p "$workdir"

for box in "${boxes[@]}"; do
  base=$repo/pipelines/box-L$box.yaml
  [ -f "$base" ] || { echo "box_study.sh: no $base (boxes: 10, 20)" >&2; exit 2; }
  store=$workdir/store-L$box
  for variant in text-scored text-all grid phases; do
    file=$workdir/box-L$box-$variant.yaml
    case $variant in
      text-scored) labels=paper;  cluster_on=scored ;;
      text-all)    labels=paper;  cluster_on=all ;;
      grid)        labels=grid;   cluster_on=all ;;
      phases)      labels=phases; cluster_on=all ;;
    esac
    # The base file's analysis section is the last one; the variant extends it.
    sed "s/^name: box-L$box\$/name: box-L$box-$variant/" "$base" > "$file"
    printf '  cluster_on: %s\n  scatter: null\nlabels:\n  source: %s\n' "$cluster_on" "$labels" >> "$file"
    echo "== box L = $box, $variant ($(date -u +%H:%M:%S))"
    /usr/bin/time -f "wall %e s" "$celltopo" run "$file" --store "$store" --jobs "$jobs" --no-progress
  done
done
python3 "$repo/benches/peers/box_study_table.py" "$workdir"
