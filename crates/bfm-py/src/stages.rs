//! The pipeline's stages one at a time: mesh files, Laplacians, spectra, geodesic
//! distances, descriptors, point maps and ZoomOut. Every computation runs with the GIL
//! released.

use std::path::PathBuf;

use bfm_descriptors::{detect_keypoints, Hks, KeypointField, KeypointParams, ShapeContext, Wks};
use bfm_geodesic::{
    distance_rows_as, Dijkstra, DistanceMatrix, DistanceSolver, FastMarching, GeodesicError,
    Source, DEFAULT_MEMORY_LIMIT,
};
use bfm_laplace::{CloudNeighbors, Mass};
use bfm_mesh::{Shape, TriMesh};
use bfm_pipeline::{
    fmap_energy, minimize, EnergyWeights, LaplacianKind, MatchOptions, Recovery, RecoveryKind,
    Surface,
};
use bfm_refine::ZoomOut;
use bfm_spectral::{Eigensolver, ShiftInvertLanczos, SpectralBasis};
use ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;

use crate::arrays::{
    csr_parts, index_array, indices, map_array, mass_parts, shape, value_error, vector,
    vector_array, CsrParts, Matrix,
};
use crate::shapes::mesh_arrays;

/// `(vertices (n, 3), faces (m, 3))`.
pub type MeshArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>);
/// `(eigenvalues (k,), eigenvectors (n, k), mass)`.
type Eigenpairs<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    CsrParts<'py>,
);
/// `(functional map, point map)`.
type Refined<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// Reads a mesh (OFF, PLY, OBJ) or a point cloud (such a file without faces, `.xyz`,
/// `.pts`, an `n × 3` `.npy`): `(vertices (n, 3) float64, faces (m, 3) int64)`, with no
/// faces (`m = 0`) for a cloud.
#[pyfunction]
pub fn read_mesh<'py>(py: Python<'py>, path: PathBuf) -> PyResult<MeshArrays<'py>> {
    if !path.exists() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{}: no such file",
            path.display()
        )));
    }
    let shape = py
        .detach(|| bfm_io::read_shape(&path))
        .map_err(value_error)?;
    let faces: &[[u32; 3]] = match &shape {
        Shape::Mesh(mesh) => mesh.faces(),
        Shape::Cloud(_) => &[],
    };
    Ok(mesh_arrays(py, shape.vertices(), faces))
}

/// Writes a mesh, or a point cloud when `faces` is `None` or empty, in the format of the
/// path's extension.
#[pyfunction]
#[pyo3(signature = (path, vertices, faces=None))]
pub fn write_mesh(
    py: Python<'_>,
    path: PathBuf,
    vertices: &Bound<'_, PyAny>,
    faces: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let shape = shape(vertices, faces)?;
    py.detach(|| bfm_io::write_shape(&path, &shape))
        .map_err(value_error)
}

/// The shape of `(vertices, faces)` as the single-shape stages see it.
fn surface(vertices: &Bound<'_, PyAny>, faces: Option<&Bound<'_, PyAny>>) -> PyResult<Surface> {
    let shape = shape(vertices, faces)?;
    Surface::new(shape, CloudNeighbors::DEFAULT_ADAPTIVE)
        .map_err(|e| value_error(format!("point-cloud triangulation: {e}")))
}

fn laplacian_kind(kind: &str) -> PyResult<LaplacianKind> {
    kind.parse::<LaplacianKind>().map_err(value_error)
}

/// The Laplace–Beltrami operator `(W, M)` as CSR parts, and the vertex count.
#[pyfunction]
#[pyo3(signature = (vertices, faces=None, kind="ancws"))]
pub fn laplacian<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: Option<&Bound<'py, PyAny>>,
    kind: &str,
) -> PyResult<(CsrParts<'py>, CsrParts<'py>, usize)> {
    let kind = laplacian_kind(kind)?;
    let surface = surface(vertices, faces)?;
    let operator = py
        .detach(|| surface.operator(kind))
        .map_err(|e| value_error(format!("Laplace–Beltrami operator: {e}")))?;
    let n = operator.n();
    Ok((
        csr_parts(py, operator.stiffness),
        mass_parts(py, operator.mass),
        n,
    ))
}

