#!/usr/bin/env bash
# ZoomOut 30 → 100: bfm's refinement (bfm-refine's ZoomOut as the pipeline runs it) against
# pyFM's zoomout_refine(nit=70, step=1), from the same ground-truth-fitted start C in the same
# eigenbasis, in the same run; both maps scored by `bfm eval --maps` (mean geodesic error /
# sqrt(area)).
#
#   bench/zoomout_compare.sh [DATASET_DIR] [A] [B] [MORE_PAIRS...]
#
# Defaults: ../shared/data/TOSCA_Isometric beside the project root, cat0 cat1; extra pairs as
# A:B (e.g. cat2:cat5).
# Environment: PYFM_THREADS (BLAS/OpenMP threads of the Python side, default 1: on the shared
# 2-core machine OpenBLAS with 2 threads made pyFM's ZoomOut 2.6× slower, see bench/README.md),
# BFM_GEODESIC_CACHE (geodesic cache folder, default bfm's ~/.cache/bfm/geodesics/DATASET),
# ZOOMOUT_REPEAT (runs of each refinement, fastest counts; default 3).
# Creates or reuses bench/.venv with pyfmaps; writes everything under bench/out/zoomout/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
dataset="$(cd "${1:-$root/../shared/data/TOSCA_Isometric}" && pwd)"
pairs=("${2:-cat0}:${3:-cat1}" "${@:4}")
out="$here/out/zoomout"
export ZOOMOUT_REPEAT="${ZOOMOUT_REPEAT:-3}"

. "$here/pyfm_env.sh"

cd "$root"
cargo build --release --quiet -p bfm --bin bfm
cargo build --release --quiet --example zoomout_compare
bin="${CARGO_TARGET_DIR:-$root/target}/release"

rm -rf "$out"
mkdir -p "$out/dataset" "$out/one-thread"
ln -s "$dataset/vtx_5k" "$out/dataset/vtx_5k"
: > "$out/seconds.jsonl"
echo "pyfmaps $("$venv/bin/pip" show pyfmaps | sed -n 's/^Version: //p'), $(py -c 'import numpy, scipy; print("numpy", numpy.__version__, "scipy", scipy.__version__)'), Python side threads: $threads, best of $ZOOMOUT_REPEAT runs"
echo "load before: $(uptime)"
for p in "${pairs[@]}"; do
  a="${p%%:*}" b="${p##*:}"
  printf '%s\t%s\n' "$a" "$b" >> "$out/dataset/test_pairs.txt"
  # bfm on one thread first (maps must equal the default run's), then on all cores.
  RAYON_NUM_THREADS=1 "$bin/examples/zoomout_compare" "$dataset" "$a" "$b" "$out/one-thread" \
    | sed 's/"bfm-zoomout/"bfm-1thread-zoomout/g' >> "$out/seconds.jsonl"
  "$bin/examples/zoomout_compare" "$dataset" "$a" "$b" "$out" >> "$out/seconds.jsonl"
  for m in bfm-zoomout bfm-zoomout-full; do
    cmp -s "$out/maps/$m/${a}_$b.map" "$out/one-thread/maps/$m/${a}_$b.map" \
      || echo "warning: $m on one thread gave a different map for $a → $b"
  done
  py "$here/zoomout_compare.py" run "$out" "$dataset" "$a" "$b" >> "$out/seconds.jsonl"
  echo "load after $a → $b: $(uptime)"
done

"$bin/bfm" eval --dataset "$out/dataset" --pairs all --maps "$out/maps" --base 0 \
  --cache "$cache" --out "$out/eval" > "$out/eval.txt" 2> "$out/eval.log"
py "$here/zoomout_compare.py" table "$out" "$out/eval/pairs.csv"
