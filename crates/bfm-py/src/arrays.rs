//! numpy arrays in and out: the checks and conversions every function shares.
//!
//! In: float64 or float32, int64, int32, uint32 or uint64, any memory layout (C, Fortran,
//! strided views, numpy subclasses such as trimesh's `TrackedArray`). A float64 matrix is
//! read in place ([`Matrix::view`]); the others are converted once. Out: arrays whose
//! buffers move from Rust to numpy without a copy.

use std::fmt::Display;

use bfm_laplace::Mass;
use bfm_mesh::{Point3, PointCloud, PointMap, Shape, TriMesh};
use nalgebra_sparse::CsrMatrix;
use ndarray::{Array1, Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A `ValueError` carrying bfm's message.
pub fn value_error(message: impl Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// A 2-D float matrix: a float64 array read in place, or a float32 one converted.
pub enum Matrix<'py> {
    /// Borrowed from numpy.
    Borrowed(PyReadonlyArray2<'py, f64>),
    /// Converted from another float type.
    Owned(Array2<f64>),
}

impl<'py> Matrix<'py> {
    /// `obj` as a 2-D float matrix; `name` names it in errors.
    pub fn extract(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Self> {
        if let Ok(a) = obj.extract::<PyReadonlyArray2<'py, f64>>() {
            return Ok(Matrix::Borrowed(a));
        }
        if let Ok(a) = obj.extract::<PyReadonlyArray2<'py, f32>>() {
            return Ok(Matrix::Owned(a.as_array().mapv(f64::from)));
        }
        Err(value_error(format!(
            "{name}: expected a 2-D float64 or float32 numpy array, got {}",
            describe(obj)
        )))
    }

    /// The values, whatever their layout.
    pub fn view(&self) -> ArrayView2<'_, f64> {
        match self {
            Matrix::Borrowed(a) => a.as_array(),
            Matrix::Owned(a) => a.view(),
        }
    }

    /// An owned copy.
    pub fn to_owned(&self) -> Array2<f64> {
        self.view().to_owned()
    }
}

/// `obj` as a 1-D float vector (float64 or float32); `name` names it in errors.
pub fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(a.as_array().to_vec());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f32>>() {
        return Ok(a.as_array().iter().map(|&v| f64::from(v)).collect());
    }
    Err(value_error(format!(
        "{name}: expected a 1-D float64 or float32 numpy array, got {}",
        describe(obj)
    )))
}