/// The first `k` eigenpairs: `(eigenvalues (k,), eigenvectors (n, k), mass as CSR parts)`.
#[pyfunction]
#[pyo3(signature = (vertices, faces=None, k=100, kind="ancws", seed=0))]
pub fn spectrum<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: Option<&Bound<'py, PyAny>>,
    k: usize,
    kind: &str,
    seed: u64,
) -> PyResult<Eigenpairs<'py>> {
    let kind = laplacian_kind(kind)?;
    let surface = surface(vertices, faces)?;
    let n = surface.mesh.n_vertices();
    if k == 0 || k >= n {
        return Err(value_error(format!(
            "k = {k}: ask for at least 1 eigenpair and fewer than the shape's {n} vertices"
        )));
    }
    let basis = py
        .detach(|| {
            let operator = surface
                .operator(kind)
                .map_err(|e| format!("Laplace–Beltrami operator: {e}"))?;
            ShiftInvertLanczos {
                seed,
                ..Default::default()
            }
            .solve(&operator, k)
            .map_err(|e| format!("eigenpairs: {e}"))
        })
        .map_err(value_error)?;
    let (values, vectors, mass) = basis.into_parts();
    Ok((
        vector_array(py, values),
        vectors.into_pyarray(py),
        mass_parts(py, mass),
    ))
}

/// Geodesic distances from each source vertex: `(len(sources), n)`, rows in parallel.
#[pyfunction]
#[pyo3(signature = (vertices, faces=None, sources=vec![0], method="fmm"))]
pub fn geodesic<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: Option<&Bound<'py, PyAny>>,
    sources: Vec<i64>,
    method: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if !["fmm", "heat", "dijkstra"].contains(&method) {
        return Err(value_error(format!(
            "method {method:?}: expected fmm, heat or dijkstra"
        )));
    }
    let surface = surface(vertices, faces)?;
    let sources = indices(&sources, surface.mesh.n_vertices(), "sources")?;
    let rows = py
        .detach(|| match method {
            "fmm" => rows(&FastMarching::from_mesh(&surface.mesh)?, &sources),
            "heat" => rows(&surface.heat_method()?, &sources),
            _ => rows(&Dijkstra::from_mesh(&surface.mesh)?, &sources),
        })
        .map_err(|e| value_error(format!("geodesic distances: {e}")))?;
    Ok(rows.into_pyarray(py))
}

/// One row of distances per source (`f64`), computed in parallel.
fn rows<S: DistanceSolver>(solver: &S, sources: &[usize]) -> Result<Array2<f64>, GeodesicError> {
    let sources: Vec<Source> = sources.iter().map(|&s| Source::vertex(s)).collect();
    let rows: DistanceMatrix<f64> = distance_rows_as(solver, &sources, DEFAULT_MEMORY_LIMIT)?;
    let shape = (rows.rows(), rows.cols());
    Ok(Array2::from_shape_vec(shape, rows.into_vec()).expect("rows × cols distances"))
}

/// A basis from Python's `(eigenvalues, eigenvectors, vertex masses)`.
fn basis(
    eigenvalues: &Bound<'_, PyAny>,
    eigenvectors: &Bound<'_, PyAny>,
    mass: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SpectralBasis> {
    let values = vector(eigenvalues, &format!("{name} eigenvalues"))?;
    let vectors = Matrix::extract(eigenvectors, &format!("{name} eigenvectors"))?.to_owned();
    let mass = vector(mass, &format!("{name} mass"))?;
    if mass.iter().any(|&m| !(m.is_finite() && m > 0.0)) {
        return Err(value_error(format!(
            "{name} mass: every vertex mass must be positive and finite"
        )));
    }
    SpectralBasis::new(values, vectors, Mass::Diagonal(mass))
        .map_err(|e| value_error(format!("{name} basis: {e}")))
}

/// The heat kernel signature `(n, n_times)` of a basis.
#[pyfunction]
#[pyo3(signature = (eigenvalues, eigenvectors, mass, n_times=16, normalize=true))]
pub fn hks<'py>(
    py: Python<'py>,
    eigenvalues: &Bound<'py, PyAny>,
    eigenvectors: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    n_times: usize,
    normalize: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let basis = basis(eigenvalues, eigenvectors, mass, "the")?;
    let descriptor = Hks { n_times, normalize };
    let h = py
        .detach(|| descriptor.of_basis(&basis))
        .map_err(value_error)?;
    Ok(h.into_pyarray(py))
}

