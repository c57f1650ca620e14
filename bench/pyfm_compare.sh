#!/usr/bin/env bash
# bfm against pyFM on the same benchmark pairs, same run: pyFM's best configuration
# (pyfmaps 1.3.1: WKS, descriptor commutativity, orientation-preserving term, K = 30, then
# ZoomOut 30 → 100; see bench/pyfm_compare.py for every argument) and `bfm eval`'s methods
# (default: the default pipeline), all scored by `bfm eval` (mean geodesic error / sqrt(area)).
#
#   bench/pyfm_compare.sh [DATASET_DIR] [PAIRS]
#
# DATASET_DIR is any folder in the layout of ../shared/data (TOSCA_Isometric, FAUST,
# SMAL_r_train, ...); PAIRS is any `bfm eval --pairs` selection, e.g.
# validation:bench/splits/SMAL_r_train.tuning.txt.
#
# Defaults: ../shared/data/TOSCA_Isometric beside the project root, every:10 (the 29 pairs
# 0, 10, ..., 280 of test_pairs.txt, the selection of `bfm eval --pairs every:10`).
# Environment: BFM_METHODS (`bfm eval --methods` list, default "bfm"; e.g. "bfm,bfm-extrinsic"),
# PYFM_CONFIGS (space-separated fit configurations of pyfm_compare.py, default
# "readme"; "readme legacy" runs both), PYFM_THREADS (BLAS/OpenMP threads of pyFM, default 1:
# on the shared 2-core machine 2 threads made pyFM slower, see bench/README.md),
# BFM_GEODESIC_CACHE (geodesic cache folder, default bfm's ~/.cache/bfm/geodesics/DATASET).
# Creates or reuses bench/.venv with pyfmaps; writes everything under bench/out/pyfm/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
dataset="$(cd "${1:-$root/../shared/data/TOSCA_Isometric}" && pwd)"
pairs="${2:-every:10}"
out="$here/out/pyfm"
configs="${PYFM_CONFIGS:-readme}"
methods="${BFM_METHODS:-bfm}"

. "$here/pyfm_env.sh"

cd "$root"
bench_cli

rm -rf "$out"
mkdir -p "$out"
echo "pyfmaps $("$venv/bin/pip" show pyfmaps | sed -n 's/^Version: //p'), $(py -c 'import numpy, scipy, sklearn; print("numpy", numpy.__version__, "scipy", scipy.__version__, "scikit-learn", sklearn.__version__)'), pyFM threads: $threads; $("$bfm" --version)"
echo "load before bfm: $(uptime)"
"$bfm" eval --dataset "$dataset" --pairs "$pairs" --methods "$methods" --out "$out/bfm" \
  --cache "$cache" > "$out/bfm.txt" 2> "$out/bfm.log"
for config in $configs; do
  echo "load before pyFM ($config): $(uptime)"
  py "$here/pyfm_compare.py" run "$dataset" "$pairs" "$out" "$config" 2> "$out/pyfm-$config.log"
done
echo "load after: $(uptime)"
"$bfm" eval --dataset "$dataset" --pairs "$pairs" --maps "$out/maps" --base 0 \
  --cache "$cache" --out "$out/pyfm-eval" > "$out/pyfm-eval.txt" 2> "$out/pyfm-eval.log"
py "$here/pyfm_compare.py" table "$out" "$out/bfm/pairs.csv" "$out/pyfm-eval/pairs.csv"
