//! The intrinsic view of a triangle mesh: connectivity plus one length per edge of each face.
//!
//! Algorithms that only need intrinsic geometry (cotangent Laplacians, fast marching,
//! intrinsic Delaunay flips) work on [`IntrinsicMesh`], so they run unchanged on an
//! intrinsic triangulation whose edges are not straight segments in space.
//!
//! **Convention:** `lengths[f][i]` is the length of the edge of face `f` *opposite* corner
//! `i`, i.e. the edge between corners `(i + 1) % 3` and `(i + 2) % 3`.

use crate::error::MeshError;
use crate::scale::unit_above;

/// How the area of a triangle is shared among its vertices when lumping a mass matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VertexAreaKind {
    /// One third of each incident triangle's area.
    Barycentric,
    /// Mixed Voronoi areas (Meyer, Desbrun, Schröder, Barr 2003): the Voronoi region inside
    /// non-obtuse triangles; for an obtuse triangle, half its area to the obtuse corner and a
    /// quarter to each other corner. Always non-negative and sums to the triangle's area.
    #[default]
    MixedVoronoi,
}

/// Connectivity plus per-face edge lengths (see the module docs for the convention).
#[derive(Debug, Clone, PartialEq)]
pub struct IntrinsicMesh {
    n_vertices: usize,
    faces: Vec<[u32; 3]>,
    lengths: Vec<[f64; 3]>,
}

