"""bfm: non-rigid 3D shape correspondence with balanced functional maps.

numpy arrays in and out. Vertices are ``(n, 3)`` float arrays (float64 or float32, any
memory layout), faces ``(m, 3)`` integer arrays of 0-based vertex indices; ``faces=None``
(or an empty array) makes the shape a point cloud. Point maps are int64 arrays: ``t[i]`` is
the vertex of B matched to vertex ``i`` of A. Every call releases the GIL while it
computes, so Python threads match pairs in parallel. Bad input raises ``ValueError``
with bfm's message.

>>> import bfm
>>> va, fa = bfm.read_mesh("cat0.off")                       # doctest: +SKIP
>>> vb, fb = bfm.read_mesh("cat1.off")                       # doctest: +SKIP
>>> t = bfm.match(va, fa, vb, fb)                            # doctest: +SKIP

The stages one at a time (a pyFM user can swap any of them)::

    evals_a, evecs_a, mass_a = bfm.spectrum(va, fa, k=50)
    evals_b, evecs_b, mass_b = bfm.spectrum(vb, fb, k=50)
    d = bfm.wks(evals_a, evecs_a, mass_a)                     # (n_a, 100)
    t = bfm.point_map(evecs_a[:, :20], evecs_b[:, :20], fmap_ba)
    fmap_ba, t = bfm.zoomout((evals_a, evecs_a, mass_a), (evals_b, evecs_b, mass_b),
                             fmap_ba, k_final=50)

Many pairs over shapes prepared once: ``m = bfm.Matcher(); a = m.prepare(va, fa)``,
then ``m.match(a, b)``.
"""

from __future__ import annotations

from typing import Optional, Sequence, Tuple, Union

import numpy as np
import scipy.sparse as sp

from . import _bfm
from ._bfm import Matcher, PreparedShape, grid, icosphere, pose_pair, read_mesh, write_mesh

__all__ = [
    "Matcher",
    "OPTIONS",
    "PRESETS",
    "PreparedShape",
    "batch",
    "config_text",
    "fmap",
    "geodesic",
    "grid",
    "hks",
    "icosphere",
    "keypoints",
    "laplacian",
    "match",
    "point_map",
    "pose_pair",
    "read_mesh",
    "spectrum",
    "wks",
    "write_mesh",
    "zoomout",
]

__version__: str = _bfm.__version__

#: Names of the presets ``match`` and ``Matcher`` take (``preset=``).
PRESETS: Tuple[str, ...] = tuple(_bfm.PRESETS)

#: The keyword options of ``match`` and ``Matcher``: name → the configuration key it sets
#: (``bfm match``'s flags with ``_`` for ``-``; ``config`` a TOML file applied first).
OPTIONS: dict = dict(_bfm.OPTIONS)

ArrayLike = Union[np.ndarray, Sequence]
Basis = Tuple[np.ndarray, np.ndarray, Union[np.ndarray, sp.spmatrix]]


def _array(x):
    """``x`` itself when it is a numpy array (subclasses such as trimesh's
    ``TrackedArray`` included, read in place), else ``np.asarray(x)``."""
    return x if isinstance(x, np.ndarray) else np.asarray(x)


def _faces(faces):
    return None if faces is None else _array(faces)


def _csr(parts, n: int) -> sp.csr_matrix:
    data, indices, indptr = parts
    return sp.csr_matrix((data, indices, indptr), shape=(n, n))


def _mass_vector(mass) -> np.ndarray:
    """Vertex masses ``M 1`` of a mass matrix (scipy sparse, as ``spectrum`` returns it)
    or of a vector of vertex areas."""
    if sp.issparse(mass):
        return np.asarray(mass.sum(axis=1), dtype=np.float64).ravel()
    return np.ascontiguousarray(_array(mass), dtype=np.float64).ravel()


def _basis(b: Basis):
    """``(eigenvalues, eigenvectors, mass)`` as the compiled module takes them."""
    values, vectors, mass = b
    return np.ascontiguousarray(values, dtype=np.float64), _array(vectors), _mass_vector(mass)


def laplacian(
    vertices: ArrayLike, faces: Optional[ArrayLike] = None, kind: str = "ancws"
) -> Tuple[sp.csr_matrix, sp.csr_matrix]:
    """The Laplace–Beltrami operator ``(W, M)``, both ``(n, n)`` scipy CSR matrices.

    ``W`` is the symmetric positive semi-definite stiffness matrix (zero row sums), ``M``
    the mass matrix (diagonal, lumped). ``kind``: ``"cws"`` (cotangent weights, identity
    mass as in the paper's CWS), ``"ancws"`` (cotangent weights, area mass),
    ``"intrinsic"`` (intrinsic Delaunay) or ``"robust"`` (tufted cover, any triangle soup).
    A point cloud (``faces=None``) always gets the point-cloud Laplacian.
    """
    w, m, n = _bfm.laplacian(_array(vertices), _faces(faces), kind)
    return _csr(w, n), _csr(m, n)


