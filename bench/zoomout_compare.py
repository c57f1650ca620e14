"""pyFM half of bench/zoomout_compare.sh.

    python zoomout_compare.py run OUT_DIR DATASET_DIR A B
        Reads OUT_DIR/A_B/{phi_a,phi_b,mass_a,c0,samples_a,samples_b}.npy (written by the
        `zoomout_compare` example), runs pyFM's ZoomOut from the same start C in the same
        basis, writes OUT_DIR/maps/METHOD/A_B.map (0-based, one line per vertex of A) and
        prints one JSON line of seconds:
          pyfm-zoomout          zoomout_refine(nit, step=1, A2=mass of A) + the final p2p,
                                what FunctionalMapping.zoomout_refine + get_p2p run
                                (full vertex sets, pyFM's default);
          pyfm-zoomout-sampled  the same on bfm's farthest-point samples (subsample=);
          pyfm-zoomout-own      pyFM on its own basis: TriMesh.load(area_normalize=True,
                                center=True), process(k=K_FINAL), start C fitted to the
                                ground truth in that basis, mesh_zoomout_refine(nit, step=1,
                                return_p2p=True) (timed: the refinement only).
        With ZOOMOUT_REPEAT=R each refinement runs R times and the fastest time counts.
    python zoomout_compare.py table OUT_DIR PAIRS_CSV
        Prints the table of seconds (OUT_DIR/seconds.jsonl) and errors (bfm eval's CSV).
"""

import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse


def load(path):
    return np.load(path)


def save_map(out, method, pair, p2p, n_b):
    assert p2p.ndim == 1 and p2p.max() < n_b
    d = Path(out) / "maps" / method
    d.mkdir(parents=True, exist_ok=True)
    np.savetxt(d / f"{pair}.map", p2p, fmt="%d")


def read_vts(dataset, name):
    return np.loadtxt(Path(dataset) / "vtx_5k" / "corres" / f"{name}.vts", dtype=int) - 1


def fastest(f):
    """Runs f ZOOMOUT_REPEAT times (default 1): the fastest wall time and the last result."""
    best, result = float("inf"), None
    for _ in range(max(1, int(os.environ.get("ZOOMOUT_REPEAT", "1")))):
        t = time.perf_counter()
        result = f()
        best = min(best, time.perf_counter() - t)
    return best, result


def run(out, dataset, a, b):
    from pyFM.mesh import TriMesh
    from pyFM.refine.zoomout import mesh_zoomout_refine, zoomout_refine

    pair = f"{a}_{b}"
    d = Path(out) / pair
    phi_a, phi_b = load(d / "phi_a.npy"), load(d / "phi_b.npy")
    mass_a = scipy.sparse.diags(load(d / "mass_a.npy")[:, 0]).tocsc()
    c0 = load(d / "c0.npy")
    sub_a = load(d / "samples_a.npy")[:, 0].astype(int)
    sub_b = load(d / "samples_b.npy")[:, 0].astype(int)
    k0, k_final = c0.shape[0], phi_a.shape[1]
    nit = k_final - k0
    n_b = phi_b.shape[0]
    seconds = {"pair": pair, "nit": nit}

    # pyFM: mesh1 = B, mesh2 = A, FM_12 (k_A × k_B) = bfm's C, p2p_21 = the map A → B.
    seconds["pyfm-zoomout"], (_, p2p) = fastest(lambda: zoomout_refine(
        c0, phi_b, phi_a, nit=nit, step=1, A2=mass_a, return_p2p=True))
    save_map(out, "pyfm-zoomout", pair, p2p, n_b)

    seconds["pyfm-zoomout-sampled"], (_, p2p) = fastest(lambda: zoomout_refine(
        c0, phi_b, phi_a, nit=nit, step=1, subsample=(sub_b, sub_a), return_p2p=True))
    save_map(out, "pyfm-zoomout-sampled", pair, p2p, n_b)

    meshes = {}
    for name in (a, b):
        mesh = TriMesh.load(str(Path(dataset) / "vtx_5k" / f"{name}.off"),
                            area_normalize=True, center=True)
        mesh.process(k=k_final)
        meshes[name] = mesh
    mesh_a, mesh_b = meshes[a], meshes[b]
    vts_a, vts_b = read_vts(dataset, a), read_vts(dataset, b)
    # The same least squares as bfm's fmap_from_correspondences: Φ_A[vts_A] C ≈ Φ_B[vts_B].
    c0_own = np.linalg.lstsq(mesh_a.eigenvectors[vts_a, :k0], mesh_b.eigenvectors[vts_b, :k0],
                             rcond=None)[0]
    seconds["pyfm-zoomout-own"], (_, p2p) = fastest(lambda: mesh_zoomout_refine(
        c0_own, mesh_b, mesh_a, nit=nit, step=1, return_p2p=True))
    save_map(out, "pyfm-zoomout-own", pair, p2p, n_b)
    print(json.dumps(seconds))


# (seconds key, map folder, label): the one-thread bfm runs write the same maps as the
# default ones (the script checks), so they are scored by those.
ROWS = [
    (None, "start", "start: nn at k = 30 of the ground-truth C"),
    ("bfm-zoomout", "bfm-zoomout", "bfm ZoomOut, pipeline default (its Euclidean FPS samples: 2000 per shape)"),
    ("bfm-1thread-zoomout", "bfm-zoomout", "the same, one thread"),
    ("bfm-zoomout-full", "bfm-zoomout-full", "bfm ZoomOut, all vertices"),
    ("bfm-1thread-zoomout-full", "bfm-zoomout-full", "the same, one thread"),
    ("pyfm-zoomout", "pyfm-zoomout", "pyFM zoomout_refine(nit=70, step=1), all vertices (its default)"),
    ("pyfm-zoomout-sampled", "pyfm-zoomout-sampled", "pyFM zoomout_refine, subsample = bfm's samples"),
    ("pyfm-zoomout-own", "pyfm-zoomout-own", "pyFM zoomout_refine, its own basis and ground-truth start"),
]


def table(out, pairs_csv):
    import csv

    timings = [json.loads(line) for line in open(Path(out) / "seconds.jsonl") if line.strip()]
    with open(pairs_csv, newline="") as f:
        records = list(csv.DictReader(f))
    pairs = list(dict.fromkeys(f"{r['pair_a']}_{r['pair_b']}" for r in records))
    print("| method | pair | seconds | mean direct error | pyFM default / this |")
    print("| --- | --- | --- | --- | --- |")
    for pair in pairs:
        secs = {}
        for t in timings:
            if t["pair"] == pair:
                secs.update({k: v for k, v in t.items() if isinstance(v, float)})
        ref = secs.get("pyfm-zoomout")
        for key, folder, label in ROWS:
            rec = [r for r in records if r["method"] == folder
                   and f"{r['pair_a']}_{r['pair_b']}" == pair]
            if not rec:
                continue
            s = secs.get(key) if key else None
            ratio = f"{ref / s:.1f}×" if s and ref else ""
            s_text = f"{s:.3f}" if s is not None else "–"
            print(f"| {label} | {pair} | {s_text} | {float(rec[0]['direct']):.4f} | {ratio} |")


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "run":
        run(*sys.argv[2:6])
    elif len(sys.argv) == 4 and sys.argv[1] == "table":
        table(*sys.argv[2:4])
    else:
        raise SystemExit(__doc__)
