"""The dense peer of the exact assignment: scipy's linear_sum_assignment on the problems
written by `examples/assignment_bench.rs`, against bfm's certified sparse solver.

    python assignment_compare.py DIR [--max-rows N]

DIR holds problems.csv and, per problem, NAME.rows.npy, NAME.cols.npy and NAME.map (bfm's
assignment). For every problem up to N rows (default: all), the dense cost matrix of
squared distances is built with numpy and solved by scipy; the script prints both times,
both total costs, their relative difference, and whether bfm's map is a valid injective
assignment. The dense solver needs rows × cols × 8 bytes of memory.
"""

import argparse
import csv
import os
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment


def squared_distances(rows, cols):
    d = (rows * rows).sum(1)[:, None] + (cols * cols).sum(1)[None, :] - 2.0 * rows @ cols.T
    np.maximum(d, 0.0, out=d)
    return d


def exact_cost(rows, cols, col_of_row):
    diff = rows - cols[col_of_row]
    return float((diff * diff).sum())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dir")
    parser.add_argument("--max-rows", type=int, default=None)
    args = parser.parse_args()
    with open(os.path.join(args.dir, "problems.csv")) as f:
        problems = list(csv.DictReader(f))
    print(f"{'problem':<28} {'rows':>6} {'cols':>6} {'bfm s':>8} {'scipy s':>9} "
          f"{'speed-up':>8} {'bfm cost':>16} {'scipy cost':>16} {'rel. diff':>10}")
    worst = 0.0
    for p in problems:
        name, n_rows = p["name"], int(p["rows"])
        rows = np.load(os.path.join(args.dir, name + ".rows.npy"))
        cols = np.load(os.path.join(args.dir, name + ".cols.npy"))
        bfm_map = np.loadtxt(os.path.join(args.dir, name + ".map"), dtype=np.int64, ndmin=1)
        if len(bfm_map) != n_rows or len(np.unique(bfm_map)) != n_rows \
                or bfm_map.min() < 0 or bfm_map.max() >= len(cols):
            print(f"{name}: bfm's map is not an injective assignment", file=sys.stderr)
            sys.exit(1)
        bfm_cost = exact_cost(rows, cols, bfm_map)
        bfm_seconds = float(p["seconds"])
        if args.max_rows is not None and n_rows > args.max_rows:
            print(f"{name:<28} {n_rows:>6} {len(cols):>6} {bfm_seconds:>8.3f} {'not run':>9} "
                  f"{'':>8} {bfm_cost:>16.9e}")
            continue
        start = time.perf_counter()
        cost = squared_distances(rows, cols)
        r, c = linear_sum_assignment(cost)
        scipy_seconds = time.perf_counter() - start
        order = np.argsort(r)
        scipy_cost = exact_cost(rows, cols, c[order])
        diff = (bfm_cost - scipy_cost) / scipy_cost
        worst = max(worst, diff)
        print(f"{name:<28} {n_rows:>6} {len(cols):>6} {bfm_seconds:>8.3f} {scipy_seconds:>9.3f} "
              f"{scipy_seconds / bfm_seconds:>7.1f}x {bfm_cost:>16.9e} {scipy_cost:>16.9e} "
              f"{diff:>10.1e}")
    print(f"largest relative excess of bfm's cost over scipy's: {worst:.1e}")


if __name__ == "__main__":
    main()
