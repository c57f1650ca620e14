"""Times potpourri3d's fast marching and heat method on the meshes and sources written by the
bfm example `geodesic_bench`, compares all distances with each other and with exact polyhedral
geodesics (gdist, the MMP algorithm), and prints the tables.

    python geodesic_compare.py OUT_DIR LEVELS        # after geodesic_bench OUT_DIR
    python geodesic_compare.py icosphere K OUT.off   # writes a unit icosphere (K subdivisions)

Timings are the best of REPEATS passes over the sources, wall-clock and CPU time of the
process (on a loaded machine other processes inflate the first more than the second).
"""

import heapq
import math
import os
import sys
import time
from pathlib import Path

import gdist
import numpy as np
import potpourri3d as pp3d

REPEATS = 3
# sources compared with exact geodesics (MMP is much slower than fast marching)
EXACT_SOURCES = {0: 20, 1: 5}
# sources for the re-implementation of geometry-central's update (pure Python, slow)
GC_SOURCES = 3


def load(out, tag, name, dtype, cols=None):
    a = np.fromfile(out / f"{tag}_{name}.bin", dtype=dtype)
    return a.reshape(-1, cols) if cols else a


def rust_summary(out):
    rows = {}
    for line in (out / "rust_summary.txt").read_text().splitlines():
        tag, *fields = line.split()
        rows[tag] = {k: v for k, v in (f.split("=") for f in fields)}
    return rows


def pair_mask(shape, sources):
    """All (source, vertex) pairs except the sources themselves."""
    mask = np.ones(shape, dtype=bool)
    mask[np.arange(len(sources)), sources] = False
    return mask


def rel_diff(a, b, sources):
    """(a - b) / b over all (source, vertex) pairs except the sources themselves."""
    mask = pair_mask(b.shape, sources) & (b > 0)
    return (a[mask] - b[mask]) / b[mask]


def best_time(f):
    """Best (wall, cpu) seconds of REPEATS calls of f, and its last result."""
    wall, cpu, result = math.inf, math.inf, None
    for _ in range(REPEATS):
        t0, c0 = time.perf_counter(), time.process_time()
        result = f()
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, result


