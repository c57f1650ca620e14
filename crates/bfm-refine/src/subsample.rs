//! Vertex subsets for the fast variants, and the least-squares map of a sampled point map.

use bfm_geodesic::{farthest_point_sampling, FastMarching};
use bfm_mesh::TriMesh;
use ndarray::{Array2, ArrayView2};
use ndarray_linalg::SVD;

use crate::error::RefineError;

/// Vertex subsets of M and N on which the refinement iterates.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subsample {
    /// Sampled vertices of M.
    pub m: Vec<usize>,
    /// Sampled vertices of N.
    pub n: Vec<usize>,
}

impl Subsample {
    /// `count` geodesic farthest-point samples on each mesh (fast marching).
    pub fn farthest_point(
        mesh_m: &TriMesh,
        mesh_n: &TriMesh,
        count: usize,
    ) -> Result<Self, RefineError> {
        let sample = |mesh: &TriMesh| -> Result<Vec<usize>, RefineError> {
            let fmm = FastMarching::from_mesh(mesh)?;
            Ok(farthest_point_sampling(
                &fmm,
                count.min(mesh.n_vertices()),
                None,
            )?)
        };
        Ok(Self {
            m: sample(mesh_m)?,
            n: sample(mesh_n)?,
        })
    }

    /// `count` Euclidean farthest-point samples on each mesh (first sample: vertex 0), in
    /// `O(count · n)`: a much cheaper spread of samples than the geodesic one, enough for
    /// the least-squares fits of the refinement (which only need the samples to cover the
    /// surface).
    pub fn euclidean_farthest_point(mesh_m: &TriMesh, mesh_n: &TriMesh, count: usize) -> Self {
        Self {
            m: euclidean_farthest_points(mesh_m, count),
            n: euclidean_farthest_points(mesh_n, count),
        }
    }
}

/// Greedy farthest-point sampling by straight-line distance, from vertex 0: `count`
/// vertices (at most all), each the farthest from those before it. The order is nested:
/// the first `c` of `count` samples are the `c` samples.
pub fn euclidean_farthest_points(mesh: &TriMesh, count: usize) -> Vec<usize> {
    let points = mesh.vertices();
    let count = count.min(points.len());
    // One coordinate per array, so that the distance update vectorizes.
    let coordinate = |axis: usize| points.iter().map(|p| p[axis]).collect::<Vec<f64>>();
    let (xs, ys, zs) = (coordinate(0), coordinate(1), coordinate(2));
    let mut nearest = vec![f64::INFINITY; points.len()];
    let mut samples = Vec::with_capacity(count);
    let mut next = 0;
    while samples.len() < count {
        samples.push(next);
        let (px, py, pz) = (xs[next], ys[next], zs[next]);
        for (((d, &x), &y), &z) in nearest.iter_mut().zip(&xs).zip(&ys).zip(&zs) {
            let (dx, dy, dz) = (x - px, y - py, z - pz);
            *d = d.min(dx * dx + dy * dy + dz * dz);
        }
        next = first_max(&nearest);
    }
    samples
}

/// The index of the first largest of `values` (finite, non-negative; 0 when empty): the
/// largest by lanes (vectorized), then its first position.
fn first_max(values: &[f64]) -> usize {
    const LANES: usize = 8;
    let mut lanes = [f64::NEG_INFINITY; LANES];
    let chunks = values.chunks_exact(LANES);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane = if v > *lane { v } else { *lane };
        }
    }
    let largest = lanes
        .iter()
        .chain(rest)
        .fold(f64::NEG_INFINITY, |m, &v| if v > m { v } else { m });
    values.iter().position(|&v| v == largest).unwrap_or(0)
}

/// The nearest orthonormal map `U I Vᵀ` of `C = U Σ Vᵀ` (Procrustes).
pub(crate) fn orthogonalize(c: ArrayView2<'_, f64>) -> Result<Array2<f64>, RefineError> {
    let (u, _, vt) = c
        .to_owned()
        .svd(true, true)
        .map_err(|e| RefineError::LinearAlgebra(format!("SVD: {e}")))?;
    let (u, vt) = (u.expect("requested U"), vt.expect("requested Vᵀ"));
    let r = c.nrows().min(c.ncols());
    Ok(u.slice(ndarray::s![.., ..r])
        .dot(&vt.slice(ndarray::s![..r, ..])))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use bfm_mesh::Point3;

    /// An `m × m` grid in the plane, its heights `z` given per vertex index.
    pub(crate) fn grid_mesh(m: usize, z: impl Fn(usize) -> f64) -> TriMesh {
        let vertices = (0..m * m)
            .map(|i| Point3::new((i % m) as f64, (i / m) as f64, z(i)))
            .collect();
        let id = |x: usize, y: usize| (y * m + x) as u32;
        let faces = (0..(m - 1) * (m - 1))
            .flat_map(|i| {
                let (x, y) = (i % (m - 1), i / (m - 1));
                [
                    [id(x, y), id(x + 1, y), id(x + 1, y + 1)],
                    [id(x, y), id(x + 1, y + 1), id(x, y + 1)],
                ]
            })
            .collect();
        TriMesh::new(vertices, faces).unwrap()
    }

    #[test]
    fn farthest_points_are_nested_and_spread() {
        let m = 6;
        let mesh = grid_mesh(m, |_| 0.0);
        let all = euclidean_farthest_points(&mesh, 100);
        assert_eq!(all.len(), m * m, "at most every vertex");
        let mut sorted = all.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), m * m, "no vertex twice");
        for count in [1, 2, 5, 17] {
            assert_eq!(euclidean_farthest_points(&mesh, count), all[..count]);
        }
        // From corner 0 the farthest vertex is the opposite corner.
        assert_eq!(all[..2], [0, m * m - 1]);
    }

    /// The plain definition: each new sample is the first vertex farthest from the samples
    /// so far.
    fn plain_farthest_points(mesh: &TriMesh, count: usize) -> Vec<usize> {
        let points = mesh.vertices();
        let mut nearest = vec![f64::INFINITY; points.len()];
        let mut samples = vec![0];
        while samples.len() < count.min(points.len()) {
            let p = points[*samples.last().unwrap()];
            let mut farthest = (0, -1.0);
            for (v, (q, d)) in points.iter().zip(nearest.iter_mut()).enumerate() {
                *d = d.min((q - p).norm_squared());
                if *d > farthest.1 {
                    farthest = (v, *d);
                }
            }
            samples.push(farthest.0);
        }
        samples
    }

    #[test]
    fn farthest_points_follow_the_plain_definition() {
        // A flat grid (many ties) and a bumpy one (irregular distances).
        let mut state = 12345u64;
        let heights: Vec<f64> = (0..400)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect();
        for mesh in [grid_mesh(20, |_| 0.0), grid_mesh(20, |i| heights[i])] {
            for count in [1, 7, 100, mesh.n_vertices()] {
                assert_eq!(
                    euclidean_farthest_points(&mesh, count),
                    plain_farthest_points(&mesh, count)
                );
            }
        }
    }
}