/// Persistence-based keypoints of a shape: the `count` most persistent maxima of `field`
/// (one value per vertex), or by default of the normalized HKS at fraction `position` of
/// the basis's diffusion-time range. Returns `(vertices, persistence, value)`, most
/// persistent first.
#[pyfunction]
#[pyo3(signature = (vertices, faces, eigenvalues, eigenvectors, mass, count=6, position=0.3, field=None))]
pub fn keypoints<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: Option<&Bound<'py, PyAny>>,
    eigenvalues: &Bound<'py, PyAny>,
    eigenvectors: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    count: usize,
    position: f64,
    field: Option<&Bound<'py, PyAny>>,
) -> PyResult<KeypointArrays<'py>> {
    let surface = surface(vertices, faces)?;
    let basis = basis(eigenvalues, eigenvectors, mass, "the")?;
    let field = match field {
        Some(values) => KeypointField::Values(vector(values, "field")?),
        None => KeypointField::Hks { position },
    };
    let params = KeypointParams {
        count,
        field,
        ..KeypointParams::default()
    };
    let list = py
        .detach(|| {
            let context = ShapeContext::new(&surface.mesh, &basis)?;
            detect_keypoints(&context, &params)
        })
        .map_err(|e| value_error(format!("keypoints: {e}")))?;
    let points = &list.points;
    Ok((
        index_array(py, list.vertices()),
        points
            .iter()
            .map(|p| p.persistence)
            .collect::<Vec<_>>()
            .into_pyarray(py),
        points
            .iter()
            .map(|p| p.value)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    ))
}

/// What [`keypoints`] returns: vertices, persistences and field values.
type KeypointArrays<'py> = (
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// The wave kernel signature `(n, n_energies)` of a basis.
#[pyfunction]
#[pyo3(signature = (eigenvalues, eigenvectors, mass, n_energies=100, variance=7.0, normalize=true))]
pub fn wks<'py>(
    py: Python<'py>,
    eigenvalues: &Bound<'py, PyAny>,
    eigenvectors: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    n_energies: usize,
    variance: f64,
    normalize: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let basis = basis(eigenvalues, eigenvectors, mass, "the")?;
    let descriptor = Wks {
        n_energies,
        variance,
        normalize,
    };
    let w = py
        .detach(|| descriptor.of_basis(&basis))
        .map_err(value_error)?;
    Ok(w.into_pyarray(py))
}

/// Python's `(vertices, faces)` of a mesh.
type PyMesh<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);

/// A mesh from `(vertices, faces)` (the orientation term needs faces).
fn mesh(arrays: &PyMesh<'_>, name: &str) -> PyResult<TriMesh> {
    match shape(&arrays.0, Some(&arrays.1))? {
        Shape::Mesh(mesh) => Ok(mesh),
        Shape::Cloud(_) => Err(value_error(format!(
            "{name}: the orientation term needs a mesh (faces), not a point cloud"
        ))),
    }
}

