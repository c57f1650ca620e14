"""Times potpourri3d's fast marching and heat method on the meshes and sources written by the
bfm example `geodesic_bench`, compares distances, and prints one table with both."""

import sys
import time
from pathlib import Path

import numpy as np
import potpourri3d as pp3d


def load(out, tag, name, dtype, cols=None):
    a = np.fromfile(out / f"{tag}_{name}.bin", dtype=dtype)
    return a.reshape(-1, cols) if cols else a


def rust_summary(out):
    rows = {}
    for line in (out / "rust_summary.txt").read_text().splitlines():
        tag, *fields = line.split()
        rows[tag] = {k: v for k, v in (f.split("=") for f in fields)}
    return rows


def mean_rel_diff(a, b, sources):
    """Mean of |a - b| / b over all (source, vertex) pairs except the sources themselves."""
    mask = np.ones_like(b, dtype=bool)
    mask[np.arange(len(sources)), sources] = False
    mask &= b > 0
    return float(np.mean(np.abs(a[mask] - b[mask]) / b[mask]))


def main():
    out = Path(sys.argv[1])
    levels = int(sys.argv[2])
    summary = rust_summary(out)
    table = []
    for level in range(levels + 1):
        tag = f"level{level}"
        V = load(out, tag, "V", "<f8", 3)
        F = load(out, tag, "F", "<u4", 3).astype(np.int64)
        sources = load(out, tag, "sources", "<u4").astype(np.int64)
        n = len(V)
        r = summary[tag]

        t0 = time.perf_counter()
        fmm = pp3d.MeshFastMarchingDistanceSolver(V, F)
        pp_fmm_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        pp_fmm = np.stack([fmm.compute_distance([[(int(v), [])]]) for v in sources])
        pp_fmm_per = (time.perf_counter() - t0) / len(sources)

        t0 = time.perf_counter()
        heat = pp3d.MeshHeatMethodDistanceSolver(V, F)
        pp_heat_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        pp_heat = np.stack([heat.compute_distance(int(v)) for v in sources])
        pp_heat_per = (time.perf_counter() - t0) / len(sources)

        bfm = {k: load(out, tag, k, "<f8", n) for k in ("fmm", "fmm_planar", "heat")}
        fmm_per = float(r["fmm_per_source"])
        row = {
            "level": level,
            "n": n,
            "bfm_fmm_ms": 1e3 * fmm_per,
            "bfm_fmm_planar_ms": 1e3 * float(r["fmm_planar_per_source"]),
            "pp3d_fmm_ms": 1e3 * pp_fmm_per,
            "speedup": pp_fmm_per / fmm_per,
            "diff_fmm": mean_rel_diff(bfm["fmm"], pp_fmm, sources),
            "diff_planar": mean_rel_diff(bfm["fmm_planar"], pp_fmm, sources),
            "bfm_heat_ms": 1e3 * float(r["heat_per_source"]),
            "pp3d_heat_ms": 1e3 * pp_heat_per,
            "diff_heat": mean_rel_diff(bfm["heat"], pp_heat, sources),
            "heat_vs_fmm": mean_rel_diff(bfm["heat"], bfm["fmm"], sources),
            "dijkstra_ms": 1e3 * float(r["dijkstra_per_source"]),
            "builds": f"bfm fmm {1e3 * float(r['fmm_build']):.1f} ms, heat {1e3 * float(r['heat_build']):.1f} ms; "
            f"pp3d fmm {1e3 * pp_fmm_build:.1f} ms, heat {1e3 * pp_heat_build:.1f} ms",
            "unfold": f"{r['unfolded']}/{r['obtuse']} obtuse corners unfolded",
        }
        if "matrix" in r:
            row["matrix"] = (float(r["matrix"]), int(r["matrix_threads"]), pp_fmm_per * n, r["matrix_asymmetry"])
        table.append(row)

    print()
    print("| level | vertices | bfm FMM ms/src | bfm FMM planar ms/src | pp3d FMM ms/src | speed-up "
          "| mean rel diff FMM vs pp3d (point-source / planar) | bfm heat ms/src | pp3d heat ms/src "
          "| heat: bfm vs pp3d | bfm heat vs bfm FMM | Dijkstra ms/src |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for t in table:
        print(f"| {t['level']} | {t['n']} | {t['bfm_fmm_ms']:.3f} | {t['bfm_fmm_planar_ms']:.3f} | {t['pp3d_fmm_ms']:.3f} "
              f"| {t['speedup']:.1f}× | {100 * t['diff_fmm']:.2f}% / {100 * t['diff_planar']:.2f}% "
              f"| {t['bfm_heat_ms']:.3f} | {t['pp3d_heat_ms']:.3f} | {100 * t['diff_heat']:.2f}% "
              f"| {100 * t['heat_vs_fmm']:.2f}% | {t['dijkstra_ms']:.3f} |")
    print()
    for t in table:
        print(f"level {t['level']}: {t['builds']}; {t['unfold']}")
        if "matrix" in t:
            secs, threads, pp_extrapolated, asym = t["matrix"]
            print(f"level {t['level']}: full {t['n']}×{t['n']} matrix (bfm FMM, {threads} threads): {secs:.2f} s; "
                  f"pp3d FMM per-source × {t['n']}: {pp_extrapolated:.2f} s ({pp_extrapolated / secs:.1f}× slower); "
                  f"max relative asymmetry (sampled) {asym}")


if __name__ == "__main__":
    main()
