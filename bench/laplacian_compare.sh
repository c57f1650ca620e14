#!/usr/bin/env bash
# bfm's robust Laplacians (point clouds and meshes) against the robust_laplacian package on
# TOSCA_Isometric shapes: assembly seconds and the first K eigenvalues, same run. Usage:
#   bash bench/laplacian_compare.sh [DATASET (default ../shared/data/TOSCA_Isometric)]
#        [SHAPES (default cat0,david0,horse0)] [K (default 100)] [DENSE (default 80000)]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
dataset="${1:-$root/../shared/data/TOSCA_Isometric}"
shapes="${2:-cat0,david0,horse0}"
k="${3:-100}"
dense="${4:-80000}"
out="$here/out/laplacian"
mkdir -p "$out"

. "$here/venv.sh"
bench_venv "import robust_laplacian, scipy" numpy scipy robust_laplacian
py="$venv/bin/python"

cd "$root"
cargo build --release --quiet -p bfm
bin="${CARGO_TARGET_DIR:-$root/target}/release/bfm"

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
# One BLAS thread for scipy (the package's assembly and bfm's are single-threaded; the
# eigensolvers are not timed here). The machine's OPENBLAS_CORETYPE/L2_SIZE settings for old
# OpenBLAS builds slow the wheel's OpenBLAS, so they are unset for the Python side.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 \
  "$py" "$here/laplacian_compare.py" "$bin" "$dataset" "$out" \
  --shapes "$shapes" --k "$k" --dense "$dense" ${REPEAT:+--repeat "$REPEAT"}
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
