//! The collapse test of a final point map: how much of the target it reaches, against what
//! a one-to-one map could reach.

use bfm_mesh::PointMap;

/// A point map A → B has *collapsed* when the vertices of B it hits number fewer than this
/// fraction of `min(|A|, |B|)`, the most distinct images a map from A can have.
///
/// The bound is relative to what is reachable, so it does not depend on the resolutions of
/// the shapes (a correct map from 1k vertices onto 100k hits about 1% of B, and all it
/// could). The final maps of every 4th TOSCA pair reach 49–78% of it (median 66%), the
/// worst of them, partly flipped, included; a map that sends everything to a few points is
/// far below (TOSCA cat0 onto a 642-vertex sphere, before the input conditioning: 2
/// vertices, 0.3%). 5% sits an order of magnitude under every real correspondence.
pub const COLLAPSE_COVERAGE: f64 = 0.05;

/// Whether the point map `map` (from `n_a = map.len()` vertices to
/// `n_b = map.n_target()`) has collapsed: it hits fewer than [`COLLAPSE_COVERAGE`]
/// `· min(n_a, n_b)` distinct vertices of B. An empty map has not collapsed.
pub fn collapsed(map: &PointMap) -> bool {
    let (n_a, n_b) = (map.len(), map.n_target());
    let reachable = n_a.min(n_b);
    if reachable == 0 {
        return false;
    }
    let hit = map.coverage() * n_b as f64;
    hit < COLLAPSE_COVERAGE * reachable as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_onto_a_few_points_has_collapsed() {
        let onto_one = PointMap::new(vec![3; 5000], 642).unwrap();
        assert!(collapsed(&onto_one));
        // 40 distinct images out of 642 reachable: 6% is not a collapse.
        let spread = PointMap::from_indices((0..5000).map(|v| v % 40), 642).unwrap();
        assert!(!collapsed(&spread));
        // A coarse source onto a fine target reaches what it can.
        let coarse = PointMap::from_indices((0..1000).map(|v| 100 * v), 100_000).unwrap();
        assert!(!collapsed(&coarse));
        assert!(!collapsed(&PointMap::new(vec![], 10).unwrap()));
    }
}