def geometry_central_fmm(V, F, source, acute_formula_everywhere=False):
    """geometry-central's fast marching (surface/fast_marching_method.cpp) re-implemented
    from its description: label setting; on accepting a vertex, edge updates to unaccepted
    neighbours and, across each edge to an accepted neighbour, the Kimmel–Sethian planar
    update of the opposite corner, falling back to the two edge paths when the
    characteristic leaves the triangle; obtuse corners take min(edge paths, max(d_a, d_b)
    + altitude) instead. With `acute_formula_everywhere`, obtuse corners use the planar
    update too (to separate the two effects)."""
    n = len(V)
    length = {}
    tris = [[] for _ in range(n)]
    for f in F:
        for k in range(3):
            i, j, t = int(f[k]), int(f[(k + 1) % 3]), int(f[(k + 2) % 3])
            length[i, j] = length[j, i] = float(np.linalg.norm(V[i] - V[j]))
            tris[i].append((j, t))
            tris[j].append((i, t))
    nbrs = [[] for _ in range(n)]
    for (i, j), l in length.items():
        nbrs[i].append((j, l))

    def corner_angle(t, i, j):
        a, b, c = length[t, i], length[t, j], length[i, j]
        return math.acos(max(-1.0, min(1.0, (a * a + b * b - c * c) / (2 * a * b))))

    def update(a, b, theta, da, db):
        # a = |B C|, b = |A C|, C the target, u = d_B - d_A >= 0
        if theta <= math.pi / 2 or acute_formula_everywhere:
            u, ct = db - da, math.cos(theta)
            qa = a * a + b * b - 2 * a * b * ct
            qb = 2 * b * u * (a * ct - b)
            qc = b * b * (u * u - a * a * (1 - ct * ct))
            disc = qb * qb - 4 * qa * qc
            if disc >= 0:
                t = (-qb + math.sqrt(disc)) / (2 * qa)
                inside = u < t and a * ct < b * (t - u) / t
                if inside and (ct <= 0 or b * (t - u) / t < a / ct):
                    return da + t
            return min(b + da, a + db)
        altitude = a * b * math.sin(theta) / math.sqrt(a * a + b * b - 2 * a * b * math.cos(theta))
        return min(b + da, a + db, max(da, db) + altitude)

    d = np.full(n, np.inf)
    done = np.zeros(n, dtype=bool)
    d[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        dv, v = heapq.heappop(heap)
        if done[v]:
            continue
        d[v], done[v] = dv, True
        for w, l in nbrs[v]:
            if not done[w] and dv + l < d[w]:
                d[w] = dv + l
                heapq.heappush(heap, (d[w], w))
        for w, t in tris[v]:
            if done[w] and not done[t]:
                nd = update(length[v, t], length[w, t], corner_angle(t, v, w), d[w], dv)
                if nd < d[t]:
                    d[t] = nd
                    heapq.heappush(heap, (nd, t))
    return d


def error_row(name, d, exact, sources):
    r = rel_diff(d, exact, sources)
    return (f"| {name} | {100 * np.mean(np.abs(r)):.3f} % | {100 * np.mean(r):+.3f} % "
            f"| {100 * np.mean(r > 1e-9):.0f} % | {100 * np.max(np.abs(r)):.1f} % |")


def compare_level(out, level, summary):
    tag = f"level{level}"
    V = load(out, tag, "V", "<f8", 3)
    F = load(out, tag, "F", "<u4", 3).astype(np.int64)
    sources = load(out, tag, "sources", "<u4").astype(np.int64)
    n = len(V)
    r = summary[tag]

    t0 = time.perf_counter()
    fmm = pp3d.MeshFastMarchingDistanceSolver(V, F)
    pp_fmm_build = time.perf_counter() - t0
    pp_fmm_wall, pp_fmm_cpu, pp_fmm = best_time(
        lambda: np.stack([fmm.compute_distance([[(int(v), [])]]) for v in sources]))
    t0 = time.perf_counter()
    heat = pp3d.MeshHeatMethodDistanceSolver(V, F)
    pp_heat_build = time.perf_counter() - t0
    pp_heat_wall, pp_heat_cpu, pp_heat = best_time(
        lambda: np.stack([heat.compute_distance(int(v)) for v in sources]))
    k = len(sources)
    bfm = {name: load(out, tag, name, "<f8", n) for name in ("fmm", "fmm_planar", "heat")}

    ms = lambda s: 1e3 * float(s)  # noqa: E731
    row = {
        "level": level, "n": n,
        "bfm_fmm": (ms(r["fmm_per_source"]), ms(r["fmm_cpu_per_source"])),
        "bfm_planar": (ms(r["fmm_planar_per_source"]), ms(r["fmm_planar_cpu_per_source"])),
        "pp_fmm": (1e3 * pp_fmm_wall / k, 1e3 * pp_fmm_cpu / k),
        "bfm_heat": (ms(r["heat_per_source"]), ms(r["heat_cpu_per_source"])),
        "pp_heat": (1e3 * pp_heat_wall / k, 1e3 * pp_heat_cpu / k),
        "dijkstra": (ms(r["dijkstra_per_source"]), ms(r["dijkstra_cpu_per_source"])),
        "diff_fmm": np.mean(np.abs(rel_diff(bfm["fmm"], pp_fmm, sources))),
        "diff_planar": np.mean(np.abs(rel_diff(bfm["fmm_planar"], pp_fmm, sources))),
        "diff_heat": np.mean(np.abs(rel_diff(bfm["heat"], pp_heat, sources))),
        "signed_fmm": np.mean(rel_diff(bfm["fmm"], pp_fmm, sources)),
        "builds": f"bfm fmm {ms(r['fmm_build']):.1f} ms, heat {ms(r['heat_build']):.1f} ms; "
                  f"pp3d fmm {1e3 * pp_fmm_build:.1f} ms, heat {1e3 * pp_heat_build:.1f} ms",
        "unfold": f"{r['unfolded']}/{r['obtuse']} obtuse corners unfolded",
    }
    if "matrix" in r:
        row["matrix"] = (float(r["matrix"]), int(r["matrix_threads"]), r["matrix_asymmetry"])

    # exact polyhedral geodesics on a subset of the sources
    m = min(k, EXACT_SOURCES.get(level, 3))
    pick = np.linspace(0, k - 1, m).round().astype(np.int64)
    t0 = time.perf_counter()
    exact = np.stack([gdist.compute_gdist(V, F.astype(np.int32), np.array([sources[i]], np.int32))
                      for i in pick])
    exact_ms = 1e3 * (time.perf_counter() - t0) / m
    fields = {
        "bfm FMM (point source, default)": bfm["fmm"][pick],
        "bfm FMM (planar front)": bfm["fmm_planar"][pick],
        "potpourri3d FMM": pp_fmm[pick],
        "bfm heat": bfm["heat"][pick],
        "potpourri3d heat": pp_heat[pick],
    }
    lines = [f"level {level}: accuracy against exact polyhedral geodesics (gdist/MMP, "
             f"{m} of the sources, {exact_ms:.0f} ms per source)", "",
             "| method | mean abs rel error | mean signed | pairs above exact | max abs rel |",
             "|---|---|---|---|---|"]
    lines += [error_row(name, d, exact, sources[pick]) for name, d in fields.items()]
    on_unit_sphere = np.allclose(np.linalg.norm(V, axis=1), 1.0, atol=1e-9)
    if on_unit_sphere:
        great = np.arccos(np.clip(V[sources[pick]] @ V.T, -1.0, 1.0))
        lines += ["", "the same against great-circle distances (the smooth sphere):", "",
                  "| method | mean abs rel error | mean signed | pairs above | max abs rel |",
                  "|---|---|---|---|---|"]
        lines.append(error_row("exact polyhedral (gdist)", exact, great, sources[pick]))
        lines += [error_row(name, d, great, sources[pick]) for name, d in fields.items()]
    if level == 0:
        g = min(GC_SOURCES, m)
        gc = np.stack([geometry_central_fmm(V, F, int(sources[i])) for i in pick[:g]])
        gc_acute = np.stack([geometry_central_fmm(V, F, int(sources[i]), True) for i in pick[:g]])
        same = np.max(np.abs(gc - pp_fmm[pick[:g]]))
        lines += ["", f"geometry-central's update re-implemented in Python ({g} sources): "
                  f"max |difference to potpourri3d FMM| = {same:.1e}", "",
                  "| method | mean abs rel error | mean signed | pairs above exact | max abs rel |",
                  "|---|---|---|---|---|",
                  error_row("geometry-central update", gc, exact[:g], sources[pick[:g]]),
                  error_row("same, planar formula at obtuse corners too", gc_acute, exact[:g],
                            sources[pick[:g]])]
    row["accuracy"] = lines
    return row


def write_icosphere(k, path):
    """A unit icosphere: the icosahedron subdivided k times, vertices projected to the sphere."""
    t = (1 + 5 ** 0.5) / 2
    V = [np.array(v, float) / np.linalg.norm(v) for v in
         [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t],
          [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(k):
        mid, faces = {}, []

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = V[a] + V[b]
                V.append(p / np.linalg.norm(p))
                mid[key] = len(V) - 1
            return mid[key]

        for a, b, c in F:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            faces += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = faces
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        f.writelines(f"{v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n" for v in V)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in F)


def main():
    if sys.argv[1] == "icosphere":
        write_icosphere(int(sys.argv[2]), sys.argv[3])
        return
    out = Path(sys.argv[1])
    levels = int(sys.argv[2])
    summary = rust_summary(out)
    load_before = os.getloadavg()
    table = [compare_level(out, level, summary) for level in range(levels + 1)]
    load_after = os.getloadavg()

    print()
    print(f"load average (1/5/15 min) before the Python part {load_before[0]:.2f} / "
          f"{load_before[1]:.2f} / {load_before[2]:.2f}, after {load_after[0]:.2f} / "
          f"{load_after[1]:.2f} / {load_after[2]:.2f}; times in ms per source, wall / CPU, "
          f"best of {REPEATS}")
    print()
    print("| level | vertices | bfm FMM | bfm FMM planar | pp3d FMM | bfm speed-up (wall / CPU) "
          "| bfm heat | pp3d heat | bfm Dijkstra | mean rel diff FMM vs pp3d (point source / "
          "planar) | heat: bfm vs pp3d |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    wc = lambda p: f"{p[0]:.3f} / {p[1]:.3f}"  # noqa: E731
    for t in table:
        speed = (t["pp_fmm"][0] / t["bfm_fmm"][0], t["pp_fmm"][1] / t["bfm_fmm"][1])
        print(f"| {t['level']} | {t['n']} | {wc(t['bfm_fmm'])} | {wc(t['bfm_planar'])} "
              f"| {wc(t['pp_fmm'])} | {speed[0]:.1f}× / {speed[1]:.1f}× | {wc(t['bfm_heat'])} "
              f"| {wc(t['pp_heat'])} | {wc(t['dijkstra'])} "
              f"| {100 * t['diff_fmm']:.2f} % ({100 * t['signed_fmm']:+.2f} % signed) / "
              f"{100 * t['diff_planar']:.2f} % | {100 * t['diff_heat']:.2f} % |")
    print()
    for t in table:
        print(f"level {t['level']}: {t['builds']}; {t['unfold']}")
        if "matrix" in t:
            secs, threads, asym = t["matrix"]
            pp_wall, pp_cpu = (1e-3 * x * t["n"] for x in t["pp_fmm"])
            print(f"level {t['level']}: full {t['n']}×{t['n']} matrix (bfm FMM, {threads} threads, "
                  f"best of {REPEATS}): {secs:.2f} s; pp3d FMM per-source × {t['n']}: "
                  f"{pp_wall:.1f} s wall / {pp_cpu:.1f} s CPU ({pp_wall / secs:.1f}× / "
                  f"{pp_cpu / secs:.1f}× the bfm matrix); max relative asymmetry (sampled) {asym}")
    for t in table:
        print()
        print("\n".join(t["accuracy"]))


if __name__ == "__main__":
    main()
