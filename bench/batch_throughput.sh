#!/usr/bin/env bash
# Dataset throughput, same run and same pairs: `bfm eval` in one process against
# `bfm.batch.evaluate` over a Dask LocalCluster (bench/batch_throughput.py), both with
# the geodesic rows already cached (a first `bfm eval` fills the cache, untimed).
#
#   bench/batch_throughput.sh [DATASET_DIR] [PAIRS] [WORKERS]
#
# Defaults: ../shared/data/TOSCA_Isometric beside the project root, all pairs, 2 workers.
# Installs the package into bench/.venv from source (release build); writes under
# bench/out/batch/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
dataset="$(cd "${1:-$root/../shared/data/TOSCA_Isometric}" && pwd)"
pairs="${2:-all}"
workers="${3:-2}"
out="$here/out/batch"

. "$here/venv.sh"
cache="$(geodesic_cache "$dataset")"
bench_venv "import distributed" "dask[distributed]"
cd "$root"
bench_package

rm -rf "$out"
mkdir -p "$out"
"$bfm" eval --dataset "$dataset" --pairs "$pairs" --methods bfm-init --out "$out/warm" \
  --cache "$cache" > /dev/null 2>&1
echo "load before: $(uptime)"
start=$(date +%s.%N)
"$bfm" eval --dataset "$dataset" --pairs "$pairs" --out "$out/cli" --cache "$cache" \
  > "$out/cli.txt" 2> "$out/cli.log"
"$venv/bin/python" -c "print($(date +%s.%N) - $start)" > "$out/cli/seconds.txt"
"$venv/bin/python" "$here/batch_throughput.py" "$dataset" "$pairs" "$workers" "$out/cli" "$cache"
echo "load after: $(uptime)"
