"""bfm's robust Laplacians against the `robust_laplacian` package, in one run.

For each shape of a TOSCA-style dataset (ASCII OFF meshes) and each input:

- `cloud` : the mesh's vertices as a point cloud (about 5k points);
- `mesh`  : the mesh itself;
- `cloud+`: DENSE points sampled uniformly by area on the mesh surface (fixed seed);
- `mesh+` : the mesh after two midpoint subdivisions (about 16 times the faces),

both sides build the robust Laplacian (`robust_laplacian.point_cloud_laplacian(P)` /
`mesh_laplacian(V, F)` against `bfm spectrum FILE --k K --laplacian robust`) and solve for the
first K eigenvalues (the package's matrices with scipy's `eigsh` in shift-invert mode, sigma a
small negative number; bfm with its own solver). Printed per case: the seconds to assemble the
Laplacian on each side (the package's call; bfm's `assemble` stage, file reading excluded;
the fastest of --repeat runs, --repeat-dense from 10k points on),
their ratio, and the relative difference of the eigenvalues 1..K-1 (the first, zero, is left
out): median and max.

Usage: laplacian_compare.py BFM_BINARY DATASET_DIR OUT_DIR [--shapes cat0,david0,horse0]
       [--k 100] [--dense 80000] [--seed 1] [--inputs cloud,mesh,cloud+,mesh+] [--repeat 3]
       [--repeat-dense 1]
Derived inputs (point clouds, subdivided meshes) are written under OUT_DIR, never beside the
data.
"""
import argparse
import json
import re
import subprocess
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np
import robust_laplacian
import scipy
from scipy.sparse.linalg import eigsh


