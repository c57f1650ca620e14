#!/usr/bin/env bash
# Geodesic distances: bfm (fast marching, heat method, Dijkstra) against potpourri3d
# (geometry-central) on a TOSCA cat and its midpoint subdivisions, in the same run.
#
#   bench/geodesic_compare.sh [MESH.off] [LEVELS] [SOURCES]
#
# Creates bench/.venv if missing (shared with the other bench scripts) with potpourri3d and
# numpy, builds the Rust example in release, then prints one table.
set -euo pipefail
cd "$(dirname "$0")/.."
mesh=${1:-/work/shared/data/TOSCA_Isometric/vtx_5k/cat0.off}
levels=${2:-1}
sources=${3:-100}
out=bench/out/geodesic
venv=bench/.venv

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -c "import potpourri3d, numpy" 2>/dev/null \
    || "$venv/bin/pip" install --quiet potpourri3d numpy

cargo run --release -q -p bfm-geodesic --example geodesic_bench -- "$mesh" "$out" "$levels" "$sources"
"$venv/bin/python" bench/geodesic_compare.py "$out" "$levels"
