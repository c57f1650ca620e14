//! Per-vertex colors: a smooth coloring from positions, and its transfer through a map.

use bfm_mesh::{PointMap, TriMesh};

use crate::error::RenderError;

/// An 8-bit sRGB color.
pub type Rgb = [u8; 3];

/// One color per vertex of a mesh, in vertex order.
pub type VertexColors = Vec<Rgb>;

/// The color [`transfer_colors_by_pairs`] examples use for vertices no pair reaches: a dark
/// gray that [`position_colors`] never produces on all three channels at once.
pub const UNMATCHED: Rgb = [70, 70, 70];

/// Lowest and highest channel value of [`position_colors`], keeping the colors away from
/// black (unreadable under shading) and white (the background).
const CHANNEL_RANGE: (f64, f64) = (25.0, 240.0);

/// A smooth, distinct coloring of a shape from its vertex positions.
///
/// Red, green and blue follow the x, y and z coordinates through their empirical
/// distribution over the vertices (the fraction of vertices with a smaller coordinate), not
/// through the bounding box: every channel then spreads evenly over its range, so a long
/// thin part (a tail) does not take most of the color range from the bulk of the shape.
/// The map is monotone in every coordinate, hence smooth over the surface, and maps equal
/// positions to equal colors.
pub fn position_colors(mesh: &TriMesh) -> VertexColors {
    let vertices = mesh.vertices();
    let channels: Vec<Vec<f64>> = (0..3)
        .map(|axis| {
            let values: Vec<f64> = vertices.iter().map(|p| p[axis]).collect();
            empirical_cdf(&values)
        })
        .collect();
    let (lo, hi) = CHANNEL_RANGE;
    (0..vertices.len())
        .map(|v| std::array::from_fn(|c| (lo + (hi - lo) * channels[c][v]).round() as u8))
        .collect()
}

/// For each value, the mean rank of its ties divided by `n - 1`, in `[0, 1]`.
fn empirical_cdf(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let scale = if n > 1 { 1.0 / (n - 1) as f64 } else { 0.0 };
    let mut cdf = vec![0.5; n];
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && values[order[end]] == values[order[start]] {
            end += 1;
        }
        let rank = 0.5 * (start + end - 1) as f64;
        for &i in &order[start..end] {
            cdf[i] = if n > 1 { rank * scale } else { 0.5 };
        }
        start = end;
    }
    cdf
}

/// Colors of shape A seen through a point map A → B: vertex `v` of A gets the color of
/// vertex `map_a_to_b.target(v)` of B.
///
/// The result has one color per entry of the map. Fails if an entry is not a vertex of B
/// (`colors_of_b.len()` vertices).
pub fn transfer_colors(
    colors_of_b: &[Rgb],
    map_a_to_b: &PointMap,
) -> Result<VertexColors, RenderError> {
    map_a_to_b
        .as_slice()
        .iter()
        .enumerate()
        .map(|(entry, &b)| {
            colors_of_b
                .get(b as usize)
                .copied()
                .ok_or(RenderError::IndexOutOfRange {
                    what: "map A -> B",
                    entry,
                    index: u64::from(b),
                    n_vertices: colors_of_b.len(),
                })
        })
        .collect()
}

/// Colors of shape A (`n_a` vertices) from sparse correspondences `(a, b)`: vertex `a` of
/// A gets the color of vertex `b` of B, the first pair reaching `a` winning; vertices no
/// pair reaches get `unmatched`.
///
/// This is the benchmark ground truth's form: pair `i` is `(A.vts[i], B.vts[i])`, 0-based.
/// Fails if a pair refers to a vertex outside A or B.
pub fn transfer_colors_by_pairs(
    colors_of_b: &[Rgb],
    pairs: &[(u32, u32)],
    n_a: usize,
    unmatched: Rgb,
) -> Result<VertexColors, RenderError> {
    let mut colors = vec![unmatched; n_a];
    let mut reached = vec![false; n_a];
    for (entry, &(a, b)) in pairs.iter().enumerate() {
        let out_of_range = |index: u32, n_vertices| RenderError::IndexOutOfRange {
            what: "correspondence pairs",
            entry,
            index: u64::from(index),
            n_vertices,
        };
        let color = *colors_of_b
            .get(b as usize)
            .ok_or_else(|| out_of_range(b, colors_of_b.len()))?;
        let seen = reached
            .get_mut(a as usize)
            .ok_or_else(|| out_of_range(a, n_a))?;
        if !*seen {
            *seen = true;
            colors[a as usize] = color;
        }
    }
    Ok(colors)
}

