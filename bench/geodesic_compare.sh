#!/usr/bin/env bash
# Geodesic distances: bfm (fast marching, heat method, Dijkstra) against potpourri3d
# (geometry-central) and exact polyhedral geodesics (gdist, MMP) on a TOSCA cat and its
# midpoint subdivisions, in the same run.
#
#   bench/geodesic_compare.sh [MESH.off | icosphereK] [LEVELS] [SOURCES] [MATRIX=1|0]
#
# `icosphereK` (e.g. icosphere5) benchmarks a unit icosphere with K subdivisions, where the
# script also compares with great-circle distances. Creates bench/.venv if missing (shared
# with the other bench scripts) with potpourri3d, tvb-gdist and numpy, builds the Rust example
# in release, then prints the tables. Timings are noisy on a shared machine: the script prints
# the load average; per-source times are best of 3, wall-clock and CPU.
set -euo pipefail
cd "$(dirname "$0")/.."
mesh=${1:-../shared/data/TOSCA_Isometric/vtx_5k/cat0.off}
levels=${2:-1}
sources=${3:-100}
matrix=${4:-1}
out=bench/out/geodesic

. bench/venv.sh
bench_venv "import potpourri3d, gdist, numpy" potpourri3d tvb-gdist numpy

mkdir -p "$out"
if [[ "$mesh" =~ ^icosphere([0-9]+)$ ]]; then
    "$venv/bin/python" bench/geodesic_compare.py icosphere "${BASH_REMATCH[1]}" "$out/$mesh.off"
    mesh="$out/$mesh.off"
fi

echo "load before: $(uptime)"
cargo run --release -q -p bfm-geodesic --example geodesic_bench -- "$mesh" "$out" "$levels" "$sources" "$matrix"
"$venv/bin/python" bench/geodesic_compare.py "$out" "$levels"
echo "load after: $(uptime)"
