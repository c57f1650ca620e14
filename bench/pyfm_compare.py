"""pyFM half of bench/pyfm_compare.sh.

    python pyfm_compare.py run DATASET_DIR PAIRS OUT_DIR [CONFIG]
        Runs pyFM on the pairs of DATASET_DIR/test_pairs.txt that `bfm eval --pairs PAIRS`
        selects (all | every:N | first:N | tuning:FILE | validation:FILE), writes OUT_DIR/maps/pyfm-CONFIG/A_B.map (one
        line per vertex of A: the 0-based vertex of B) and OUT_DIR/pyfm-CONFIG.seconds.csv.
    python pyfm_compare.py table OUT_DIR BFM_PAIRS_CSV PYFM_PAIRS_CSV
        Prints the side-by-side table from the two `bfm eval` reports (bfm's own run, and
        the scores of pyFM's maps) and pyFM's seconds (OUT_DIR/METHOD.seconds.csv).

CONFIG selects the fit weights: `readme` (pyFM 1.3.1 README quickstart, the default) or
`legacy` (the weights of pyFM's earlier README, which bfm's defaults also follow).
"""

import csv
import statistics
import sys
import time
from pathlib import Path

import numpy as np

# Loading follows the README quickstart; `preprocess` keeps the README's arguments (n_descr
# and k_process at their defaults: 100 WKS energies from k_descr = 128 eigenpairs, 200
# eigenpairs computed); K = 30 then ZoomOut 30 → 100 (nit = 70, step = 1, pyFM's default
# schedule) is the configuration bfm is compared against (docs/results.md).
LOAD = dict(area_normalize=True, center=True)
PREPROCESS = dict(n_descr=100, descr_type="WKS", subsample_step=2, k_process=200)
FITS = {
    "readme": dict(K=30, w_descr=1e0, w_lap=1e-1, w_dcomm=1e0, w_orient=1e0,
                   orient_reversing=False, optinit="zeros"),
    "legacy": dict(K=30, w_descr=1e0, w_lap=1e-2, w_dcomm=1e-1, w_orient=1e-1,
                   orient_reversing=False, optinit="zeros"),
}
ZOOMOUT = dict(nit=70, step=1)


def read_pairs(dataset):
    """The pair list of `bfm eval`: one `A B` pair a line, blank lines skipped."""
    pairs = []
    for line in (Path(dataset) / "test_pairs.txt").read_text().splitlines():
        fields = line.split()
        if not fields:
            continue
        if len(fields) != 2:
            raise SystemExit(f"test_pairs.txt: bad line {line!r}")
        pairs.append(tuple(fields))
    return pairs


def split_shapes(path):
    """The tuning shapes of a split file (one name per line, `#` starts a comment)."""
    names = {line.split("#")[0].strip() for line in Path(path).read_text().splitlines()}
    names.discard("")
    if not names:
        raise SystemExit(f"{path}: the split file lists no shape")
    return names


def select(pairs, spec):
    """`bfm eval --pairs`: all, every:N (items 0, N, 2N, ...), first:N, tuning:FILE (both
    shapes listed in FILE) or validation:FILE (every other pair)."""
    spec = spec.strip()
    if spec == "all":
        return pairs
    kind, _, n = spec.partition(":")
    if kind.strip() in ("tuning", "validation"):
        tuning = split_shapes(n.strip())
        keep = kind.strip() == "tuning"
        return [(a, b) for a, b in pairs if (a in tuning and b in tuning) == keep]
    n = int(n)
    if n < 1 or kind.strip() not in ("every", "first"):
        raise SystemExit(f"bad pair selection {spec!r} (all, every:N, first:N)")
    return pairs[::n] if kind.strip() == "every" else pairs[:n]


def pyfm_map(mesh_dir, a, b, config="readme"):
    """pyFM's map A → B (one entry per vertex of A: the 0-based vertex of B) and its
    seconds per stage (preprocess, fit, zoomout, p2p), the meshes' loading excluded."""
    from pyFM.functional import FunctionalMapping
    from pyFM.mesh import TriMesh

    # pyFM's functional map FM_12 goes from mesh1's functions to mesh2's and its point
    # map p2p_21 from mesh2's vertices to mesh1's: mesh1 = B, mesh2 = A gives the map
    # A → B (one entry per vertex of A) that bfm writes.
    mesh_b = TriMesh.load(str(Path(mesh_dir) / f"{b}.off"), **LOAD)
    mesh_a = TriMesh.load(str(Path(mesh_dir) / f"{a}.off"), **LOAD)
    t = [time.perf_counter()]
    model = FunctionalMapping(mesh_b, mesh_a)
    model.preprocess(**PREPROCESS)
    t.append(time.perf_counter())
    model.fit(**FITS[config])
    t.append(time.perf_counter())
    fm_zo = model.zoomout_refine(**ZOOMOUT)
    t.append(time.perf_counter())
    p2p = model.get_p2p(fm_zo)
    t.append(time.perf_counter())
    assert p2p.shape == (mesh_a.n_vertices,) and p2p.max() < mesh_b.n_vertices
    return p2p, np.diff(t)


