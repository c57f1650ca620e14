#!/usr/bin/env bash
# `bfm match` at every size: a 5k pair of a dataset (TOSCA_Isometric cat0 → cat1 by
# default) and its midpoint subdivisions (≈ 20k, 80k and 320k vertices: the surface is
# unchanged and the original vertices keep their indices). Per size: the wall seconds and
# peak resident memory of `bfm match`, the seconds of each stage it reports, and the mean
# geodesic error / √area on the original vertices (every 10th template point of the
# ground truth, the same points at every size, scored by `bfm eval --maps` on the
# subdivided target). pyFM's best configuration (bench/pyfm_compare.py) runs in the same
# run on the sizes up to PYFM_MAX_LEVEL, scored the same way.
#
#   bench/scale.sh [LEVELS] [A B]
#
# LEVELS: the subdivision levels, default "0 1 2" (5k, 20k, 80k); level 3 (320k) takes long.
# Environment: BFM_DATASET (a folder in the layout of ../shared/data, default
# ../shared/data/TOSCA_Isometric), PYFM_MAX_LEVEL (default 1; -1: no pyFM), PYFM_THREADS
# (default 1). Writes everything under bench/out/scale/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
data="$(cd "${BFM_DATASET:-$root/../shared/data/TOSCA_Isometric}" && pwd)"
levels="${1:-0 1 2}"
a="${2:-cat0}"
b="${3:-cat1}"
pyfm_max="${PYFM_MAX_LEVEL:-1}"
out="$here/out/scale"

. "$here/venv.sh"
cd "$root"
bench_cli
cargo build --release --quiet --example subdivide
subdivide="${CARGO_TARGET_DIR:-$PWD/target}/release/examples/subdivide"
if [ "$pyfm_max" -ge 0 ]; then
  dataset="$data"
  . "$here/pyfm_env.sh"
fi

rm -rf "$out"
mkdir -p "$out"
echo "$("$bfm" --version); pair $a → $b of $data; load: $(uptime)"
rows=()
for level in $levels; do
  ds="$out/level$level"
  mkdir -p "$ds/vtx_5k/corres" "$ds/maps/bfm"
  for s in "$a" "$b"; do
    "$subdivide" "$data/vtx_5k/$s.off" "$ds/vtx_5k/$s.off" "$level" > /dev/null
    # Every 10th template point, the same for both shapes (and at every size).
    awk 'NR % 10 == 1' "$data/vtx_5k/corres/$s.vts" > "$ds/vtx_5k/corres/$s.vts"
  done
  printf '%s %s\n' "$a" "$b" > "$ds/test_pairs.txt"
  n=$(head -2 "$ds/vtx_5k/$a.off" | tail -1 | cut -d' ' -f1)
  /usr/bin/time -f '%e %M' -o "$ds/time.txt" "$bfm" match "$ds/vtx_5k/$a.off" "$ds/vtx_5k/$b.off" \
    --out "$ds/maps/bfm/${a}_$b.map" 2> "$ds/match.log"
  read -r wall peak_kb < "$ds/time.txt"
  # The stage lines of `bfm match` ("  spectra  0.63 s"), summed per stage.
  stages=$(awk '$NF == "s" && NF == 3 { t[$1] += $2; if (!($1 in seen)) { seen[$1] = 1; order[++k] = $1 } }
    END { for (i = 1; i <= k; i++) printf "%s %.2f, ", order[i], t[order[i]] }' "$ds/match.log")
  if [ "$level" -le "$pyfm_max" ]; then
    py "$here/pyfm_compare.py" run "$ds" all "$ds" readme 2> "$ds/pyfm.log"
  fi
  "$bfm" eval --dataset "$ds" --pairs all --maps "$ds/maps" --base 0 --cache "$ds/geodesics" \
    --out "$ds/eval" > "$ds/eval.txt" 2> "$ds/eval.log"
  error() { awk -F, -v m="$1" '$1 == m { printf "%.4f", $4 }' "$ds/eval/pairs.csv"; }
  pyfm="—"
  if [ -f "$ds/pyfm-readme.seconds.csv" ]; then
    pyfm="$(error pyfm-readme) in $(awk -F, 'NR == 2 { printf "%.2f s", $3 }' "$ds/pyfm-readme.seconds.csv")"
  fi
  rows+=("| $level | $n | $wall | $((peak_kb / 1024)) | ${stages%, } | $(error bfm) | $pyfm |")
  echo "${rows[-1]}"
done
echo
echo "| level | vertices | bfm s | peak MB | stages (s) | bfm error | pyFM error, s |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
printf '%s\n' "${rows[@]}"
echo "load after: $(uptime)"
