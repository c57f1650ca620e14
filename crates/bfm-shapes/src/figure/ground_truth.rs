//! Ground-truth correspondence between two independently meshed poses.

use bfm_mesh::{Point3, PointMap};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;

use super::mesher::PosedMesh;
use super::skeleton::{Figure, FigureParams, Pose, N_BONES};
use crate::error::ShapeError;

/// Two poses of the default figure, meshed independently, and the ground-truth map.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePair {
    /// The source pose.
    pub a: PosedMesh,
    /// The target pose.
    pub b: PosedMesh,
    /// For each vertex of `a`, the corresponding vertex of `b` ([`ground_truth`]).
    pub a_to_b: PointMap,
}

/// Two random bent poses ([`Pose::bent`]) of the default figure with about
/// `target_vertices` vertices each, meshed with different grid seeds, and the ground truth
/// from the first to the second. Deterministic in `seed`.
pub fn pose_pair(target_vertices: usize, seed: u64) -> Result<PosePair, ShapeError> {
    let figure = Figure::new(FigureParams::default())?;
    let seeds = [2 * seed, 2 * seed + 1];
    let [a, b] = seeds.map(|s| figure.mesh(&Pose::bent(&figure, s), target_vertices, s));
    let (a, b) = (a?, b?);
    let a_to_b = ground_truth(&a, &b);
    Ok(PosePair { a, b, a_to_b })
}

/// Ground-truth map from the vertices of `a` to vertices of `b`.
///
/// Each vertex of `a` is expressed in the local frames of the bones it belongs to (blend
/// weights of the implicit surface: one bone away from joints, a smooth blend across
/// joints), carried into `b`'s pose with `b`'s bone transforms (linear blend skinning),
/// projected onto `b`'s implicit surface, and assigned the nearest vertex of `b`'s mesh.
pub fn ground_truth(a: &PosedMesh, b: &PosedMesh) -> PointMap {
    let points: Vec<[f64; 3]> = b
        .mesh()
        .vertices()
        .iter()
        .map(|p| [p.x, p.y, p.z])
        .collect();
    let tree: ImmutableKdTree<f64, 3> =
        ImmutableKdTree::new_from_slice(&points).expect("mesh vertices are finite");
    let (ta, tb) = (a.bone_transforms(), b.bone_transforms());
    let targets = a
        .mesh()
        .vertices()
        .par_iter()
        .map(|p| {
            let w = a.bone_weights(p);
            let moved = (0..N_BONES)
                .filter(|&i| w[i] > 0.0)
                .fold(Point3::origin(), |s, i| {
                    s + (tb[i] * ta[i].inverse_transform_point(p)).coords * w[i]
                });
            let q = b.field.project(&moved);
            tree.query(&[q.x, q.y, q.z])
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute()
                .item
        })
        .collect();
    PointMap::new(targets, points.len()).expect("the nearest vertices of b")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    /// Shortest-path distances along mesh edges from `source` (Dijkstra).
    fn edge_distances(mesh: &bfm_mesh::TriMesh, source: usize) -> Vec<f64> {
        let source = u32::try_from(source).expect("a vertex of the mesh");
        let mut adjacency = vec![Vec::new(); mesh.n_vertices()];
        let v = mesh.vertices();
        for &[a, b] in mesh.edges().endpoints() {
            let l = (v[a as usize] - v[b as usize]).norm();
            adjacency[a as usize].push((b, l));
            adjacency[b as usize].push((a, l));
        }
        let mut dist = vec![f64::INFINITY; mesh.n_vertices()];
        let mut heap = BinaryHeap::new();
        dist[source as usize] = 0.0;
        heap.push((Reverse(0u64), source));
        while let Some((Reverse(d), u)) = heap.pop() {
            let d = f64::from_bits(d);
            if d > dist[u as usize] {
                continue;
            }
            for &(w, l) in &adjacency[u as usize] {
                let nd = d + l;
                if nd < dist[w as usize] {
                    dist[w as usize] = nd;
                    // non-negative f64 bit patterns order like the values
                    heap.push((Reverse(nd.to_bits()), w));
                }
            }
        }
        dist
    }

    /// Mean relative change of edge-graph distances between 30 sampled vertices of `a` and
    /// between their images in `b`, over pairs farther apart than 10 mean edge lengths
    /// (closer pairs are dominated by the half-edge quantization of a vertex map).
    fn distance_distortion(pair: &PosePair) -> f64 {
        let (a, b) = (pair.a.mesh(), pair.b.mesh());
        let samples: Vec<usize> = (0..30).map(|k| k * a.n_vertices() / 30).collect();
        let near = 10.0 * a.mean_edge_length();
        let mut errors = Vec::new();
        for &s in &samples {
            let da = edge_distances(a, s);
            let db = edge_distances(b, pair.a_to_b.target(s));
            for &t in samples.iter().filter(|&&t| da[t] > near) {
                let (x, y) = (da[t], db[pair.a_to_b.target(t)]);
                errors.push((x - y).abs() / x);
            }
        }
        errors.iter().sum::<f64>() / errors.len() as f64
    }

    #[test]
    fn pose_pairs_are_near_isometric() {
        for seed in [3, 4] {
            let pair = pose_pair(3000, seed).unwrap();
            let (a, b) = (pair.a.mesh(), pair.b.mesh());
            for m in [a, b] {
                assert!(crate::check::is_sphere(&m.report()));
            }
            // independent triangulations
            assert!(a.n_vertices() != b.n_vertices() || a.faces() != b.faces());
            let distortion = distance_distortion(&pair);
            // most of b is hit
            let coverage = pair.a_to_b.coverage();
            println!(
                "seed {seed}: {} / {} vertices, distance distortion {distortion:.4}, coverage {coverage:.3}",
                a.n_vertices(),
                b.n_vertices()
            );
            assert!(distortion < 0.05);
            assert!(coverage > 0.8);
            // the map follows the bones: nearly every vertex lands on a vertex of its own bone
            let same = (0..a.n_vertices())
                .filter(|&v| pair.a.labels()[v] == pair.b.labels()[pair.a_to_b.target(v)])
                .count();
            assert!(same as f64 > 0.95 * a.n_vertices() as f64);
            // extremities map to within two edges of the corresponding extremities
            let scale = a.mean_edge_length();
            for (&ea, &eb) in pair.a.extremities().iter().zip(&pair.b.extremities()) {
                let image = b.vertices()[pair.a_to_b.target(ea as usize)];
                assert!((image - b.vertices()[eb as usize]).norm() < 2.0 * scale);
            }
        }
    }

    #[test]
    fn identical_poses_map_to_nearby_vertices() {
        // same pose, different sampling: the map is the nearest-vertex map, within an edge
        let figure = Figure::new(FigureParams::default()).unwrap();
        let pose = Pose::bent(&figure, 9);
        let a = figure.mesh(&pose, 2000, 1).unwrap();
        let b = figure.mesh(&pose, 2000, 2).unwrap();
        let map = ground_truth(&a, &b);
        let edge = b.mesh().mean_edge_length();
        for (v, w) in map.iter().enumerate() {
            let d = (a.mesh().vertices()[v] - b.mesh().vertices()[w]).norm();
            assert!(d < edge, "vertex {v} moved {d}");
        }
    }
}