impl IntrinsicMesh {
    /// Builds an intrinsic mesh, checking sizes, indices, and that lengths are finite and
    /// non-negative. Triangles violating the triangle inequality are allowed and treated as
    /// degenerate (zero area) by every measurement here.
    pub fn new(
        n_vertices: usize,
        faces: Vec<[u32; 3]>,
        lengths: Vec<[f64; 3]>,
    ) -> Result<Self, MeshError> {
        if lengths.len() != faces.len() {
            return Err(MeshError::SizeMismatch {
                what: "face edge lengths",
                found: lengths.len(),
                expected: faces.len(),
            });
        }
        for (f, face) in faces.iter().enumerate() {
            if let Some(&bad) = face.iter().find(|&&i| i as usize >= n_vertices) {
                return Err(MeshError::IndexOutOfRange {
                    face: f,
                    index: bad as u64,
                    n_vertices,
                });
            }
        }
        if let Some((face, l)) = lengths
            .iter()
            .enumerate()
            .find(|(_, l)| l.iter().any(|x| !x.is_finite() || *x < 0.0))
        {
            return Err(MeshError::InvalidLength { face, lengths: *l });
        }
        Ok(Self {
            n_vertices,
            faces,
            lengths,
        })
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Faces (vertex index triples).
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Per-face edge lengths, `lengths[f][i]` opposite corner `i`.
    pub fn lengths(&self) -> &[[f64; 3]] {
        &self.lengths
    }

    /// Area of face `f` from its edge lengths (Kahan's stable Heron formula); zero when the
    /// lengths violate the triangle inequality.
    pub fn face_area(&self, f: usize) -> f64 {
        triangle_area(self.lengths[f])
    }

    /// Areas of all faces.
    pub fn face_areas(&self) -> Vec<f64> {
        (0..self.faces.len()).map(|f| self.face_area(f)).collect()
    }

    /// Interior angle at corner `i` of face `f`, in radians (law of cosines, clamped).
    pub fn corner_angle(&self, f: usize, i: usize) -> f64 {
        corner_angle(self.lengths[f], i)
    }

    /// Lumped vertex areas (the diagonal of a lumped mass matrix).
    pub fn vertex_areas(&self, kind: VertexAreaKind) -> Vec<f64> {
        let mut areas = vec![0.0; self.n_vertices];
        for (face, &l) in self.faces.iter().zip(&self.lengths) {
            let shares = match kind {
                VertexAreaKind::Barycentric => {
                    let a = triangle_area(l) / 3.0;
                    [a, a, a]
                }
                VertexAreaKind::MixedVoronoi => mixed_voronoi_shares(l),
            };
            for (c, &v) in face.iter().enumerate() {
                areas[v as usize] += shares[c];
            }
        }
        areas
    }
}

/// Area of a triangle with side lengths `l` (Kahan's numerically stable Heron formula).
/// Returns 0 for lengths that violate the triangle inequality. Scale-safe: the lengths are
/// divided by the power of two above the longest before the product of four of them is
/// formed (exactly), so the area is correct whenever it is representable.
pub fn triangle_area(l: [f64; 3]) -> f64 {
    let (l, unit) = relative(l);
    let mut s = l;
    s.sort_by(|a, b| b.total_cmp(a)); // a >= b >= c
    let [a, b, c] = s;
    let p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if p > 0.0 {
        0.25 * p.sqrt() * unit * unit
    } else {
        0.0
    }
}

/// A triangle is *degenerate* when its area is at most `DEGENERATE_AREA_RATIO · ℓ_max²`
/// (`ℓ_max` its longest side), i.e. when its smallest angle or relative height is below
/// about `2·10⁻⁶`.
///
/// The threshold sits well above the area that rounding alone gives three collinear points:
/// lengths carrying a relative error `u` turn a flat triangle into one of area up to
/// `≈ ½√u · ℓ_max² ≈ 10⁻⁸ ℓ_max²`, whose cotangents (`≈ 10⁸`) would be pure noise.
/// Degenerate triangles (including those violating the triangle inequality) contribute
/// nothing to a cotangent Laplacian nor to its lumped mass, and [`crate::repair`] drops
/// them.
pub const DEGENERATE_AREA_RATIO: f64 = 1e-6;

/// Whether the triangle with side lengths `l` is degenerate (see [`DEGENERATE_AREA_RATIO`];
/// scale-free: the test is made on the lengths relative to the longest).
pub fn is_degenerate_triangle(l: [f64; 3]) -> bool {
    let (l, _) = relative(l);
    let longest = l[0].max(l[1]).max(l[2]);
    triangle_area(l) <= DEGENERATE_AREA_RATIO * longest * longest
}

/// The lengths divided by the power of two above the longest, and that power.
fn relative(l: [f64; 3]) -> ([f64; 3], f64) {
    let unit = unit_above(l[0].max(l[1]).max(l[2]));
    (l.map(|x| x / unit), unit)
}

/// Interior angle at corner `i` of a triangle with side lengths `l` (opposite convention).
pub fn corner_angle(l: [f64; 3], i: usize) -> f64 {
    let (l, _) = relative(l);
    let a = l[i];
    let b = l[(i + 1) % 3];
    let c = l[(i + 2) % 3];
    let denom = 2.0 * b * c;
    if denom <= 0.0 {
        return 0.0;
    }
    ((b * b + c * c - a * a) / denom).clamp(-1.0, 1.0).acos()
}

/// Shares of a triangle's area given to its three corners by the mixed Voronoi rule
/// (computed on the lengths relative to the longest, then scaled back).
fn mixed_voronoi_shares(l: [f64; 3]) -> [f64; 3] {
    let (l, unit) = relative(l);
    let area = triangle_area(l);
    if area <= 0.0 {
        return [0.0; 3];
    }
    let sq = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
    let scale = unit * unit;
    for i in 0..3 {
        if sq[i] > sq[(i + 1) % 3] + sq[(i + 2) % 3] {
            let mut shares = [0.25 * area * scale; 3];
            shares[i] = 0.5 * area * scale;
            return shares;
        }
    }
    // cot of angle at corner k = (sq[k+1] + sq[k+2] - sq[k]) / (4 area)
    let cot = |k: usize| (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) / (4.0 * area);
    let mut shares = [0.0; 3];
    for i in 0..3 {
        let j = (i + 1) % 3;
        let k = (i + 2) % 3;
        // edges at corner i: i–j (opposite k, length² sq[k]) and i–k (opposite j).
        shares[i] = 0.125 * (sq[k] * cot(k) + sq[j] * cot(j)) * scale;
    }
    shares
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_triangle() {
        let l = [2f64.sqrt(), 1.0, 1.0]; // right angle at corner 0
        assert!((triangle_area(l) - 0.5).abs() < 1e-15);
        assert!((corner_angle(l, 0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((corner_angle(l, 1) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let s = mixed_voronoi_shares(l);
        assert!((s.iter().sum::<f64>() - 0.5).abs() < 1e-14);
    }

    #[test]
    fn degenerate_triangles_have_zero_area() {
        assert_eq!(triangle_area([2.0, 1.0, 1.0]), 0.0);
        assert_eq!(triangle_area([3.0, 1.0, 1.0]), 0.0);
        assert_eq!(mixed_voronoi_shares([3.0, 1.0, 1.0]), [0.0; 3]);
    }

    #[test]
    fn mixed_voronoi_equilateral_is_a_third() {
        let s = mixed_voronoi_shares([1.0; 3]);
        let a = triangle_area([1.0; 3]);
        for x in s {
            assert!((x - a / 3.0).abs() < 1e-14);
        }
    }

    #[test]
    fn obtuse_rule() {
        let l = [1.9, 1.0, 1.0];
        let a = triangle_area(l);
        let s = mixed_voronoi_shares(l);
        assert!((s[0] - a / 2.0).abs() < 1e-14 && (s[1] - a / 4.0).abs() < 1e-14);
    }
}
