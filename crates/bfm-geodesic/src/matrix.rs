//! Many distance fields at once: rows of the distance matrix in parallel, and the full
//! all-pairs matrix in `f32` under a memory limit.

use rayon::prelude::*;

use crate::error::GeodesicError;
use crate::solver::DistanceSolver;
use crate::source::Source;

/// Default memory limit of a distance matrix: 8 GiB.
pub const DEFAULT_MEMORY_LIMIT: u64 = 8 << 30;

/// A dense row-major `f32` matrix of distances: row `i` is the distance field of the `i`-th
/// source, one column per vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMatrix {
    rows: usize,
    cols: usize,
    data: Vec<f32>,
}

impl DistanceMatrix {
    /// Number of rows (sources).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns (vertices).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row `i`: the distances from source `i` to every vertex.
    pub fn row(&self, i: usize) -> &[f32] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// Entry `(i, j)`: the distance from source `i` to vertex `j`.
    pub fn get(&self, i: usize, j: usize) -> f32 {
        self.data[i * self.cols + j]
    }

    /// All entries, row-major.
    pub fn as_slice(&self) -> &[f32] {
        &self.data
    }

    /// Consumes the matrix and returns its entries, row-major.
    pub fn into_vec(self) -> Vec<f32> {
        self.data
    }
}

/// Bytes taken by a `rows × cols` `f32` distance matrix.
pub fn matrix_bytes(rows: usize, cols: usize) -> u64 {
    (rows as u64)
        .saturating_mul(cols as u64)
        .saturating_mul(std::mem::size_of::<f32>() as u64)
}

/// The distance field of each source (one row per source), computed in parallel on the
/// rayon thread pool with one solver workspace per task.
///
/// Fails with [`GeodesicError::MatrixTooLarge`] if the result would exceed
/// `memory_limit` bytes (see [`matrix_bytes`], [`DEFAULT_MEMORY_LIMIT`]).
pub fn distance_rows<S: DistanceSolver>(
    solver: &S,
    sources: &[Source],
    memory_limit: u64,
) -> Result<DistanceMatrix, GeodesicError> {
    let cols = solver.n_vertices();
    let rows = sources.len();
    let needed = matrix_bytes(rows, cols);
    if needed > memory_limit {
        return Err(GeodesicError::MatrixTooLarge {
            rows,
            cols,
            needed,
            limit: memory_limit,
        });
    }
    let mut data = vec![0f32; rows * cols];
    data.par_chunks_mut(cols.max(1))
        .zip(sources.par_iter())
        .try_for_each_init(
            || (solver.workspace(), vec![0.0; cols]),
            |(workspace, buf), (row, source)| {
                solver.solve_into(workspace, std::slice::from_ref(source), buf)?;
                for (o, &d) in row.iter_mut().zip(buf.iter()) {
                    *o = d as f32;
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
