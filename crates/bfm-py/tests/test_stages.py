"""The stages one at a time, against scipy and analytic values."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spl

import bfm


def test_laplacian_is_symmetric_with_zero_row_sums_and_area_mass(sphere):
    v, f = sphere
    w, m = bfm.laplacian(v, f)
    assert sp.isspmatrix_csr(w) and w.shape == (len(v), len(v))
    assert abs(w - w.T).max() < 1e-12
    assert np.abs(np.asarray(w.sum(axis=1))).max() < 1e-10
    d = m.diagonal()
    assert (d > 0).all() and abs(m - sp.diags(d)).max() == 0
    assert d.sum() == pytest.approx(4 * np.pi, rel=0.02)  # the unit sphere's area


def test_spectrum_matches_scipy_eigsh(sphere):
    v, f = sphere
    k = 16  # the spherical harmonics of degree 0 to 3: complete eigenspaces
    evals, evecs, m = bfm.spectrum(v, f, k=k)
    w, _ = bfm.laplacian(v, f)
    ref_vals, ref_vecs = spl.eigsh(w.tocsc(), k=k, M=m.tocsc(), sigma=-1e-3, which="LM")
    order = np.argsort(ref_vals)
    ref_vals, ref_vecs = ref_vals[order], ref_vecs[:, order]
    np.testing.assert_allclose(evals[1:], ref_vals[1:], rtol=1e-7)
    assert abs(evals[0]) < 1e-8
    # Same subspace: bfm's eigenvectors are M-orthonormal combinations of scipy's.
    gram = evecs.T @ (m @ evecs)
    np.testing.assert_allclose(gram, np.eye(k), atol=1e-8)
    coeffs = ref_vecs.T @ (m @ evecs)
    residual = evecs - ref_vecs @ coeffs
    assert np.sqrt((residual * (m @ residual)).sum(axis=0)).max() < 1e-6
    # Degree-l harmonics have eigenvalue about l(l+1) on the unit sphere.
    np.testing.assert_allclose(evals[1:4], 2.0, rtol=0.02)


def test_geodesics_on_a_flat_grid_are_euclidean():
    v, f = bfm.grid(20)
    source = 0  # the corner (0, 0)
    exact = np.linalg.norm(v - v[source], axis=1)
    for method, tolerance in [("fmm", 0.02), ("heat", 0.05)]:
        d = bfm.geodesic(v, f, sources=source, method=method)
        assert d.shape == (len(v),)
        assert np.abs(d - exact).max() < tolerance, method
    # Dijkstra along edges is an upper bound.
    assert (bfm.geodesic(v, f, sources=source, method="dijkstra") >= exact - 1e-12).all()
    rows = bfm.geodesic(v, f, sources=[0, 5, 7])
    assert rows.shape == (3, len(v))
    np.testing.assert_array_equal(rows[0], bfm.geodesic(v, f, sources=0))


def test_hks_and_wks_do_not_change_under_scaling(sphere):
    v, f = sphere
    descriptors = []
    for scale in [1.0, 7.5]:
        evals, evecs, m = bfm.spectrum(v * scale, f, k=20)
        descriptors.append((bfm.hks(evals, evecs, m), bfm.wks(evals, evecs, m.diagonal())))
    (h1, w1), (h2, w2) = descriptors
    assert h1.shape == (len(v), 16) and w1.shape == (len(v), 100)
    np.testing.assert_allclose(h1, h2, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(w1, w2, rtol=1e-6, atol=1e-9)


def test_keypoints_of_a_given_field_are_its_most_persistent_maxima():
    v, f = bfm.grid(20)
    basis = bfm.spectrum(v, f, k=10)
    # Two bumps: the higher at (0.25, 0.25), the lower at (0.75, 0.75).
    bump = lambda c, h: h * np.exp(-((v[:, :2] - c) ** 2).sum(axis=1) / 0.02)
    field = bump((0.25, 0.25), 2.0) + bump((0.75, 0.75), 1.0)
    vertices, persistence, value = bfm.keypoints(v, f, basis, count=5, field=field)
    at = lambda x, y: round(20 * x) + 21 * round(20 * y)
    assert vertices.tolist() == [at(0.25, 0.25), at(0.75, 0.75)]
    assert value == pytest.approx(field[vertices])
    assert persistence[0] == pytest.approx(field.max() - field.min())
    assert persistence[1] == pytest.approx(field[vertices[1]] - field[at(0.5, 0.5)], rel=0.05)


def test_hks_keypoints_are_distinct_and_do_not_change_under_scaling(pose_pair):
    va, fa, _, _, _ = pose_pair
    found = [
        bfm.keypoints(s * va, fa, bfm.spectrum(s * va, fa, k=30), count=6)[0] for s in (1.0, 40.0)
    ]
    # The figure's five extremities (head, hands, feet): the field has no other maxima.
    assert len(set(found[0].tolist())) == len(found[0]) == 5
    np.testing.assert_array_equal(found[0], found[1])
    with pytest.raises(ValueError, match="position"):
        bfm.keypoints(va, fa, bfm.spectrum(va, fa, k=30), position=1.5)
    with pytest.raises(ValueError, match="field"):
        bfm.keypoints(va, fa, bfm.spectrum(va, fa, k=30), field=np.zeros(3))


def test_the_functional_map_of_a_shape_to_itself_is_the_identity(sphere):
    v, f = sphere
    basis = bfm.spectrum(v, f, k=20)
    evals, evecs, m = basis
    d = bfm.wks(*basis)[:, ::10]
    c = bfm.fmap(basis, basis, d, d, k=10, meshes=((v, f), (v, f)))
    assert c.shape == (10, 10)
    # Eigenspaces of the sphere are degenerate: C is block-diagonal and orthogonal.
    np.testing.assert_allclose(c.T @ c, np.eye(10), atol=0.05)
    assert abs(c[0, 0]) > 0.99 and np.abs(c[1:4, 4:]).max() < 0.05
    with pytest.raises(ValueError, match="w_lap"):
        bfm.fmap(basis, basis, d, d, k=10, w_lap=-1.0)


@pytest.mark.parametrize("method", ["nn", "balanced", "exact"])
def test_the_identity_map_between_a_shape_and_itself(sphere, method):
    v, f = sphere
    _, evecs, _ = bfm.spectrum(v, f, k=30)
    t = bfm.point_map(evecs, evecs, np.eye(30), method=method)
    assert t.dtype == np.int64 and t.shape == (len(v),)
    assert (t == np.arange(len(v))).mean() > 0.99


def test_zoomout_keeps_the_identity(sphere):
    v, f = sphere
    basis = bfm.spectrum(v, f, k=30)
    c, t = bfm.zoomout(basis, basis, np.eye(10), k_final=30, step=5)
    assert c.shape == (30, 30)
    assert (t == np.arange(len(v))).mean() > 0.99


def test_input_types_and_layouts_give_the_same_result(sphere):
    trimesh = pytest.importorskip("trimesh")
    v, f = sphere
    ref_vals, ref_vecs, _ = bfm.spectrum(v, f, k=8)
    mesh = trimesh.Trimesh(v, f, process=False)
    variants = {
        "float32/int32": (v.astype(np.float32), f.astype(np.int32)),
        "Fortran order": (np.asfortranarray(v), np.asfortranarray(f)),
        "trimesh": (mesh.vertices, mesh.faces),
        "lists": (v.tolist(), f.tolist()),
    }
    for name, (vv, ff) in variants.items():
        vals, vecs, _ = bfm.spectrum(vv, ff, k=8)
        tol = 1e-5 if name == "float32/int32" else 1e-12
        np.testing.assert_allclose(vals, ref_vals, rtol=tol, atol=tol, err_msg=name)


def test_bad_input_raises_value_error(sphere):
    v, f = sphere
    nan = v.copy()
    nan[3, 1] = np.nan
    out_of_range = f.copy()
    out_of_range[0, 0] = len(v)
    negative = f.copy()
    negative[1, 2] = -1
    cases = {
        "NaN": (nan, f),
        "out-of-range face": (v, out_of_range),
        "negative index": (v, negative),
        "wrong shape": (v[:, :2], f),
        "float faces": (v, f.astype(np.float64)),
    }
    for name, (vv, ff) in cases.items():
        with pytest.raises(ValueError):
            bfm.spectrum(vv, ff, k=8)
    with pytest.raises(ValueError, match="k = 1000"):
        bfm.spectrum(v, f, k=1000)
    with pytest.raises(ValueError, match="not a vertex"):
        bfm.geodesic(v, f, sources=len(v))
    with pytest.raises(ValueError, match="laplacian"):
        bfm.laplacian(v, f, kind="fem")
    with pytest.raises(ValueError):
        bfm.point_map(np.ones((5, 3)), np.ones((6, 4)), np.eye(2))
