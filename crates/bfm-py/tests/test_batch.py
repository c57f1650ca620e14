"""bfm.batch.evaluate: the maps and scores of `bfm eval` on the same pairs, in this process
and over a Dask cluster of two worker processes."""

import json
import os
import subprocess

import numpy as np
import pytest

import bfm
import bfm.batch
from conftest import REPO, cli

# Two methods, the cheaper presets: what is checked is the run over pairs, not accuracy.
METHODS = "bfm-nostarts,bfm-init"
K = 40


def write_dataset(root, shapes, pairs):
    """A dataset folder in the layout of `bfm eval --dataset`."""
    corres = root / "vtx_5k" / "corres"
    corres.mkdir(parents=True)
    for name, (v, f, vts) in shapes.items():
        bfm.write_mesh(root / "vtx_5k" / f"{name}.off", v, f)
        np.savetxt(corres / f"{name}.vts", vts + 1, fmt="%d")
    (root / "test_pairs.txt").write_text("".join(f"{a}\t{b}\n" for a, b in pairs))


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """Three shapes (two poses of the figure and the first one scaled and moved), four
    pairs over three targets."""
    root = tmp_path_factory.mktemp("batch") / "figures"
    va, fa, vb, fb, truth = bfm.pose_pair(vertices=1000, seed=2)
    template = np.arange(0, len(va), 4)
    shapes = {
        "a": (va, fa, template),
        "b": (vb, fb, truth[template]),
        "c": (2.0 * va + 1.0, fa, template),
    }
    write_dataset(root, shapes, [("a", "b"), ("b", "a"), ("c", "b"), ("a", "c")])
    return root


def bfm_eval(dataset, out, cache, *extra):
    """Runs `bfm eval` and returns its records (pairs.json)."""
    subprocess.run(
        [str(cli()), "eval", "--dataset", str(dataset), "--out", str(out), "--cache", str(cache), *extra],
        check=True,
        capture_output=True,
    )
    return json.loads((out / "pairs.json").read_text())["records"]


def assert_same_as_cli(ev, records, out):
    """The same records (but their seconds) and the same map files as `bfm eval`."""
    assert [bfm.batch._key(r) for r in ev.records] == [bfm.batch._key(r) for r in records]
    for mine, theirs in zip(ev.records, records):
        for field in ("points", "direct", "symmetric"):
            assert mine[field] == theirs[field], (bfm.batch._key(mine), field)
        method, a, b = bfm.batch._key(mine)
        from_cli = np.loadtxt(out / "maps" / method / f"{a}_{b}.map", dtype=np.int64)
        np.testing.assert_array_equal(ev.maps[(method, a, b)], from_cli)
    for method in {r["method"] for r in records}:
        means = [r["direct"]["mean"] for r in records if r["method"] == method]
        assert ev.mean(method) == pytest.approx(np.mean(means), rel=1e-12)


@pytest.fixture(scope="module")
def cli_run(dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    cache = dataset.parent / "cache"
    return bfm_eval(dataset, out, cache, "--methods", METHODS, "--k", str(K)), out, cache


def test_in_process_evaluation_gives_the_maps_and_files_of_bfm_eval(dataset, cli_run, tmp_path):
    records, out, cache = cli_run
    ev = bfm.batch.evaluate(dataset, methods=METHODS, cache=cache, out=tmp_path, k=K)
    assert_same_as_cli(ev, records, out)
    assert ev.mean("bfm-nostarts") < 0.1
    # The scaled, moved copy of A is matched as A is.
    direct = {bfm.batch._key(r): r["direct"]["mean"] for r in ev.records}
    assert direct[("bfm-nostarts", "c", "b")] == pytest.approx(
        direct[("bfm-nostarts", "a", "b")], abs=1e-9
    )
    # The files of `bfm eval --out`.
    for name in ("pairs.csv", "pairs.json", "mr.png"):
        assert (tmp_path / name).is_file(), name
    written = json.loads((tmp_path / "pairs.json").read_text())["records"]
    assert [r["direct"] for r in written] == [r["direct"] for r in records]
    for method, a, b in ev.maps:
        assert (tmp_path / "maps" / method / f"{a}_{b}.map").read_text() == (
            out / "maps" / method / f"{a}_{b}.map"
        ).read_text()
    assert "bfm-init" in ev.summary and "bfm-nostarts" in ev.summary
    # A map with a negative entry is refused with the map and the entry named.
    maps = [ev.maps[bfm.batch._key(r)].copy() for r in ev.records]
    maps[1][3] = -1
    with pytest.raises(ValueError, match=r"maps\[1\]: entry 3 is -1"):
        bfm._bfm.report(ev._json, maps, os.fspath(tmp_path / "bad"), "bad")


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of two worker processes, one Dask thread and one rayon thread each
    (the machine's two cores), and its client."""
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        env={"RAYON_NUM_THREADS": "1"},
    ) as cluster, distributed.Client(cluster) as client:
        yield client


def test_a_dask_cluster_of_two_workers_gives_the_maps_of_bfm_eval(dataset, cli_run, client):
    records, out, cache = cli_run
    ev = bfm.batch.evaluate(dataset, methods=METHODS, cache=cache, client=client, k=K)
    assert_same_as_cli(ev, records, out)


def test_the_regression_pairs_over_dask_give_the_maps_and_mean_of_bfm_eval(tmp_path, client):
    """The 10 TOSCA pairs of the CI's regression check (`--pairs every:29`), against the
    output of that check (`$BFM_REGRESSION_EVAL`, with its geodesic cache
    `$BFM_REGRESSION_CACHE`) or of a `bfm eval` run here."""
    data = REPO.parent / "shared" / "data" / "TOSCA_Isometric"
    if not data.is_dir():
        pytest.skip(f"{data} not found beside the project")
    cache = os.environ.get("BFM_REGRESSION_CACHE") or REPO / "target" / "ci-geodesics"
    reference = os.environ.get("BFM_REGRESSION_EVAL")
    if reference:
        out = type(tmp_path)(reference)
        records = json.loads((out / "pairs.json").read_text())["records"]
    else:
        out = tmp_path / "cli"
        records = bfm_eval(data, out, cache, "--pairs", "every:29")
    assert len(records) == 10
    ev = bfm.batch.evaluate(data, pairs="every:29", cache=cache, client=client)
    assert_same_as_cli(ev, records, out)


def test_bad_input_fails_before_any_task(dataset, tmp_path):
    with pytest.raises(ValueError, match="bfm-fastest"):
        bfm.batch.evaluate(dataset, methods="bfm,bfm-fastest")
    with pytest.raises(ValueError, match="unknown option"):
        bfm.batch.evaluate(dataset, kk=3)
    with pytest.raises(FileNotFoundError):
        bfm.batch.evaluate(tmp_path / "nowhere")
    with pytest.raises(FileNotFoundError, match="unknown shape `d`"):
        bfm.batch.evaluate(dataset, pairs=[("a", "d")], cache=tmp_path)
    with pytest.raises(ValueError, match="every:0"):
        bfm.batch.evaluate(dataset, pairs="every:0")
