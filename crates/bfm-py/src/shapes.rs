//! Built-in shapes with known geometry and ground truth (bfm-shapes), to try the package
//! and to test against without data files.

use bfm_mesh::{Point3, TriMesh};
use ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::arrays::{map_array, value_error};
use crate::stages::MeshArrays;

/// `(vertices, faces)` as numpy arrays (no faces: a point cloud).
pub fn mesh_arrays<'py>(py: Python<'py>, v: &[Point3<f64>], f: &[[u32; 3]]) -> MeshArrays<'py> {
    let vertices = Array2::from_shape_fn((v.len(), 3), |(i, j)| v[i][j]);
    let faces = Array2::from_shape_fn((f.len(), 3), |(i, j)| i64::from(f[i][j]));
    (vertices.into_pyarray(py), faces.into_pyarray(py))
}

fn arrays_of<'py>(py: Python<'py>, mesh: &TriMesh) -> MeshArrays<'py> {
    mesh_arrays(py, mesh.vertices(), mesh.faces())
}

/// Two poses of the built-in articulated figure (about `vertices` each, differently
/// meshed) and the ground truth: `(va, fa, vb, fb, a_to_b)`.
#[pyfunction]
#[pyo3(signature = (vertices=5000, seed=1))]
pub fn pose_pair(py: Python<'_>, vertices: usize, seed: u64) -> PyResult<Bound<'_, PyAny>> {
    let pair = py
        .detach(|| bfm_shapes::pose_pair(vertices, seed))
        .map_err(value_error)?;
    let (va, fa) = arrays_of(py, pair.a.mesh());
    let (vb, fb) = arrays_of(py, pair.b.mesh());
    (va, fa, vb, fb, map_array(py, &pair.a_to_b))
        .into_pyobject(py)
        .map(|t| t.into_any())
}

/// The unit sphere as a subdivided icosahedron (`10·4^s + 2` vertices).
#[pyfunction]
#[pyo3(signature = (subdivisions=3))]
pub fn icosphere(py: Python<'_>, subdivisions: u32) -> PyResult<MeshArrays<'_>> {
    if subdivisions > 8 {
        return Err(value_error(format!(
            "subdivisions = {subdivisions}: at most 8 (655,362 vertices)"
        )));
    }
    Ok(arrays_of(py, &bfm_shapes::icosphere(subdivisions)))
}

/// The unit square in the plane z = 0 as an `n × n` grid of cells, vertex `i + j(n+1)` at
/// `(i/n, j/n, 0)`.
#[pyfunction]
pub fn grid(py: Python<'_>, n: usize) -> PyResult<MeshArrays<'_>> {
    if n == 0 {
        return Err(value_error("n = 0: a grid needs at least one cell"));
    }
    Ok(arrays_of(py, &bfm_shapes::grid(n)))
}
