//! Automatic matching of keypoints or regions between two shapes: descriptor similarity
//! plus consistency of pairwise geodesic distances, solved exactly by branch and bound.
//!
//! Each item `i` of shape A is either matched to a distinct item `π(i)` of B or left
//! unmatched. The cost of an assignment is
//!
//! ```text
//! Σ_matched D(i, π(i))  +  w / (m − 1) · Σ_{matched i < i'} |g_A(i, i') − g_B(π(i), π(i'))|
//!                       +  u · #unmatched
//! ```
//!
//! with `D(i, j) = mean_c |a_ic − b_jc| / (|a_ic| + |b_jc|)` (a scale-free distance in
//! `[0, 1]` between descriptor rows), `g` geodesic distances divided by `√area`, `m` the
//! number of items of A, `w` = [`MatchParams::geodesic_weight`] and
//! `u` = [`MatchParams::unmatched_cost`]. Every term is non-negative, so the cost of a
//! partial assignment plus `Σ_remaining min(u, min_j D(i, j))` bounds every completion from
//! below; the depth-first search prunes on that bound and finds the exact optimum.
//!
//! Intrinsic descriptors and geodesic distances cannot tell a shape from its mirror image:
//! on a left–right symmetric shape the mirrored assignment costs (almost) the same, and
//! either may be returned.

use ndarray::{Array2, Axis};

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{check_finite, DescriptorError};
use crate::hks::Hks;
use crate::keypoints::KeypointList;
use crate::regions::RegionSet;

/// Largest number of items per shape of the exhaustive search.
pub const MAX_MATCH_ITEMS: usize = 12;

/// Items to match on one shape: a descriptor row per item and their pairwise geodesic
/// distances divided by `√area`.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchItems {
    /// `items × d` descriptors.
    pub descriptors: Array2<f64>,
    /// `items × items` normalized geodesic distances.
    pub distances: Array2<f64>,
}

/// Weights of the matching cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchParams {
    /// Weight `w` of the geodesic consistency term. Default 4.
    pub geodesic_weight: f64,
    /// Cost `u` of leaving an item of A unmatched. Default 0.5.
    pub unmatched_cost: f64,
    /// The descriptor compared at keypoints and averaged over regions. Default [`Hks`]
    /// with its defaults.
    pub descriptor: Hks,
}

impl Default for MatchParams {
    fn default() -> Self {
        Self {
            geodesic_weight: 4.0,
            unmatched_cost: 0.5,
            descriptor: Hks::default(),
        }
    }
}

/// One matched pair of items.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchedPair {
    /// Item index on shape A.
    pub a: usize,
    /// Item index on shape B.
    pub b: usize,
    /// Its descriptor distance `D(a, b)`.
    pub descriptor_cost: f64,
}

/// The optimal assignment.
#[derive(Debug, Clone, PartialEq)]
pub struct Matching {
    /// Matched pairs, by increasing item of A.
    pub pairs: Vec<MatchedPair>,
    /// Total cost divided by the number of items of A (lower is better).
    pub score: f64,
}

impl Matching {
    /// The matched pairs as pairs of vertices, given the vertex of every item.
    pub fn vertex_pairs(&self, vertices_a: &[usize], vertices_b: &[usize]) -> Vec<(usize, usize)> {
        self.pairs
            .iter()
            .map(|p| (vertices_a[p.a], vertices_b[p.b]))
            .collect()
    }
}

/// `D(i, j)` for every pair of rows.
fn descriptor_costs(a: &Array2<f64>, b: &Array2<f64>) -> Array2<f64> {
    Array2::from_shape_fn((a.nrows(), b.nrows()), |(i, j)| {
        let (ra, rb) = (a.row(i), b.row(j));
        let total: f64 = ra
            .iter()
            .zip(rb.iter())
            .map(|(&x, &y)| {
                let s = x.abs() + y.abs();
                if s > 0.0 {
                    (x - y).abs() / s
                } else {
                    0.0
                }
            })
            .sum();
        total / a.ncols().max(1) as f64
    })
}

/// The depth-first search state.
struct Search<'a> {
    a: &'a MatchItems,
    b: &'a MatchItems,
    costs: Array2<f64>,
    /// Lower bound `min(u, min_j D(i, j))` of the cost of item i alone, summed over items i.. (suffix sums).
    rest: Vec<f64>,
    pair_weight: f64,
    unmatched: f64,
    current: Vec<Option<usize>>,
    used: Vec<bool>,
    best: Option<(f64, Vec<Option<usize>>)>,
}

