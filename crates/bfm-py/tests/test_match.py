"""The end-to-end matcher: accuracy, the CLI's map, prepared shapes, threads, errors."""

import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import bfm
from conftest import cli, mean_geodesic_error


def test_match_finds_the_ground_truth_of_the_pose_pair(pose_pair):
    va, fa, vb, fb, truth = pose_pair
    t = bfm.match(va, fa, vb, fb)
    assert t.dtype == np.int64 and t.shape == (len(va),)
    assert t.min() >= 0 and t.max() < len(vb)
    assert mean_geodesic_error(vb, fb, truth, t) < 0.05


def test_full_results_and_presets(pose_pair):
    va, fa, vb, fb, _ = pose_pair
    r = bfm.match(va, fa, vb, fb, preset="init", full=True, k=40)
    assert set(r) >= {"map", "fmap", "initial_map", "orientation_agreement", "timings"}
    assert r["fmap"].shape[0] == r["fmap"].shape[1]
    assert "spectra" in r["timings"]
    with pytest.raises(ValueError, match="preset"):
        bfm.match(va, fa, vb, fb, preset="fastest")
    with pytest.raises(ValueError, match="unknown option"):
        bfm.match(va, fa, vb, fb, kk=3)
    with pytest.raises(ValueError, match="recovery"):
        bfm.match(va, fa, vb, fb, recovery="hungarian")
    # A landmark index that is no vertex is a ValueError, not a crash.
    with pytest.raises(ValueError, match="landmarks"):
        bfm.match(va, fa, vb, fb, preset="init", landmarks=[(-1, 0)])


def test_a_config_file_gives_the_options_it_prints(tmp_path, pose_pair):
    va, fa, vb, fb, _ = pose_pair
    text = bfm.config_text(preset="init", k=40)
    assert 'kind = "none"' in text and "k = 40" in text
    config = tmp_path / "init40.toml"
    config.write_text(text)
    direct = bfm.match(va, fa, vb, fb, preset="init", k=40)
    np.testing.assert_array_equal(bfm.match(va, fa, vb, fb, config=config), direct)
    # The keyword options go on top of the file, as flags go on top of --config.
    assert "k = 30" in bfm.config_text(config=str(config), k=30)
    # The CLI reads the same file to the same map.
    a, b, out = tmp_path / "a.off", tmp_path / "b.off", tmp_path / "a_b.map"
    bfm.write_mesh(a, va, fa)
    bfm.write_mesh(b, vb, fb)
    cmd = [str(cli()), "match", str(a), str(b), "--config", str(config), "--out", str(out)]
    subprocess.run(cmd + ["--quiet"], check=True)
    (va2, fa2), (vb2, fb2) = bfm.read_mesh(a), bfm.read_mesh(b)
    from_cli = np.loadtxt(out, dtype=np.int64)
    np.testing.assert_array_equal(bfm.match(va2, fa2, vb2, fb2, config=config), from_cli)
    bad = tmp_path / "bad.toml"
    bad.write_text("[search]\nkept = 3\n")
    with pytest.raises(ValueError, match="kept"):
        bfm.match(va, fa, vb, fb, config=bad)


def test_keywords_are_the_flags_of_bfm_match():
    # Every option of the command line by the same name, and the same options result.
    assert set(bfm.OPTIONS) >= {"config", "k", "sign_starts", "start_rank", "final_below"}
    kwargs = dict(sign_starts=4, start_rank="energy", descriptors=["wks", "hks"],
                  final_below=0.5, repair=False, refine_samples=0, cloud_neighbors=12)
    flags = ["--sign-starts", "4", "--start-rank", "energy", "--descriptors", "wks,hks",
             "--final-below", "0.5", "--repair", "off", "--refine-samples", "0",
             "--cloud-neighbors", "12"]
    printed = subprocess.run([str(cli()), "match", "--print-config"] + flags, check=True,
                             capture_output=True, text=True).stdout
    assert bfm.config_text(**kwargs) == printed
    with pytest.raises(ValueError, match="option sign_starts: `search.sign_starts`"):
        bfm.config_text(sign_starts="many")
    with pytest.raises(ValueError, match="not an option value"):
        bfm.config_text(k={"a": 1})


def test_the_cli_and_python_give_the_same_map(tmp_path, pose_pair):
    va, fa, vb, fb, _ = pose_pair
    a, b, out = tmp_path / "a.off", tmp_path / "b.off", tmp_path / "a_b.map"
    bfm.write_mesh(a, va, fa)
    bfm.write_mesh(b, vb, fb)
    subprocess.run([str(cli()), "match", str(a), str(b), "--out", str(out), "--quiet"], check=True)
    from_cli = np.loadtxt(out, dtype=np.int64)
    (va2, fa2), (vb2, fb2) = bfm.read_mesh(a), bfm.read_mesh(b)
    np.testing.assert_array_equal(bfm.match(va2, fa2, vb2, fb2), from_cli)


def test_prepared_shapes_give_the_maps_of_match(pose_pair):
    va, fa, vb, fb, _ = pose_pair
    m = bfm.Matcher(k=60)
    a, b = m.prepare(va, fa), m.prepare(vb, fb)
    assert a.n_vertices == len(va) and len(a.eigenvalues) == 60
    np.testing.assert_array_equal(m.match(a, b), bfm.match(va, fa, vb, fb, k=60))
    other = bfm.Matcher(k=50)
    with pytest.raises(ValueError, match="other options"):
        other.match(a, b)


def test_four_pairs_from_four_threads_give_the_sequential_maps():
    pairs = [bfm.pose_pair(vertices=1000, seed=s) for s in range(1, 5)]

    def run(p):
        va, fa, vb, fb, _ = p
        return bfm.match(va, fa, vb, fb, k=40)

    sequential = [run(p) for p in pairs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(run, pairs))
    for s, t in zip(sequential, threaded):
        np.testing.assert_array_equal(s, t)


def test_point_clouds_match_too(pose_pair):
    va, _, vb, fb, truth = pose_pair
    t = bfm.match(va, None, vb, fb)
    assert t.shape == (len(va),)
    assert mean_geodesic_error(vb, fb, truth, t) < 0.1