def spectrum(
    vertices: ArrayLike,
    faces: Optional[ArrayLike] = None,
    k: int = 100,
    kind: str = "ancws",
    seed: int = 0,
) -> Tuple[np.ndarray, np.ndarray, sp.csr_matrix]:
    """The first ``k`` eigenpairs of ``W φ = λ M φ``.

    Returns ``(eigenvalues (k,), eigenvectors (n, k), M (n, n) CSR)``: eigenvalues
    ascending, eigenvectors ``M``-orthonormal with a deterministic sign (each one's entry
    of largest magnitude is positive).
    """
    values, vectors, mass = _bfm.spectrum(_array(vertices), _faces(faces), k, kind, seed)
    return values, vectors, _csr(mass, vectors.shape[0])


def geodesic(
    vertices: ArrayLike,
    faces: Optional[ArrayLike] = None,
    sources: Union[int, Sequence[int]] = 0,
    method: str = "fmm",
) -> np.ndarray:
    """Geodesic distances: ``(n,)`` from one source vertex, ``(len(sources), n)`` from
    each of several (rows computed in parallel).

    ``method``: ``"fmm"`` (fast marching, the default), ``"heat"`` (the heat method) or
    ``"dijkstra"`` (along edges). On a point cloud, over its local triangulations.
    """
    single = np.ndim(sources) == 0
    rows = _bfm.geodesic(
        _array(vertices),
        _faces(faces),
        [int(s) for s in np.atleast_1d(sources)],
        method,
    )
    return rows[0] if single else rows


def hks(
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    mass,
    n_times: int = 16,
    normalize: bool = True,
) -> np.ndarray:
    """The heat kernel signature ``(n, n_times)`` of a basis, at log-spaced times.

    ``mass``: the mass matrix (as ``spectrum`` returns it) or the vertex areas. With
    ``normalize`` every column is scaled by the area over the heat trace, which makes the
    descriptor invariant under uniform scaling.
    """
    return _bfm.hks(
        np.ascontiguousarray(eigenvalues, dtype=np.float64),
        _array(eigenvectors),
        _mass_vector(mass),
        n_times,
        normalize,
    )


def wks(
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    mass,
    n_energies: int = 100,
    variance: float = 7.0,
    normalize: bool = True,
) -> np.ndarray:
    """The wave kernel signature ``(n, n_energies)`` of a basis (pyFM's ``n_descr`` and
    ``scaled=True`` without ``normalize``; ``normalize`` multiplies by the area)."""
    return _bfm.wks(
        np.ascontiguousarray(eigenvalues, dtype=np.float64),
        _array(eigenvectors),
        _mass_vector(mass),
        n_energies,
        variance,
        normalize,
    )


