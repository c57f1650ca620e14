# Type stubs of the compiled module; the documented API is the package `bfm` (__init__.py).
from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

_Path = Union[str, PathLike]
_Csr = Tuple[np.ndarray, np.ndarray, np.ndarray]  # (data, indices, indptr)

__version__: str
OPTIONS: Sequence[Tuple[str, str]]
PRESETS: Sequence[str]
METHODS: Sequence[str]

def read_mesh(path: _Path) -> Tuple[np.ndarray, np.ndarray]: ...
def write_mesh(path: _Path, vertices: np.ndarray, faces: Optional[np.ndarray] = None) -> None: ...
def laplacian(
    vertices: np.ndarray, faces: Optional[np.ndarray] = None, kind: str = "ancws"
) -> Tuple[_Csr, _Csr, int]: ...
def spectrum(
    vertices: np.ndarray,
    faces: Optional[np.ndarray] = None,
    k: int = 100,
    kind: str = "ancws",
    seed: int = 0,
) -> Tuple[np.ndarray, np.ndarray, _Csr]: ...
def geodesic(
    vertices: np.ndarray,
    faces: Optional[np.ndarray] = None,
    sources: Sequence[int] = ...,
    method: str = "fmm",
) -> np.ndarray: ...
def hks(
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    mass: np.ndarray,
    n_times: int = 16,
    normalize: bool = True,
) -> np.ndarray: ...
def keypoints(
    vertices: np.ndarray,
    faces: Optional[np.ndarray],
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    mass: np.ndarray,
    count: int = 6,
    position: float = 0.3,
    field: Optional[np.ndarray] = None,
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]: ...
def wks(
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    mass: np.ndarray,
    n_energies: int = 100,
    variance: float = 7.0,
    normalize: bool = True,
) -> np.ndarray: ...
def fmap(
    basis_a: Tuple[np.ndarray, np.ndarray, np.ndarray],
    basis_b: Tuple[np.ndarray, np.ndarray, np.ndarray],
    descr_a: np.ndarray,
    descr_b: np.ndarray,
    k: int = 30,
    w_descr: float = 1.0,
    w_lap: float = 0.1,
    w_dcomm: float = 1.0,
    w_orient: float = 0.1,
    meshes: Optional[Tuple[Tuple[np.ndarray, np.ndarray], Tuple[np.ndarray, np.ndarray]]] = None,
) -> np.ndarray: ...
def point_map(
    evecs_a: np.ndarray, evecs_b: np.ndarray, fmap_ba: np.ndarray, method: str = "nn"
) -> np.ndarray: ...
def zoomout(
    basis_a: Tuple[np.ndarray, np.ndarray, np.ndarray],
    basis_b: Tuple[np.ndarray, np.ndarray, np.ndarray],
    fmap_ba: np.ndarray,
    k_final: int,
    step: int = 1,
    method: str = "nn",
) -> Tuple[np.ndarray, np.ndarray]: ...
def config_text(preset: str = "default", **options: Any) -> str: ...
def match(
    vertices_a: np.ndarray,
    faces_a: Optional[np.ndarray],
    vertices_b: np.ndarray,
    faces_b: Optional[np.ndarray],
    preset: str = "default",
    full: bool = False,
    **options: Any,
) -> Any: ...
def pose_pair(
    vertices: int = 5000, seed: int = 1
) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
def icosphere(subdivisions: int = 3) -> Tuple[np.ndarray, np.ndarray]: ...
def grid(n: int) -> Tuple[np.ndarray, np.ndarray]: ...
def dataset_pairs(dataset: _Path, selection: str = "all") -> list[Tuple[str, str]]: ...
def evaluate_pairs(
    dataset: _Path,
    pairs: Sequence[Tuple[str, str]],
    methods: Sequence[str],
    cache: Optional[_Path] = None,
    as_clouds: bool = False,
    preset: str = "default",
    **options: Any,
) -> Tuple[str, list[np.ndarray]]: ...
def report(
    records_json: str,
    maps: Optional[Sequence[np.ndarray]] = None,
    out: Optional[_Path] = None,
    title: str = "evaluation",
) -> str: ...

class PreparedShape:
    @property
    def n_vertices(self) -> int: ...
    @property
    def eigenvalues(self) -> np.ndarray: ...

class Matcher:
    def __init__(self, preset: str = "default", **options: Any) -> None: ...
    def prepare(self, vertices: np.ndarray, faces: Optional[np.ndarray] = None) -> PreparedShape: ...
    def match(self, a: PreparedShape, b: PreparedShape, full: bool = False) -> Any: ...