impl Search<'_> {
    fn run(&mut self, i: usize, cost: f64) {
        let bound = self.best.as_ref().map_or(f64::INFINITY, |b| b.0);
        if cost + self.rest[i] >= bound {
            return;
        }
        if i == self.current.len() {
            self.best = Some((cost, self.current.clone()));
            return;
        }
        for j in 0..self.b.descriptors.nrows() {
            if self.used[j] {
                continue;
            }
            let mut extra = self.costs[[i, j]];
            for (i2, assigned) in self.current[..i].iter().enumerate() {
                if let Some(j2) = assigned {
                    let da = self.a.distances[[i, i2]];
                    let db = self.b.distances[[j, *j2]];
                    extra += self.pair_weight * (da - db).abs();
                }
            }
            self.used[j] = true;
            self.current[i] = Some(j);
            self.run(i + 1, cost + extra);
            self.used[j] = false;
            self.current[i] = None;
        }
        self.run(i + 1, cost + self.unmatched);
    }
}

fn check_items(items: &MatchItems, shape: char) -> Result<(), DescriptorError> {
    let p = items.descriptors.nrows();
    if items.distances.dim() != (p, p) {
        return Err(DescriptorError::DimensionMismatch(format!(
            "shape {shape}: {p} descriptor rows but a {:?} distance matrix",
            items.distances.dim()
        )));
    }
    if p > MAX_MATCH_ITEMS {
        return Err(DescriptorError::InvalidParameter {
            name: "number of items",
            value: p as f64,
            reason: "the exhaustive matching accepts at most MAX_MATCH_ITEMS = 12 items per shape",
        });
    }
    check_finite(items.descriptors.iter(), "match descriptors")?;
    check_finite(items.distances.iter(), "match distances")
}

/// The optimal assignment of the items of A to those of B (see the module docs).
pub fn match_items(
    a: &MatchItems,
    b: &MatchItems,
    params: &MatchParams,
) -> Result<Matching, DescriptorError> {
    check_items(a, 'A')?;
    check_items(b, 'B')?;
    if a.descriptors.ncols() != b.descriptors.ncols() {
        return Err(DescriptorError::DimensionMismatch(format!(
            "descriptors of A have {} columns, of B {}",
            a.descriptors.ncols(),
            b.descriptors.ncols()
        )));
    }
    for (name, value) in [
        ("geodesic_weight", params.geodesic_weight),
        ("unmatched_cost", params.unmatched_cost),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(DescriptorError::InvalidParameter {
                name,
                value,
                reason: "must be finite and non-negative",
            });
        }
    }
    let m = a.descriptors.nrows();
    let costs = descriptor_costs(&a.descriptors, &b.descriptors);
    let floor: Vec<f64> = costs
        .axis_iter(Axis(0))
        .map(|row| row.iter().copied().fold(params.unmatched_cost, f64::min))
        .collect();
    let mut rest = vec![0.0; m + 1];
    for i in (0..m).rev() {
        rest[i] = rest[i + 1] + floor[i];
    }
    let mut search = Search {
        a,
        b,
        costs,
        rest,
        pair_weight: params.geodesic_weight / (m.max(2) - 1) as f64,
        unmatched: params.unmatched_cost,
        current: vec![None; m],
        used: vec![false; b.descriptors.nrows()],
        best: None,
    };
    search.run(0, 0.0);
    let (total, assignment) = search.best.unwrap_or((0.0, Vec::new()));
    let pairs = assignment
        .iter()
        .enumerate()
        .filter_map(|(i, j)| {
            j.map(|j| MatchedPair {
                a: i,
                b: j,
                descriptor_cost: search.costs[[i, j]],
            })
        })
        .collect();
    Ok(Matching {
        pairs,
        score: total / m.max(1) as f64,
    })
}

/// Normalized geodesic distances between the given vertices.
fn vertex_distances(
    context: &ShapeContext<'_>,
    vertices: &[usize],
) -> Result<Array2<f64>, DescriptorError> {
    let fields = context.geodesic("matching")?.fields_from(vertices)?;
    let scale = context.area().sqrt();
    let mut out = Array2::zeros((vertices.len(), vertices.len()));
    for (i, field) in fields.iter().enumerate() {
        for (j, &v) in vertices.iter().enumerate() {
            let d = field[v];
            if !d.is_finite() {
                return Err(DescriptorError::Disconnected(vertices[i], v));
            }
            out[[i, j]] = d / scale;
        }
    }
    // symmetrize the two solves of each pair
    let sym = (&out + &out.t()) * 0.5;
    Ok(sym)
}