/// The functional map `fmap_ba` (`k × k`, coefficients on B to coefficients on A)
/// minimizing the pipeline's energy: descriptor preservation of the corresponding columns
/// of `descr_a`/`descr_b`, Laplacian commutativity, descriptor commutativity and, with
/// `meshes`, the orientation-preserving term.
#[pyfunction]
#[pyo3(signature = (basis_a, basis_b, descr_a, descr_b, k=30, w_descr=1.0, w_lap=0.1, w_dcomm=1.0, w_orient=0.1, meshes=None))]
pub fn fmap<'py>(
    py: Python<'py>,
    basis_a: (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>),
    basis_b: (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>),
    descr_a: &Bound<'py, PyAny>,
    descr_b: &Bound<'py, PyAny>,
    k: usize,
    w_descr: f64,
    w_lap: f64,
    w_dcomm: f64,
    w_orient: f64,
    meshes: Option<(PyMesh<'py>, PyMesh<'py>)>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    for (name, w) in [
        ("w_descr", w_descr),
        ("w_lap", w_lap),
        ("w_dcomm", w_dcomm),
        ("w_orient", w_orient),
    ] {
        if !(w.is_finite() && w >= 0.0) {
            return Err(value_error(format!(
                "{name} = {w}: a weight is finite and ≥ 0"
            )));
        }
    }
    let a = basis(&basis_a.0, &basis_a.1, &basis_a.2, "A's")?;
    let b = basis(&basis_b.0, &basis_b.1, &basis_b.2, "B's")?;
    let (fa, fb) = (
        Matrix::extract(descr_a, "descr_a")?,
        Matrix::extract(descr_b, "descr_b")?,
    );
    let meshes = match &meshes {
        Some((ma, mb)) => Some((mesh(ma, "mesh A")?, mesh(mb, "mesh B")?)),
        None => None,
    };
    let weights = EnergyWeights {
        descriptors: w_descr,
        laplacian: w_lap,
        commutativity: w_dcomm,
        orientation: w_orient,
    };
    let (fa, fb) = (fa.view(), fb.view());
    let c = py
        .detach(|| {
            let problem = fmap_energy(
                (&a, &b),
                (fa, fb),
                meshes.as_ref().map(|(ma, mb)| (ma, mb)),
                k,
                weights,
            )?;
            minimize(&problem, &MatchOptions::default())
        })
        .map_err(value_error)?;
    Ok(c.into_pyarray(py))
}

fn recovery_kind(method: &str) -> PyResult<RecoveryKind> {
    method.parse::<RecoveryKind>().map_err(value_error)
}

/// The point map A → B of a functional map `fmap_ba` (coefficients on B to coefficients
/// on A, `k_a × k_b`): for each vertex of A, a vertex of B.
#[pyfunction]
#[pyo3(signature = (evecs_a, evecs_b, fmap_ba, method="nn"))]
pub fn point_map<'py>(
    py: Python<'py>,
    evecs_a: &Bound<'py, PyAny>,
    evecs_b: &Bound<'py, PyAny>,
    fmap_ba: &Bound<'py, PyAny>,
    method: &str,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let solver = Recovery::of(recovery_kind(method)?);
    let phi_a = Matrix::extract(evecs_a, "evecs_a")?;
    let phi_b = Matrix::extract(evecs_b, "evecs_b")?;
    let c = Matrix::extract(fmap_ba, "fmap_ba")?;
    let (phi_a, phi_b, c) = (phi_a.view(), phi_b.view(), c.view());
    let map = py
        .detach(|| solver.method().recover(phi_b, phi_a, c))
        .map_err(value_error)?;
    Ok(map_array(py, &map))
}

/// ZoomOut from `fmap_ba` (`k × k`) to `k_final × k_final`, adding `step` functions per
/// iteration: `(fmap_ba, map A → B)`.
#[pyfunction]
#[pyo3(signature = (basis_a, basis_b, fmap_ba, k_final, step=1, method="nn"))]
pub fn zoomout<'py>(
    py: Python<'py>,
    basis_a: (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>),
    basis_b: (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>),
    fmap_ba: &Bound<'py, PyAny>,
    k_final: usize,
    step: usize,
    method: &str,
) -> PyResult<Refined<'py>> {
    let solver = Recovery::of(recovery_kind(method)?);
    let a = basis(&basis_a.0, &basis_a.1, &basis_a.2, "A's")?;
    let b = basis(&basis_b.0, &basis_b.1, &basis_b.2, "B's")?;
    let c = Matrix::extract(fmap_ba, "fmap_ba")?;
    let c = c.view();
    let zoomout = ZoomOut {
        k_final,
        step,
        subsample: None,
    };
    let refined = py
        .detach(|| zoomout.refine(&b, &a, c, solver.method()))
        .map_err(value_error)?;
    Ok((refined.c.into_pyarray(py), map_array(py, &refined.t)))
}