def run(dataset, spec, out, config="readme"):
    pairs = select(read_pairs(dataset), spec)
    method = f"pyfm-{config}"
    maps = Path(out) / "maps" / method
    maps.mkdir(parents=True, exist_ok=True)
    mesh_dir = Path(dataset) / "vtx_5k"
    rows = []
    print(f"pyFM ({config}): {len(pairs)} pairs; load {LOAD}; preprocess {PREPROCESS}; "
          f"fit {FITS[config]}; zoomout_refine {ZOOMOUT}", file=sys.stderr)
    for a, b in pairs:
        p2p, stages = pyfm_map(mesh_dir, a, b, config)
        np.savetxt(maps / f"{a}_{b}.map", p2p, fmt="%d")
        total = stages.sum()
        rows.append([a, b, total, *stages])
        print(f"  {method} {a} → {b}: {total:.2f} s (preprocess {stages[0]:.2f}, "
              f"fit {stages[1]:.2f}, zoomout {stages[2]:.2f}, p2p {stages[3]:.2f})",
              file=sys.stderr)
    write_seconds(Path(out) / f"{method}.seconds.csv", rows,
                  ["preprocess", "fit", "zoomout", "p2p"])


def write_seconds(path, rows, stages):
    """`pair_a,pair_b,seconds,STAGE...`, one row per pair."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["pair_a", "pair_b", "seconds", *stages])
        w.writerows(rows)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def summary_row(name, records, seconds):
    direct = [float(r["direct"]) for r in records]
    sym = [float(r["symmetric"]) for r in records if r["symmetric"]]
    sym_mean = statistics.fmean(sym) if len(sym) == len(records) else float("nan")
    return (f"| {name} | {len(records)} | {statistics.fmean(direct):.4f} | "
            f"{statistics.median(direct):.4f} | {sym_mean:.4f} | "
            f"{statistics.median(seconds):.2f} | {statistics.fmean(seconds):.2f} |")


def table(out, bfm_csv, pyfm_csv):
    print("| method | pairs | mean direct | median direct | mean symmetric-aware | "
          "s/pair median | s/pair mean |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    bfm = read_csv(bfm_csv)
    stage_lines = []
    for method in dict.fromkeys(r["method"] for r in bfm):
        recs = [r for r in bfm if r["method"] == method]
        cols = [k for k in recs[0] if k.startswith("seconds_")]
        secs = [sum(float(r[c]) for c in cols if r[c]) for r in recs]
        print(summary_row(method, recs, secs))
        stage_lines.append(f"{method} mean seconds per stage: " + ", ".join(
            f"{c[len('seconds_'):]} {statistics.fmean(float(r[c]) for r in recs if r[c]):.2f}"
            for c in cols))
    pyfm = read_csv(pyfm_csv)
    for method in dict.fromkeys(r["method"] for r in pyfm):
        recs = [r for r in pyfm if r["method"] == method]
        times = {(t["pair_a"], t["pair_b"]): t
                 for t in read_csv(Path(out) / f"{method}.seconds.csv")}
        missing = [(r["pair_a"], r["pair_b"]) for r in recs
                   if (r["pair_a"], r["pair_b"]) not in times]
        if missing:
            raise SystemExit(f"no {method} seconds for {missing}")
        secs = [float(times[(r["pair_a"], r["pair_b"])]["seconds"]) for r in recs]
        print(summary_row(method, recs, secs))
        stages = ["preprocess", "fit", "zoomout", "p2p"]
        means = {s: statistics.fmean(float(t[s]) for t in times.values()) for s in stages}
        stage_lines.append(f"{method} mean seconds per stage: "
                           + ", ".join(f"{s} {v:.2f}" for s, v in means.items()))
    print()
    print("\n".join(stage_lines))


if __name__ == "__main__":
    if len(sys.argv) >= 5 and sys.argv[1] == "run":
        run(*sys.argv[2:6])
    elif len(sys.argv) == 5 and sys.argv[1] == "table":
        table(*sys.argv[2:5])
    else:
        raise SystemExit(__doc__)
