"""Python half of bench/python_compare.sh: bfm's Python package against its Python peers,
called the same way from the same interpreter.

    python python_compare.py match DATASET_DIR PAIRS OUT_DIR
        `bfm.match` (default preset) and pyFM's best configuration (pyfm_compare.py's
        `readme`) on the pairs `bfm eval --pairs PAIRS` selects; writes
        OUT_DIR/maps/{bfm-python,pyfm-readme}/A_B.map and OUT_DIR/METHOD.seconds.csv.
        Then two pairs matched one after the other and by a pool of two threads.
    python python_compare.py table OUT_DIR EVAL_PAIRS_CSV
        The side-by-side table: errors from `bfm eval --maps` (EVAL_PAIRS_CSV), seconds
        from the .seconds.csv files.
    python python_compare.py spectrum MESH K SUBDIVISIONS...
        `bfm.spectrum` against scipy's `eigsh` (shift-invert, as pyFM calls it) on the same
        Laplacian of MESH midpoint-subdivided 0, 1, ... times: seconds and eigenvalues.
"""

import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import scipy.sparse.linalg as spl

import bfm
from pyfm_compare import pyfm_map, read_csv, read_pairs, select, summary_row, write_seconds


def match(dataset, spec, out):
    pairs = select(read_pairs(dataset), spec)
    mesh_dir = Path(dataset) / "vtx_5k"
    out = Path(out)
    rows = {"bfm-python": [], "pyfm-readme": []}
    for method in rows:
        (out / "maps" / method).mkdir(parents=True, exist_ok=True)
    meshes = {}
    for a, b in pairs:
        for name in (a, b):
            if name not in meshes:
                meshes[name] = bfm.read_mesh(mesh_dir / f"{name}.off")
        (va, fa), (vb, fb) = meshes[a], meshes[b]
        start = time.perf_counter()
        t = bfm.match(va, fa, vb, fb)
        seconds = time.perf_counter() - start
        np.savetxt(out / "maps" / "bfm-python" / f"{a}_{b}.map", t, fmt="%d")
        rows["bfm-python"].append([a, b, seconds])
        p2p, stages = pyfm_map(mesh_dir, a, b)
        np.savetxt(out / "maps" / "pyfm-readme" / f"{a}_{b}.map", p2p, fmt="%d")
        rows["pyfm-readme"].append([a, b, stages.sum(), *stages])
        print(f"  {a} → {b}: bfm.match {seconds:.2f} s, pyFM {stages.sum():.2f} s",
              file=sys.stderr)
    write_seconds(out / "bfm-python.seconds.csv", rows["bfm-python"], [])
    write_seconds(out / "pyfm-readme.seconds.csv", rows["pyfm-readme"],
                  ["preprocess", "fit", "zoomout", "p2p"])
    threads(dataset, pairs[:2], meshes)


def threads(dataset, pairs, meshes):
    """Two pairs one after the other, then by a pool of two Python threads (bfm releases
    the GIL; inside each call it also computes in parallel)."""
    def one(pair):
        a, b = pair
        return bfm.match(*meshes[a], *meshes[b])

    start = time.perf_counter()
    sequential = [one(p) for p in pairs]
    middle = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        pooled = list(pool.map(one, pairs))
    end = time.perf_counter()
    same = all(np.array_equal(x, y) for x, y in zip(sequential, pooled))
    print(f"two pairs ({', '.join(f'{a} → {b}' for a, b in pairs)}): sequential "
          f"{middle - start:.2f} s, pool of 2 threads {end - middle:.2f} s "
          f"(speed-up {(middle - start) / (end - middle):.2f}×; same maps: {same})")


def table(out, eval_csv):
    print("| method (called from Python) | pairs | mean direct | median direct | "
          "mean symmetric-aware | s/pair median | s/pair mean |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    scores = read_csv(eval_csv)
    for method in dict.fromkeys(r["method"] for r in scores):
        recs = [r for r in scores if r["method"] == method]
        times = {(t["pair_a"], t["pair_b"]): float(t["seconds"])
                 for t in read_csv(Path(out) / f"{method}.seconds.csv")}
        secs = [times[(r["pair_a"], r["pair_b"])] for r in recs]
        print(summary_row(method, recs, secs))


def subdivide(v, f):
    """Midpoint subdivision: every triangle into four; the old vertices keep their
    indices, each edge's midpoint is appended once."""
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = len(v) + inverse.reshape(3, -1).T            # midpoints of (01, 12, 20) per face
    v = np.concatenate([v, 0.5 * (v[unique[:, 0]] + v[unique[:, 1]])])
    a, b, c = f.T
    ab, bc, ca = mid.T
    f = np.concatenate([np.stack(t, axis=1) for t in
                        [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]])
    return v, f


def spectrum(mesh, k, *levels):
    k = int(k)
    v, f = bfm.read_mesh(mesh)
    print(f"| vertices | bfm.spectrum s | scipy eigsh s | ratio | max relative eigenvalue "
          f"difference (λ₁…λ_{k - 1}) |")
    print("| --- | --- | --- | --- | --- |")
    done = 0
    for level in sorted(int(x) for x in levels):
        while done < level:
            v, f = subdivide(v, f)
            done += 1
        start = time.perf_counter()
        evals, _, _ = bfm.spectrum(v, f, k=k)
        ours = time.perf_counter() - start
        w, m = bfm.laplacian(v, f)
        start = time.perf_counter()
        # pyFM's call (pyFM.mesh.laplacian.laplacian_spectrum): shift-invert about −0.01.
        theirs_values = spl.eigsh(w.tocsc(), k=k, M=m.tocsc(), sigma=-0.01)[0]
        theirs = time.perf_counter() - start
        theirs_values = np.sort(theirs_values)
        diff = np.max(np.abs(evals[1:] - theirs_values[1:]) / theirs_values[1:])
        print(f"| {len(v)} | {ours:.2f} | {theirs:.2f} | {theirs / ours:.1f}× | {diff:.1e} |")


if __name__ == "__main__":
    commands = {"match": (match, 3), "table": (table, 2)}
    if len(sys.argv) >= 2 and sys.argv[1] in commands and len(sys.argv) == 2 + commands[sys.argv[1]][1]:
        commands[sys.argv[1]][0](*sys.argv[2:])
    elif len(sys.argv) >= 5 and sys.argv[1] == "spectrum":
        spectrum(*sys.argv[2:])
    else:
        raise SystemExit(__doc__)
