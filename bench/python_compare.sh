#!/usr/bin/env bash
# bfm's Python package against its Python peers, same run, same interpreter:
#   - `bfm.match` (default preset) against pyFM's best configuration (pyfmaps 1.3.1, the
#     `readme` configuration of bench/pyfm_compare.py) on the same pairs, both scored by
#     `bfm eval --maps`; then two pairs matched sequentially and by a pool of two threads;
#   - `bfm.spectrum` against scipy's `eigsh` (as pyFM calls it) on the same Laplacian of a
#     mesh midpoint-subdivided to about 5k, 20k and 80k vertices.
#
#   bench/python_compare.sh [DATASET_DIR] [PAIRS] [SPECTRUM_MESH]
#
# Defaults: ../shared/data/TOSCA_Isometric beside the project root, every:10 (29 pairs),
# the dataset's cat0. Environment: PYFM_THREADS (BLAS/OpenMP threads of pyFM and scipy,
# default 1), BFM_GEODESIC_CACHE (as for pyfm_compare.sh). Installs the package into
# bench/.venv from source (a release build: pip install ./crates/bfm-py); writes
# everything under bench/out/python/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
dataset="$(cd "${1:-$root/../shared/data/TOSCA_Isometric}" && pwd)"
pairs="${2:-every:10}"
mesh="${3:-$dataset/vtx_5k/cat0.off}"
out="$here/out/python"

. "$here/pyfm_env.sh"

cd "$root"
bench_package

rm -rf "$out"
mkdir -p "$out"
echo "bfm (Python) $(py -c 'import bfm; print(bfm.__version__)'), pyfmaps $("$venv/bin/pip" show pyfmaps | sed -n 's/^Version: //p'), $(py -c 'import numpy, scipy; print("numpy", numpy.__version__, "scipy", scipy.__version__)'), peer threads: $threads"
echo "load before: $(uptime)"
(cd "$here" && py python_compare.py match "$dataset" "$pairs" "$out" 2> "$out/match.log")
"$bfm" eval --dataset "$dataset" --pairs "$pairs" --maps "$out/maps" --base 0 \
  --cache "$cache" --out "$out/eval" > "$out/eval.txt" 2> "$out/eval.log"
(cd "$here" && py python_compare.py table "$out" "$out/eval/pairs.csv")
echo
echo "load before the spectra: $(uptime)"
(cd "$here" && py python_compare.py spectrum "$mesh" 100 0 1 2)
echo "load after: $(uptime)"
