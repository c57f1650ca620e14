#!/usr/bin/env bash
# Exact assignment: bfm's certified sparse solver against scipy's dense
# `linear_sum_assignment` on the same point-map problems, in the same run.
#
#   bench/assignment_compare.sh [SIZES] [NOISE] [MAX_SCIPY_ROWS]
#
# SIZES (default 1000,5000,20000) are vertex counts of the built-in figure pair; NOISE
# (default 0,0.3) the perturbations of the fitted functional map; scipy runs on the problems
# up to MAX_SCIPY_ROWS rows (default: all; it needs rows × cols × 8 bytes). Creates
# bench/.venv if missing (shared with the other bench scripts) with numpy and scipy, builds
# the Rust example in release, then prints both tables. Timings are noisy on a shared
# machine: the script prints the load average.
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=${1:-1000,5000,20000}
noise=${2:-0,0.3}
max_rows=${3:-}
out=bench/out/assignment

. bench/venv.sh
bench_venv "import scipy, numpy" scipy numpy

mkdir -p "$out"
echo "load before: $(uptime)"
cargo run --release -q --example assignment_bench -- --sizes "$sizes" --noise "$noise" --out "$out"
"$venv/bin/python" bench/assignment_compare.py "$out" ${max_rows:+--max-rows "$max_rows"}
echo "load after: $(uptime)"
