#!/usr/bin/env python3
"""Peer timing for `TriMesh::report`: trimesh's comparable checks on the same OFF mesh.

    mkdir -p bench/out
    cargo run --release -p bfm-mesh --example report_bench -- 600 500 bench/out/torus.off
    python3 bench/mesh_report_peer.py bench/out/torus.off

Checks timed (a subset of what `report` computes): watertight, winding consistency, Euler
number, body count, zero-area faces, duplicate faces, boundary outline. On first run a venv
is created in bench/.venv (git-ignored) and trimesh is pip-installed into it.
"""
import os
import subprocess
import sys
import time
import venv

HERE = os.path.dirname(os.path.abspath(__file__))
VENV = os.path.join(HERE, ".venv")
PYTHON = os.path.join(VENV, "bin", "python")

if os.path.realpath(sys.prefix) != os.path.realpath(VENV):
    if not os.path.exists(PYTHON):
        venv.create(VENV, with_pip=True)
        subprocess.check_call(
            [PYTHON, "-m", "pip", "install", "-q", "trimesh", "numpy", "scipy", "networkx"]
        )
    os.execv(PYTHON, [PYTHON, os.path.abspath(__file__), *sys.argv[1:]])

import numpy as np  # noqa: E402
import trimesh  # noqa: E402

loaded = trimesh.load(sys.argv[1], process=False)
print(f"trimesh {trimesh.__version__}: {len(loaded.vertices)} vertices, {len(loaded.faces)} faces")
best = float("inf")
for _ in range(3):
    # a fresh mesh each run: trimesh caches every derived quantity
    m = trimesh.Trimesh(vertices=loaded.vertices.copy(), faces=loaded.faces.copy(), process=False)
    t = time.perf_counter()
    sorted_faces = np.sort(m.faces, axis=1)
    result = {
        "watertight": m.is_watertight,
        "winding_consistent": m.is_winding_consistent,
        "euler": m.euler_number,
        "bodies": m.body_count,
        "zero_area": int((m.area_faces <= 1e-12 * m.edges_unique_length.mean() ** 2).sum()),
        "duplicates": len(m.faces) - len(trimesh.grouping.unique_rows(sorted_faces)[0]),
        "boundary_curves": len(m.outline().entities),
    }
    best = min(best, time.perf_counter() - t)
print(result)
print(f"trimesh checks: {best * 1e3:.1f} ms (best of 3)")