/// The vertices of an `(n, 3)` float array.
pub fn points(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Point3<f64>>> {
    let m = Matrix::extract(obj, name)?;
    let v = m.view();
    if v.ncols() != 3 {
        return Err(value_error(format!(
            "{name}: expected an (n, 3) array of coordinates, got shape ({}, {})",
            v.nrows(),
            v.ncols()
        )));
    }
    Ok(v.rows()
        .into_iter()
        .map(|r| Point3::new(r[0], r[1], r[2]))
        .collect())
}

/// The triangles of an `(m, 3)` integer array (int64, int32, uint64 or uint32), every index
/// a non-negative 32-bit vertex number; `name` names it in errors.
pub fn faces(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[u32; 3]>> {
    macro_rules! try_type {
        ($t:ty) => {
            if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, $t>>() {
                return index_rows(a.as_array(), name);
            }
        };
    }
    try_type!(i64);
    try_type!(i32);
    try_type!(u64);
    try_type!(u32);
    Err(value_error(format!(
        "{name}: expected a 2-D integer numpy array (int64, int32, uint64 or uint32), got {}",
        describe(obj)
    )))
}

fn index_rows<T>(a: ArrayView2<'_, T>, name: &str) -> PyResult<Vec<[u32; 3]>>
where
    T: Copy + Display + TryInto<u32>,
{
    if a.ncols() != 3 {
        return Err(value_error(format!(
            "{name}: expected an (m, 3) array of vertex indices, got shape ({}, {})",
            a.nrows(),
            a.ncols()
        )));
    }
    let index = |row: usize, v: T| {
        v.try_into().map_err(|_| {
            value_error(format!(
                "{name}: row {row} holds the index {v}, which is no vertex (indices are 0-based and non-negative)"
            ))
        })
    };
    a.rows()
        .into_iter()
        .enumerate()
        .map(|(i, r)| Ok([index(i, r[0])?, index(i, r[1])?, index(i, r[2])?]))
        .collect()
}

/// Integer indices (a sequence or a 1-D array), each below `n`; `name` names them.
pub fn indices(values: &[i64], n: usize, name: &str) -> PyResult<Vec<usize>> {
    values
        .iter()
        .map(|&v| {
            usize::try_from(v).ok().filter(|&i| i < n).ok_or_else(|| {
                value_error(format!(
                    "{name}: {v} is not a vertex (the shape has {n}, numbered from 0)"
                ))
            })
        })
        .collect()
}

/// A mesh from `(vertices, faces)`, or a point cloud when `faces` is `None` or has no rows.
pub fn shape(vertices: &Bound<'_, PyAny>, faces_obj: Option<&Bound<'_, PyAny>>) -> PyResult<Shape> {
    let points = points(vertices, "vertices")?;
    let faces = match faces_obj {
        Some(f) if !f.is_none() => faces(f, "faces")?,
        _ => Vec::new(),
    };
    if faces.is_empty() {
        PointCloud::new(points)
            .map(Shape::Cloud)
            .map_err(|e| value_error(format!("point cloud: {e}")))
    } else {
        TriMesh::new(points, faces)
            .map(Shape::Mesh)
            .map_err(|e| value_error(format!("mesh: {e}")))
    }
}

/// The CSR parts `(data, indices, indptr)` of a sparse matrix, moved into numpy.
pub type CsrParts<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
);

/// `matrix` as CSR parts for `scipy.sparse.csr_matrix((data, indices, indptr))`.
pub fn csr_parts(py: Python<'_>, matrix: CsrMatrix<f64>) -> CsrParts<'_> {
    let (offsets, columns, values) = matrix.disassemble();
    (
        values.into_pyarray(py),
        as_i64(columns).into_pyarray(py),
        as_i64(offsets).into_pyarray(py),
    )
}

/// A mass matrix as CSR parts (a lumped mass is diagonal).
pub fn mass_parts(py: Python<'_>, mass: Mass) -> CsrParts<'_> {
    match mass {
        Mass::Diagonal(d) => {
            let n = d.len();
            (
                d.into_pyarray(py),
                (0..n as i64).collect::<Vec<_>>().into_pyarray(py),
                (0..=n as i64).collect::<Vec<_>>().into_pyarray(py),
            )
        }
        Mass::Sparse(m) => csr_parts(py, m),
    }
}

/// A point map as int64 (numpy's index type).
pub fn map_array<'py>(py: Python<'py>, map: &PointMap) -> Bound<'py, PyArray1<i64>> {
    let values: Vec<i64> = map.as_slice().iter().map(|&v| i64::from(v)).collect();
    values.into_pyarray(py)
}

/// Vertex indices (a list of vertices, not a map) as int64.
pub fn index_array(py: Python<'_>, vertices: Vec<usize>) -> Bound<'_, PyArray1<i64>> {
    as_i64(vertices).into_pyarray(py)
}

/// A point map from int64 indices: entry `i` is the target vertex of source vertex `i`,
/// into a target of `n_target` vertices, or without it of the largest entry + 1 (all that
/// the indices say). A negative entry or one beyond the target is a `ValueError` naming
/// the map, the entry and the index.
pub fn point_map(values: &[i64], n_target: Option<usize>, name: &str) -> PyResult<PointMap> {
    let limit = n_target.unwrap_or(u32::MAX as usize + 1);
    let targets = values
        .iter()
        .enumerate()
        .map(|(entry, &v)| {
            usize::try_from(v)
                .ok()
                .filter(|&t| t < limit)
                .ok_or_else(|| {
                    value_error(format!(
                        "{name}: entry {entry} is {v}, not a vertex of the target \
                     (numbered from 0, below {limit})"
                    ))
                })
        })
        .collect::<PyResult<Vec<usize>>>()?;
    let n_target = n_target.unwrap_or_else(|| targets.iter().max().map_or(0, |&t| t + 1));
    PointMap::from_indices(targets, n_target).map_err(|e| value_error(format!("{name}: {e}")))
}

/// An owned vector as a numpy array.
pub fn vector_array(py: Python<'_>, values: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    Array1::from(values).into_pyarray(py)
}

fn as_i64(values: Vec<usize>) -> Vec<i64> {
    // Indices of in-memory arrays fit in i64.
    values.into_iter().map(|v| v as i64).collect()
}

/// `type, shape and dtype` of an object that was not the array expected.
fn describe(obj: &Bound<'_, PyAny>) -> String {
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into());
    match (obj.getattr("shape"), obj.getattr("dtype")) {
        (Ok(shape), Ok(dtype)) => format!("{type_name} of shape {shape} and dtype {dtype}"),
        _ => type_name,
    }
}