def read_off(path):
    with open(path) as f:
        tokens = f.read().split()
    if tokens[0] != "OFF":
        raise ValueError(f"{path}: not an ASCII OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    values = np.array(tokens[4 : 4 + 3 * nv], dtype=np.float64).reshape(nv, 3)
    faces = np.array(tokens[4 + 3 * nv : 4 + 3 * nv + 4 * nf], dtype=np.int64).reshape(nf, 4)
    if not (faces[:, 0] == 3).all():
        raise ValueError(f"{path}: only triangles are supported")
    return values, faces[:, 1:]


def write_off(path, vertices, faces):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        np.savetxt(f, vertices, fmt="%.17g")
        np.savetxt(f, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")


def midpoint_subdivision(vertices, faces):
    """Every triangle into four, new vertices at the edge midpoints."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    mids = len(vertices) + inverse.reshape(3, -1).T  # per face: midpoints of 01, 12, 20
    new_vertices = np.vstack([vertices, 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])])
    a, b, c = faces.T
    ab, bc, ca = mids.T
    new_faces = np.concatenate(
        [np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))]
    )
    return new_vertices, new_faces


def sample_surface(vertices, faces, n, seed):
    """`n` points uniformly distributed by area on the triangles."""
    rng = np.random.default_rng(seed)
    p0, p1, p2 = (vertices[faces[:, i]] for i in range(3))
    areas = 0.5 * np.linalg.norm(np.cross(p1 - p0, p2 - p0), axis=1)
    chosen = rng.choice(len(faces), size=n, p=areas / areas.sum())
    r1 = np.sqrt(rng.random(n))[:, None]
    r2 = rng.random(n)[:, None]
    return (1 - r1) * p0[chosen] + r1 * (1 - r2) * p1[chosen] + r1 * r2 * p2[chosen]


def package_laplacian(points, faces):
    if faces is None:
        return robust_laplacian.point_cloud_laplacian(points)
    return robust_laplacian.mesh_laplacian(points, faces)


def peer(points, faces, k, repeat):
    """The package's Laplacian (fastest of `repeat` assemblies) and its first k eigenvalues."""
    seconds = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        stiffness, mass = package_laplacian(points, faces)
        seconds = min(seconds, time.perf_counter() - start)
    # pyFM's sigma = -0.01 is meant for unit area: scaled to the shape's area here
    area = mass.sum()
    values = eigsh(stiffness, k=k, M=mass, sigma=-0.01 / area, return_eigenvectors=False)
    return seconds, np.sort(values)


SECONDS = re.compile(r"seconds: read ([0-9.]+), assemble ([0-9.]+), eigensolve ([0-9.]+)")


def bfm(binary, path, k, values_path, repeat):
    """bfm's assembly seconds (fastest of `repeat` runs) and first k eigenvalues
    (`bfm spectrum --values`)."""
    # A cloud with the package's fixed 30 neighbours (bfm's default is adaptive).
    command = [str(binary), "spectrum", str(path), "--k", str(k), "--laplacian", "robust",
               "--cloud-neighbors", "30", "--values", str(values_path)]
    seconds = float("inf")
    for _ in range(repeat):
        output = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        match = SECONDS.search(output)
        if match is None:
            raise RuntimeError(f"no timing line in the output of {' '.join(command)}:\n{output}")
        seconds = min(seconds, float(match.group(2)))
    return seconds, np.sort(np.load(values_path).reshape(-1))


def cases(dataset, out, shapes, inputs, dense, seed):
    """(shape, input, path bfm reads, points, faces or None) for every requested case."""
    for shape in shapes:
        vertices, faces = read_off(dataset / f"{shape}.off")
        for kind in inputs:
            if kind == "cloud":
                path = out / f"{shape}.cloud.npy"
                np.save(path, vertices)
                yield shape, kind, path, vertices, None
            elif kind == "mesh":
                yield shape, kind, dataset / f"{shape}.off", vertices, faces
            elif kind == "cloud+":
                points = sample_surface(vertices, faces, dense, seed)
                path = out / f"{shape}.cloud{dense}.npy"
                np.save(path, points)
                yield shape, kind, path, points, None
            elif kind == "mesh+":
                fine = midpoint_subdivision(*midpoint_subdivision(vertices, faces))
                path = out / f"{shape}.subdivided2.off"
                write_off(path, *fine)
                yield shape, kind, path, fine[0], fine[1]
            else:
                raise ValueError(f"unknown input {kind!r}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("binary", type=Path)
    parser.add_argument("dataset", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--shapes", default="cat0,david0,horse0")
    parser.add_argument("--inputs", default="cloud,mesh,cloud+,mesh+")
    parser.add_argument("--k", type=int, default=100)
    parser.add_argument("--dense", type=int, default=80000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=3,
                        help="assemblies per side and case below 10k points (the fastest counts)")
    parser.add_argument("--repeat-dense", type=int, default=1,
                        help="the same from 10k points on")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    data = args.dataset / "vtx_5k" if (args.dataset / "vtx_5k").is_dir() else args.dataset
    print(f"robust_laplacian {version('robust_laplacian')}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}; k = {args.k}, dense clouds of {args.dense} points "
          f"(seed {args.seed})")
    header = (f"{'shape':<9} {'input':<7} {'n':>7} {'package_s':>10} {'bfm_s':>8} "
              f"{'speed-up':>8} {'dλ_median':>10} {'dλ_max':>10}")
    print(header)
    # the package's first call loads its extension: warm it up outside the timings
    warm_points, warm_faces = read_off(data / f"{args.shapes.split(',')[0]}.off")
    package_laplacian(warm_points, None)
    package_laplacian(warm_points, warm_faces)
    rows = []
    for shape, kind, path, points, faces in cases(
        data, args.out, args.shapes.split(","), args.inputs.split(","), args.dense, args.seed
    ):
        repeat = args.repeat if len(points) < 10000 else args.repeat_dense
        package_s, package_values = peer(points, faces, args.k, repeat)
        values_path = args.out / f"{shape}.{kind.replace('+', '-dense')}.values.npy"
        bfm_s, bfm_values = bfm(args.binary, path, args.k, values_path, repeat)
        relative = np.abs(bfm_values[1:] - package_values[1:]) / np.abs(package_values[1:])
        row = {
            "shape": shape, "input": kind, "n": len(points), "package_s": package_s,
            "bfm_s": bfm_s, "speedup": package_s / bfm_s,
            "dlambda_median": float(np.median(relative)), "dlambda_max": float(relative.max()),
        }
        rows.append(row)
        print(f"{shape:<9} {kind:<7} {row['n']:>7} {package_s:>10.3f} {bfm_s:>8.3f} "
              f"{row['speedup']:>7.2f}x {row['dlambda_median']:>10.2e} {row['dlambda_max']:>10.2e}",
              flush=True)
    with open(args.out / "laplacian_compare.json", "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
