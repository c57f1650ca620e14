//! Intrinsic mollification (Sharp & Crane 2020, §4.5): lengthen every edge by the same
//! amount so that every triangle satisfies the triangle inequality with a margin.

use bfm_mesh::IntrinsicMesh;

use crate::operator::LaplaceError;

/// The default relative mollification factor `ε` of [`mollify`], that of the paper and of
/// the `robust_laplacian` package.
pub const DEFAULT_MOLLIFICATION: f64 = 1e-5;

/// The result of [`mollify`].
#[derive(Debug, Clone, PartialEq)]
pub struct Mollified {
    /// The mesh with every length increased by `delta`.
    pub mesh: IntrinsicMesh,
    /// The amount `δ ≥ 0` added to every edge length (0 when no triangle needed it).
    pub delta: f64,
}

/// Intrinsic mollification: adds the same `δ` to every edge length, `δ` the smallest value
/// such that every triangle satisfies the strict triangle inequality with margin
/// `ε · ℓ̄`:
///
/// `ℓᵢ + ℓⱼ − ℓₖ ≥ ε ℓ̄` for every face and every ordering of its sides, that is
/// `δ = max(0, max over faces and corners of ε ℓ̄ − (ℓᵢ + ℓⱼ − ℓₖ))`,
///
/// where `ε = relative_epsilon` ([`DEFAULT_MOLLIFICATION`] in the paper) and `ℓ̄` is the
/// mean of the faces' side lengths (each face side counted once, so an interior edge
/// counts twice; for a triangle soup this is the paper's mean edge length up to how
/// shared edges are weighted). Since the same `δ` goes to every edge, lengths shared by
/// several faces stay equal. Degenerate and near-degenerate triangles (collinear corners,
/// lengths violating the triangle inequality) become thin but valid ones with positive
/// area, while a mesh whose triangles all have the margin already is returned unchanged
/// (`δ = 0`, bit for bit). A triangle whose three sides are all zero gets sides of `δ`.
///
/// Fails with [`LaplaceError::InvalidMollification`] unless `relative_epsilon` is finite
/// and non-negative.
pub fn mollify(mesh: &IntrinsicMesh, relative_epsilon: f64) -> Result<Mollified, LaplaceError> {
    if !(relative_epsilon.is_finite() && relative_epsilon >= 0.0) {
        return Err(LaplaceError::InvalidMollification(relative_epsilon));
    }
    let lengths = mesh.lengths();
    if lengths.is_empty() {
        return Ok(Mollified {
            mesh: mesh.clone(),
            delta: 0.0,
        });
    }
    let mean = lengths.iter().flatten().sum::<f64>() / (3 * lengths.len()) as f64;
    let margin = relative_epsilon * mean;
    let delta = lengths
        .iter()
        .flat_map(|l| (0..3).map(move |k| l[(k + 1) % 3] + l[(k + 2) % 3] - l[k]))
        .fold(0.0f64, |d, slack| d.max(margin - slack));
    let mesh = if delta > 0.0 {
        let lengths = lengths.iter().map(|l| l.map(|x| x + delta)).collect();
        IntrinsicMesh::new(mesh.n_vertices(), mesh.faces().to_vec(), lengths)
            .expect("adding a finite positive δ keeps lengths finite and non-negative")
    } else {
        mesh.clone()
    };
    Ok(Mollified { mesh, delta })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn soup(lengths: Vec<[f64; 3]>) -> IntrinsicMesh {
        let faces = (0..lengths.len() as u32)
            .map(|f| [3 * f, 3 * f + 1, 3 * f + 2])
            .collect();
        IntrinsicMesh::new(3 * lengths.len(), faces, lengths).unwrap()
    }

    #[test]
    fn valid_triangles_are_untouched() {
        let m = soup(vec![[1.0, 1.0, 1.0], [0.5, 0.4, 0.3]]);
        let out = mollify(&m, DEFAULT_MOLLIFICATION).unwrap();
        assert_eq!(out.delta, 0.0);
        assert_eq!(out.mesh, m);
    }

    #[test]
    fn degenerate_triangles_get_the_margin_exactly() {
        // A flat triangle (slack 0), one violating the inequality (slack −1), a good one.
        let m = soup(vec![[2.0, 1.0, 1.0], [3.0, 1.0, 1.0], [1.0, 1.0, 1.0]]);
        let eps = 1e-3;
        let out = mollify(&m, eps).unwrap();
        let mean = 12.0 / 9.0;
        assert!((out.delta - (1.0 + eps * mean)).abs() < 1e-15);
        let mut worst = f64::INFINITY;
        for l in out.mesh.lengths() {
            for k in 0..3 {
                worst = worst.min(l[(k + 1) % 3] + l[(k + 2) % 3] - l[k]);
            }
        }
        assert!((worst - eps * mean).abs() < 1e-14, "{worst}");
        assert!(out.mesh.face_areas().iter().all(|&a| a > 0.0));
    }

    #[test]
    fn zero_factor_only_repairs_violations() {
        let flat = soup(vec![[2.0, 1.0, 1.0]]);
        assert_eq!(mollify(&flat, 0.0).unwrap().delta, 0.0);
        let bad = soup(vec![[3.0, 1.0, 1.0]]);
        assert_eq!(mollify(&bad, 0.0).unwrap().delta, 1.0);
    }

    #[test]
    fn invalid_factors_are_refused() {
        let m = soup(vec![[1.0; 3]]);
        for eps in [-1e-5, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                mollify(&m, eps),
                Err(LaplaceError::InvalidMollification(_))
            ));
        }
    }
}
