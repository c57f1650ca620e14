"""Mesh and point-cloud files: round trips and errors."""

import numpy as np
import pytest

import bfm


@pytest.mark.parametrize("ext", ["off", "ply", "obj"])
def test_mesh_files_round_trip(tmp_path, sphere, ext):
    v, f = sphere
    path = tmp_path / f"sphere.{ext}"
    bfm.write_mesh(path, v, f)
    v2, f2 = bfm.read_mesh(path)
    assert v2.dtype == np.float64 and f2.dtype == np.int64
    np.testing.assert_array_equal(f2, f)
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-6)


def test_point_clouds_have_no_faces(tmp_path, sphere):
    v, _ = sphere
    path = tmp_path / "cloud.ply"
    bfm.write_mesh(path, v)
    v2, f2 = bfm.read_mesh(path)
    assert f2.shape == (0, 3)
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-6)


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        bfm.read_mesh(tmp_path / "nothing.off")


def test_a_malformed_file_names_the_file(tmp_path):
    path = tmp_path / "broken.off"
    path.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(ValueError, match="broken.off"):
        bfm.read_mesh(path)