/// Matches keypoints of two shapes (both contexts need a geodesic solver). Item `i` is
/// keypoint `i` of its list.
pub fn match_keypoints(
    a: &ShapeContext<'_>,
    keypoints_a: &KeypointList,
    b: &ShapeContext<'_>,
    keypoints_b: &KeypointList,
    params: &MatchParams,
) -> Result<Matching, DescriptorError> {
    let items = |context: &ShapeContext<'_>, list: &KeypointList| {
        let vertices = list.vertices();
        let descriptor = params.descriptor.compute(context)?;
        Ok::<_, DescriptorError>(MatchItems {
            descriptors: descriptor.select(Axis(0), &vertices),
            distances: vertex_distances(context, &vertices)?,
        })
    };
    match_items(&items(a, keypoints_a)?, &items(b, keypoints_b)?, params)
}

/// Matches regions of two shapes (both contexts need a geodesic solver): descriptors are
/// the area-weighted mean of [`MatchParams::descriptor`] over each region followed by its
/// area fraction; distances are between the regions' peaks.
pub fn match_regions(
    a: &ShapeContext<'_>,
    regions_a: &RegionSet,
    b: &ShapeContext<'_>,
    regions_b: &RegionSet,
    params: &MatchParams,
) -> Result<Matching, DescriptorError> {
    let items = |context: &ShapeContext<'_>, set: &RegionSet| {
        let descriptor = params.descriptor.compute(context)?;
        let weights = context.vertex_weights();
        let d = descriptor.ncols();
        let mut rows = Array2::zeros((set.regions.len(), d + 1));
        for (r, region) in set.regions.iter().enumerate() {
            let mut total = 0.0;
            for &v in &region.vertices {
                let mut row = rows.row_mut(r);
                row.slice_mut(ndarray::s![..d])
                    .scaled_add(weights[v], &descriptor.row(v));
                total += weights[v];
            }
            rows.row_mut(r)
                .slice_mut(ndarray::s![..d])
                .mapv_inplace(|x| x / total);
            rows[[r, d]] = region.area_fraction;
        }
        let peaks: Vec<usize> = set.regions.iter().map(|r| r.peak).collect();
        Ok::<_, DescriptorError>(MatchItems {
            descriptors: rows,
            distances: vertex_distances(context, &peaks)?,
        })
    };
    match_items(&items(a, regions_a)?, &items(b, regions_b)?, params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    /// Four points on a line at 0, 1, 3, 7 with distinct descriptors.
    fn items(order: &[usize]) -> MatchItems {
        let x: [f64; 4] = [0.0, 1.0, 3.0, 7.0];
        let d = [1.0, 2.0, 3.0, 4.0];
        MatchItems {
            descriptors: Array2::from_shape_fn((order.len(), 1), |(i, _)| d[order[i]]),
            distances: Array2::from_shape_fn((order.len(), order.len()), |(i, j)| {
                (x[order[i]] - x[order[j]]).abs()
            }),
        }
    }

    #[test]
    fn recovers_a_permutation() {
        let a = items(&[0, 1, 2, 3]);
        let b = items(&[2, 0, 3, 1]);
        let m = match_items(&a, &b, &MatchParams::default()).unwrap();
        let found: Vec<(usize, usize)> = m.pairs.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(found, vec![(0, 1), (1, 3), (2, 0), (3, 2)]);
        assert!(m.score.abs() < 1e-15);
    }

    #[test]
    fn geodesics_decide_when_descriptors_are_equal() {
        // equal descriptors: only distances tell 0,1,3,7 apart (up to reflection 7−x,
        // which the distances 1, 3, 7 do not admit)
        let mut a = items(&[0, 1, 2, 3]);
        let mut b = items(&[3, 1, 0, 2]);
        a.descriptors.fill(1.0);
        b.descriptors.fill(1.0);
        let m = match_items(&a, &b, &MatchParams::default()).unwrap();
        let found: Vec<(usize, usize)> = m.pairs.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(found, vec![(0, 2), (1, 1), (2, 3), (3, 0)]);
    }

    #[test]
    fn outliers_stay_unmatched() {
        // A has an extra item with a descriptor far from all of B's
        let a = MatchItems {
            descriptors: array![[1.0], [2.0], [100.0]],
            distances: array![[0.0, 1.0, 5.0], [1.0, 0.0, 4.0], [5.0, 4.0, 0.0]],
        };
        let b = MatchItems {
            descriptors: array![[2.0], [1.0]],
            distances: array![[0.0, 1.0], [1.0, 0.0]],
        };
        let m = match_items(&a, &b, &MatchParams::default()).unwrap();
        let found: Vec<(usize, usize)> = m.pairs.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(found, vec![(0, 1), (1, 0)]);
        assert!((m.score - 0.5 / 3.0).abs() < 1e-12);
        let mut bad = b.clone();
        bad.distances = array![[0.0]];
        assert!(match_items(&a, &bad, &MatchParams::default()).is_err());
    }
}
