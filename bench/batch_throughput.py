"""Throughput of a dataset evaluation: `bfm eval` (one process, every core) against
`bfm.batch.evaluate` over a Dask LocalCluster on the same pairs, same run.

    python batch_throughput.py DATASET_DIR PAIRS WORKERS BFM_EVAL_OUT CACHE

BFM_EVAL_OUT: the folder a `bfm eval --pairs PAIRS` run of this machine just wrote, with
the wall-clock seconds of that run in BFM_EVAL_OUT/seconds.txt. The Dask run has WORKERS
worker processes of one Dask thread each, the machine's cores split between them
(RAYON_NUM_THREADS); its maps are checked against those of `bfm eval`.
"""

import json
import os
import sys
import time
from pathlib import Path

import numpy as np


def main(dataset, pairs, workers, reference, cache):
    workers = int(workers)
    cores = os.cpu_count()
    threads = max(1, cores // workers)
    import bfm.batch
    from dask.distributed import Client, LocalCluster

    reference = Path(reference)
    records = json.loads((reference / "pairs.json").read_text())["records"]
    cli_seconds = float((reference / "seconds.txt").read_text())
    # Each worker's rayon pool gets its share of the cores.
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, env={"RAYON_NUM_THREADS": str(threads)}
                      ) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        ev = bfm.batch.evaluate(dataset, pairs=pairs, cache=cache, client=client)
        dask_seconds = time.perf_counter() - start
    same = all(
        np.array_equal(
            ev.maps[(r["method"], r["pair_a"], r["pair_b"])],
            np.loadtxt(reference / "maps" / r["method"] / f"{r['pair_a']}_{r['pair_b']}.map",
                       dtype=np.int64),
        )
        for r in records
    )
    n = len(ev.records)
    print(f"{n} pairs of {Path(dataset).name} ({pairs}), {cores} cores; maps identical: {same}; "
          f"mean direct error: bfm eval {np.mean([r['direct']['mean'] for r in records]):.4f}, "
          f"Dask {ev.mean():.4f}")
    print("| run | seconds | pairs/s | pairs/s per core |")
    print("| --- | --- | --- | --- |")
    for name, seconds in [("bfm eval, 1 process", cli_seconds),
                          (f"bfm.batch.evaluate, Dask LocalCluster {workers}×{threads} cores",
                           dask_seconds)]:
        print(f"| {name} | {seconds:.1f} | {n / seconds:.3f} | {n / seconds / cores:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) != 6:
        raise SystemExit(__doc__)
    main(*sys.argv[1:])
