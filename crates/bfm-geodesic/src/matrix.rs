//! Many distance fields at once: rows of the distance matrix in parallel, and the full
//! all-pairs matrix (in `f32` by default, `f64` on request) under a memory limit.

use rayon::prelude::*;

use crate::error::GeodesicError;
use crate::solver::DistanceSolver;
use crate::source::Source;

/// Default memory limit of a distance matrix: 8 GiB.
pub const DEFAULT_MEMORY_LIMIT: u64 = 8 << 30;

/// A number type a [`DistanceMatrix`] stores distances as: `f32` (half the memory; what
/// evaluation caches keep) or `f64` (the solvers' own precision).
pub trait Distance: Copy + Default + Send + Sync + 'static {
    /// The distance `d` in this type (rounded to nearest for `f32`).
    fn from_f64(d: f64) -> Self;
}

impl Distance for f32 {
    fn from_f64(d: f64) -> Self {
        d as f32
    }
}

impl Distance for f64 {
    fn from_f64(d: f64) -> Self {
        d
    }
}

/// A dense row-major matrix of distances (`f32` unless `T` says otherwise): row `i` is the
/// distance field of the `i`-th source, one column per vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMatrix<T = f32> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

impl<T: Distance> DistanceMatrix<T> {
    /// Number of rows (sources).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns (vertices).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row `i`: the distances from source `i` to every vertex.
    pub fn row(&self, i: usize) -> &[T] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// Entry `(i, j)`: the distance from source `i` to vertex `j`.
    pub fn get(&self, i: usize, j: usize) -> T {
        self.data[i * self.cols + j]
    }

    /// All entries, row-major.
    pub fn as_slice(&self) -> &[T] {
        &self.data
    }

    /// Consumes the matrix and returns its entries, row-major.
    pub fn into_vec(self) -> Vec<T> {
        self.data
    }
}

/// Bytes taken by a `rows × cols` `f32` distance matrix.
pub fn matrix_bytes(rows: usize, cols: usize) -> u64 {
    bytes_of::<f32>(rows, cols)
}

fn bytes_of<T>(rows: usize, cols: usize) -> u64 {
    (rows as u64)
        .saturating_mul(cols as u64)
        .saturating_mul(std::mem::size_of::<T>() as u64)
}

/// The distance field of each source (one row per source) in `f32`, computed in parallel
/// on the rayon thread pool with one solver workspace per task ([`distance_rows_as`] for
/// another number type).
///
/// Fails with [`GeodesicError::MatrixTooLarge`] if the result would exceed
/// `memory_limit` bytes (see [`matrix_bytes`], [`DEFAULT_MEMORY_LIMIT`]).
pub fn distance_rows<S: DistanceSolver>(
    solver: &S,
    sources: &[Source],
    memory_limit: u64,
) -> Result<DistanceMatrix, GeodesicError> {
    distance_rows_as(solver, sources, memory_limit)
}

/// [`distance_rows`] with the distances stored as `T` (`f64`: the solver's values
/// unrounded); the memory limit counts `T`'s size.
pub fn distance_rows_as<T: Distance, S: DistanceSolver>(
    solver: &S,
    sources: &[Source],
    memory_limit: u64,
) -> Result<DistanceMatrix<T>, GeodesicError> {
    let cols = solver.n_vertices();
    let rows = sources.len();
    let needed = bytes_of::<T>(rows, cols);
    if needed > memory_limit {
        return Err(GeodesicError::MatrixTooLarge {
            rows,
            cols,
            needed,
            limit: memory_limit,
        });
    }
    let mut data = vec![T::default(); rows * cols];
    data.par_chunks_mut(cols.max(1))
        .zip(sources.par_iter())
        .try_for_each_init(
            || (solver.workspace(), vec![0.0; cols]),
            |(workspace, buf), (row, source)| {
                solver.solve_into(workspace, std::slice::from_ref(source), buf)?;
                for (o, &d) in row.iter_mut().zip(buf.iter()) {
                    *o = T::from_f64(d);
                }
                Ok(())
            },
        )?;
    Ok(DistanceMatrix { rows, cols, data })
}

/// The full `n × n` matrix of distances between all vertices (row `i` from vertex `i`).
///
/// Rows come from separate solves, so the matrix is only approximately symmetric for
/// approximate solvers. Fails with [`GeodesicError::MatrixTooLarge`] past `memory_limit`.
pub fn distance_matrix<S: DistanceSolver>(
    solver: &S,
    memory_limit: u64,
) -> Result<DistanceMatrix, GeodesicError> {
    let sources: Vec<Source> = (0..solver.n_vertices()).map(Source::vertex).collect();
    distance_rows(solver, &sources, memory_limit)
}