/// Checks that `colors` has one entry per vertex of `mesh`.
pub(crate) fn check_colors(
    what: impl Into<String>,
    colors: &[Rgb],
    mesh: &TriMesh,
) -> Result<(), RenderError> {
    if colors.len() == mesh.n_vertices() {
        Ok(())
    } else {
        Err(RenderError::ColorCount {
            what: what.into(),
            found: colors.len(),
            expected: mesh.n_vertices(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bfm_mesh::Point3;

    fn strip(n: usize) -> TriMesh {
        let vertices = (0..n)
            .map(|i| Point3::new(i as f64, (i % 2) as f64, (i * i) as f64))
            .collect();
        let faces = (0..n as u32 - 2).map(|i| [i, i + 1, i + 2]).collect();
        TriMesh::new(vertices, faces).unwrap()
    }

    #[test]
    fn position_colors_are_monotone_spread_and_in_range() {
        let mesh = strip(9);
        let colors = position_colors(&mesh);
        assert_eq!(colors.len(), 9);
        // x and z increase with the index: red and blue strictly increase.
        for w in colors.windows(2) {
            assert!(w[0][0] < w[1][0] && w[0][2] < w[1][2], "{w:?}");
        }
        assert_eq!(colors[0][0], CHANNEL_RANGE.0 as u8);
        assert_eq!(colors[8][0], CHANNEL_RANGE.1 as u8);
        // y takes two values, tied vertices share their green.
        let greens: std::collections::BTreeSet<u8> = colors.iter().map(|c| c[1]).collect();
        assert_eq!(greens.len(), 2);
    }

    #[test]
    fn cdf_handles_ties_and_single_values() {
        assert_eq!(empirical_cdf(&[3.0, 1.0, 3.0]), vec![0.75, 0.0, 0.75]);
        assert_eq!(empirical_cdf(&[7.0]), vec![0.5]);
    }

    #[test]
    fn transfer_round_trip_through_a_permutation() {
        let colors_b: Vec<Rgb> = (0..6u8).map(|i| [i, 2 * i, 3 * i]).collect();
        let a_to_b = PointMap::new(vec![4, 0, 5, 1, 3, 2], 6).unwrap();
        let colors_a = transfer_colors(&colors_b, &a_to_b).unwrap();
        for (a, b) in a_to_b.iter().enumerate() {
            assert_eq!(colors_a[a], colors_b[b]);
        }
        let mut b_to_a = [0; 6];
        for (a, b) in a_to_b.iter().enumerate() {
            b_to_a[b] = a;
        }
        let b_to_a = PointMap::from_indices(b_to_a, 6).unwrap();
        assert_eq!(transfer_colors(&colors_a, &b_to_a).unwrap(), colors_b);
    }

    #[test]
    fn transfer_rejects_out_of_range_entries() {
        let map = PointMap::new(vec![0, 3], 4).unwrap();
        let err = transfer_colors(&[[0; 3]; 3], &map).unwrap_err();
        assert!(matches!(
            err,
            RenderError::IndexOutOfRange {
                entry: 1,
                index: 3,
                n_vertices: 3,
                ..
            }
        ));
        assert!(err.to_string().contains("entry 1 is vertex 3"));
    }

    #[test]
    fn pairs_first_wins_and_unreached_get_fill() {
        let colors_b = [[1, 1, 1], [2, 2, 2], [3, 3, 3]];
        let pairs = [(0, 2), (0, 1), (2, 0)];
        let colors = transfer_colors_by_pairs(&colors_b, &pairs, 4, UNMATCHED).unwrap();
        assert_eq!(colors, vec![[3, 3, 3], UNMATCHED, [1, 1, 1], UNMATCHED]);
        assert!(transfer_colors_by_pairs(&colors_b, &[(4, 0)], 4, UNMATCHED).is_err());
        assert!(transfer_colors_by_pairs(&colors_b, &[(0, 3)], 4, UNMATCHED).is_err());
    }
}
