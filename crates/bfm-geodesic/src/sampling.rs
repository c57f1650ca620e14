//! Geodesic farthest-point sampling.

use crate::error::GeodesicError;
use crate::solver::DistanceSolver;
use crate::source::Source;

/// `k` vertices spread over the surface: each new sample is the vertex farthest (in geodesic
/// distance) from all samples so far, with the distance to the nearest sample updated
/// incrementally after each solve (k solves in total, plus one when `start` is `None`).
///
/// With `start = None` the first sample is the vertex farthest from vertex 0 (a deterministic,
/// extremal choice). Ties go to the smallest index. Vertices of components without a sample
/// are infinitely far, so every component gets a sample before any gets a second one.
pub fn farthest_point_sampling<S: DistanceSolver>(
    solver: &S,
    k: usize,
    start: Option<usize>,
) -> Result<Vec<usize>, GeodesicError> {
    let n = solver.n_vertices();
    if k > n {
        return Err(GeodesicError::TooManySamples {
            requested: k,
            n_vertices: n,
        });
    }
    if k == 0 {
        return Ok(Vec::new());
    }
    let mut workspace = solver.workspace();
    let mut dist = vec![0.0; n];
    let first = match start {
        Some(v) if v >= n => {
            return Err(GeodesicError::VertexOutOfRange {
                vertex: v,
                n_vertices: n,
            })
        }
        Some(v) => v,
        None => {
            solver.solve_into(&mut workspace, &[Source::vertex(0)], &mut dist)?;
            argmax(&dist)
        }
    };
    let mut nearest = vec![f64::INFINITY; n];
    let mut samples = Vec::with_capacity(k);
    let mut next = first;
    loop {
        samples.push(next);
        if samples.len() == k {
            return Ok(samples);
        }
        solver.solve_into(&mut workspace, &[Source::vertex(next)], &mut dist)?;
        for (m, &d) in nearest.iter_mut().zip(&dist) {
            *m = m.min(d);
        }
        nearest[next] = f64::NEG_INFINITY; // never pick a sample twice
        next = argmax(&nearest);
    }
}

/// Index of the largest value (the first one on ties).
fn argmax(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if v > values[best] {
            best = i;
        }
    }
    best
}