def keypoints(
    vertices: ArrayLike,
    faces: Optional[ArrayLike],
    basis: Basis,
    count: int = 6,
    position: float = 0.3,
    field: Optional[ArrayLike] = None,
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Persistence-based keypoints: the ``count`` most persistent maxima of a scalar field
    over the mesh's edge graph (fewer when the field has fewer maxima).

    ``basis``: ``(evals, evecs, mass)`` of the shape, as ``spectrum`` returns it. The field
    is ``field`` (one value per vertex) if given, else the normalized heat kernel signature
    at fraction ``position`` (log scale) of the diffusion-time range ``[4 ln 10 / λ_max,
    4 ln 10 / λ_1]``, which picks out extremities (limbs, head, tail) and does not change
    under a uniform scaling of the shape. Returns ``(vertices, persistence, value)``, most
    persistent first: int64 vertex indices, each maximum's persistence (for the maximum of
    a connected component, the field's range over it) and the field's value there.
    """
    evals, evecs, mass = _basis(basis)
    return _bfm.keypoints(
        _array(vertices),
        _faces(faces),
        evals,
        evecs,
        mass,
        count,
        position,
        None if field is None else np.ascontiguousarray(field, dtype=np.float64),
    )


def fmap(
    basis_a: Basis,
    basis_b: Basis,
    descr_a: np.ndarray,
    descr_b: np.ndarray,
    k: int = 30,
    w_descr: float = 1.0,
    w_lap: float = 0.1,
    w_dcomm: float = 1.0,
    w_orient: float = 0.1,
    meshes=None,
) -> np.ndarray:
    """The functional map ``fmap_ba`` (``k × k``, coefficients on B to coefficients on A)
    minimizing the pipeline's energy.

    Terms: descriptor preservation of the corresponding columns of ``descr_a`` ``(n_a, d)``
    and ``descr_b`` ``(n_b, d)`` (taken as given; the pipeline scales each column to unit
    norm), Laplacian commutativity, descriptor commutativity and, when ``meshes`` is
    ``((Va, Fa), (Vb, Fb))``, the orientation-preserving term; each weight 0 turns its term
    off. ``basis_a``, ``basis_b``: ``spectrum``'s triples with at least ``k`` eigenpairs.
    """

    def mesh(m):
        v, f = m
        return _array(v), _array(f)

    return _bfm.fmap(
        _basis(basis_a),
        _basis(basis_b),
        _array(descr_a),
        _array(descr_b),
        k,
        w_descr,
        w_lap,
        w_dcomm,
        w_orient,
        None if meshes is None else (mesh(meshes[0]), mesh(meshes[1])),
    )


def point_map(
    evecs_a: np.ndarray, evecs_b: np.ndarray, fmap_ba: np.ndarray, method: str = "nn"
) -> np.ndarray:
    """The point map A → B induced by a functional map.

    ``evecs_a`` ``(n_a, k_a)``, ``evecs_b`` ``(n_b, k_b)``; ``fmap_ba`` ``(k_a, k_b)`` sends
    coefficients on B to coefficients on A (pyFM's ``FM_21``). Returns ``(n_a,)`` int64:
    for each vertex of A, a vertex of B. ``method``: ``"nn"`` (nearest neighbour in the
    spectral embedding), ``"balanced"`` (the balanced map of BFM) or ``"exact"`` (an
    optimal one-to-one assignment).
    """
    return _bfm.point_map(_array(evecs_a), _array(evecs_b), _array(fmap_ba), method)


def zoomout(
    basis_a: Basis,
    basis_b: Basis,
    fmap_ba: np.ndarray,
    k_final: int,
    step: int = 1,
    method: str = "nn",
) -> Tuple[np.ndarray, np.ndarray]:
    """ZoomOut: grows ``fmap_ba`` (``k × k``, coefficients on B to A) by ``step`` functions
    an iteration up to ``k_final × k_final``, re-estimating the point map each time.

    ``basis_a``, ``basis_b``: ``(eigenvalues, eigenvectors, mass)`` as ``spectrum``
    returns them, with at least ``k_final`` eigenpairs. Returns ``(fmap_ba, map A → B)``.
    """
    return _bfm.zoomout(
        _basis(basis_a), _basis(basis_b), _array(fmap_ba), k_final, step, method
    )


def config_text(preset: str = "default", **options) -> str:
    """The options of ``preset`` with ``options`` on top (see ``OPTIONS``; ``config=`` a
    TOML file) as a complete TOML file: what ``bfm match --print-config`` prints, and what
    ``config=`` of ``match`` and ``Matcher`` reads back. Every key: docs/options.md.
    """
    return _bfm.config_text(preset, **options)


def match(
    vertices_a: ArrayLike,
    faces_a: Optional[ArrayLike],
    vertices_b: ArrayLike,
    faces_b: Optional[ArrayLike],
    preset: str = "default",
    full: bool = False,
    **options,
):
    """Matches A to B fully automatically (spectra, descriptors, functional map with the
    orientation term, start search, point map, ZoomOut, extrinsic alignment).

    Returns the point map ``(n_a,)`` int64 (for each vertex of A, a vertex of B), or with
    ``full=True`` a dict with ``map``, ``initial_map``, ``fmap``, ``orientation_agreement``,
    ``coverage``, ``collapsed``, ``many_to_one``, ``start`` and ``timings``. ``preset``:
    one of ``PRESETS`` (``"extrinsic"`` for animals of different species); ``options``:
    see ``OPTIONS`` (``config=PATH``: a TOML file of any options, as ``bfm match --config``
    reads and ``config_text`` writes). A uniform scale, translation or rigid motion of either shape leaves
    the map unchanged.
    """
    return _bfm.match(
        _array(vertices_a),
        _faces(faces_a),
        _array(vertices_b),
        _faces(faces_b),
        preset,
        full,
        **options,
    )
from . import batch  # noqa: E402  (after the names it may use)
