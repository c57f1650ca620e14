//! Extrinsic alignment: refinement of a point map in the product of the spectral embedding
//! and the 3D positions of both shapes, with N's positions carried onto M by a rigid motion
//! and a smooth deformation fitted to the current map (in the spirit of Smooth Shells,
//! Eisenberger, Lähner & Cremers, CVPR 2020, and of non-rigid ICP).

use bfm_assign::{AugmentedNearestNeighbor, PointMapRecovery, Search};
use bfm_fmap::{fmap_from_pointmap, Basis};
use bfm_mesh::PointMap;
use nalgebra::{Matrix3, Vector3};
use ndarray::{s, Array2, ArrayView2};

use crate::error::RefineError;
use crate::Refined;

/// Alternates between fitting N's positions to M and matching in the product embedding.
///
/// Each of the `iterations`, from the current point map `t: N → M`:
/// 1. the functional map `C` (`k × k`) of `t` ([`fmap_from_pointmap`]);
/// 2. the rotation and translation that best carry N's positions `x` onto their images
///    `y = X_M[t]` (mass-weighted Kabsch, a proper rotation: a mirror image is never
///    fitted), then the smooth deformation `Φ_N[:, :d] τ` of the rest, `τ = Φ_Nᵀ M_N
///    (y − R x − b)` on the first `d` basis functions, `d` growing linearly from 0 to
///    `k_deform` over the iterations (coarse to fine);
/// 3. the nearest neighbour of every vertex of N in the embedding `Φ_N` beside the fitted
///    positions, among `Φ_M Cᵀ` beside M's positions, the positions scaled by
///    `weight · √k` (the typical norm of a row of a `k`-function embedding of a unit-area
///    shape, so that the weight does not depend on `k`).
///
/// Both shapes should have unit area (the positions are compared as they are). Inputs:
/// bases of M and N (at least `k` functions), positions `x_m` (`n_M`) and `x_n` (`n_N`),
/// the starting point map `t0` (`n_N` entries). The result's `c` is the functional map of
/// the final point map.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtrinsicAlignment {
    /// Basis functions of the spectral part of the embedding.
    pub k: usize,
    /// Size of the deformation basis at the last iteration (0: rigid only).
    pub k_deform: usize,
    /// Weight of the positions against the spectral embedding.
    pub weight: f64,
    /// Number of fit-and-match iterations.
    pub iterations: usize,
}

impl Default for ExtrinsicAlignment {
    fn default() -> Self {
        Self {
            k: 100,
            k_deform: 20,
            weight: 1.0,
            iterations: 6,
        }
    }
}

impl ExtrinsicAlignment {
    /// Refines the point map `t0: N → M`.
    pub fn refine<BM, BN>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        x_m: &[[f64; 3]],
        x_n: &[[f64; 3]],
        t0: &PointMap,
    ) -> Result<Refined, RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
    {
        self.check(basis_m, basis_n, x_m, x_n, t0)?;
        let k = self.k;
        let phi_m = basis_m.eigenvectors().slice_move(s![.., ..k]);
        let phi_n = basis_n.eigenvectors().slice_move(s![.., ..k]);
        let scale = self.weight * (k as f64).sqrt();
        let mut step = AugmentedNearestNeighbor {
            features_m: Array2::from_shape_fn((x_m.len(), 3), |(v, j)| scale * x_m[v][j]),
            features_n: Array2::zeros((x_n.len(), 3)),
            search: Search::Auto,
        };
        let weights = basis_n.mass().vertex_weights();
        let mut t = t0.clone();
        let mut c = fmap_from_pointmap(basis_m, basis_n, &t, k, k)?;
        for it in 0..self.iterations {
            let d = if self.iterations > 1 {
                self.k_deform * it / (self.iterations - 1)
            } else {
                self.k_deform
            };
            step.features_n =
                fit_weighted(basis_n, x_n, x_m, &t, d, &weights)?.mapv_into(|v| scale * v);
            t = step.recover(phi_m, phi_n, c.view())?;
            c = fmap_from_pointmap(basis_m, basis_n, &t, k, k)?;
        }
        Ok(Refined {
            c,
            t,
            iterations: self.iterations,
        })
    }

    fn check<BM, BN>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        x_m: &[[f64; 3]],
        x_n: &[[f64; 3]],
        t0: &PointMap,
    ) -> Result<(), RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
    {
        let bad = |m: String| Err(RefineError::InvalidParameter(m));
        if self.k == 0 || self.k > basis_m.k().min(basis_n.k()) {
            return bad(format!(
                "extrinsic alignment on {} functions, the bases have {} (M) and {} (N)",
                self.k,
                basis_m.k(),
                basis_n.k()
            ));
        }
        if self.k_deform > basis_n.k() {
            return bad(format!(
                "deformation on {} functions, the basis of N has {}",
                self.k_deform,
                basis_n.k()
            ));
        }
        if !(self.weight.is_finite() && self.weight >= 0.0) {
            return bad(format!("extrinsic alignment weight {}", self.weight));
        }
        if x_m.len() != basis_m.n() || x_n.len() != basis_n.n() || t0.len() != basis_n.n() {
            return Err(RefineError::DimensionMismatch(format!(
                "positions of {} and {} vertices and a map of {} for bases of {} (M) and {} (N)",
                x_m.len(),
                x_n.len(),
                t0.len(),
                basis_m.n(),
                basis_n.n()
            )));
        }
        if t0.n_target() != basis_m.n() {
            return Err(RefineError::DimensionMismatch(format!(
                "the starting map goes into {} vertices, M has {}",
                t0.n_target(),
                basis_m.n()
            )));
        }
        if x_m.iter().chain(x_n).flatten().any(|v| !v.is_finite()) {
            return bad("non-finite positions".into());
        }
        Ok(())
    }
}

/// N's positions fitted to their images under `t`: the mass-weighted best rigid motion
/// ([`rigid_fit`]), then the residual low-passed to the first `d` basis functions of N and
/// added (`n_N × 3`).
pub fn fit_positions<B: Basis + ?Sized>(
    basis_n: &B,
    x_n: &[[f64; 3]],
    x_m: &[[f64; 3]],
    t: &PointMap,
    d: usize,
) -> Result<Array2<f64>, RefineError> {
    let weights = basis_n.mass().vertex_weights();
    fit_weighted(basis_n, x_n, x_m, t, d, &weights)
}

/// [`fit_positions`] with N's vertex weights (`M_N 1`) given.
fn fit_weighted<B: Basis + ?Sized>(
    basis_n: &B,
    x_n: &[[f64; 3]],
    x_m: &[[f64; 3]],
    t: &PointMap,
    d: usize,
    weights: &[f64],
) -> Result<Array2<f64>, RefineError> {
    let targets: Vec<[f64; 3]> = t.iter().map(|v| x_m[v]).collect();
    let (rotation, shift) = rigid_fit(x_n, &targets, weights);
    let moved = Array2::from_shape_fn((x_n.len(), 3), |(v, j)| {
        (rotation * Vector3::from(x_n[v]) + shift)[j]
    });
    if d == 0 {
        return Ok(moved);
    }
    let residual = Array2::from_shape_fn((x_n.len(), 3), |(v, j)| targets[v][j] - moved[[v, j]]);
    let tau = basis_n.project_first(residual.view(), d)?;
    let phi: ArrayView2<'_, f64> = basis_n.eigenvectors().slice_move(s![.., ..d]);
    Ok(moved + bfm_spectral::par_dot(phi, tau.view()))
}

/// How well a rigid motion and a smooth deformation explain the point map `t: N → M`: the
/// mass-weighted mean squared distance between N's positions fitted to their images
/// ([`fit_positions`] with `d` deformation functions) and those images `X_M[t]`. Positions
/// as in [`fit_positions`]; 0 for a map that is such a motion exactly.
pub fn fit_residual<B: Basis + ?Sized>(
    basis_n: &B,
    x_n: &[[f64; 3]],
    x_m: &[[f64; 3]],
    t: &PointMap,
    d: usize,
) -> Result<f64, RefineError> {
    let weights = basis_n.mass().vertex_weights();
    let fitted = fit_weighted(basis_n, x_n, x_m, t, d, &weights)?;
    let (mut total, mut weight) = (0.0, 0.0);
    for ((row, image), &w) in fitted.rows().into_iter().zip(t.iter()).zip(&weights) {
        let target = x_m[image];
        total += w * (0..3).map(|j| (row[j] - target[j]).powi(2)).sum::<f64>();
        weight += w;
    }
    Ok(if weight > 0.0 { total / weight } else { 0.0 })
}

/// The proper rotation `R` and translation `b` minimizing `Σ_v w_v ‖R x_v + b − y_v‖²`
/// (Kabsch / Umeyama without scale; the sign of the smallest singular direction is flipped
/// when the best orthogonal fit is a reflection). Identity when the weights sum to 0.
pub fn rigid_fit(x: &[[f64; 3]], y: &[[f64; 3]], w: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    let total: f64 = w.iter().sum();
    if total.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return (Matrix3::identity(), Vector3::zeros());
    }
    let mean = |p: &[[f64; 3]]| {
        p.iter()
            .zip(w)
            .fold(Vector3::zeros(), |s, (q, &wi)| s + Vector3::from(*q) * wi)
            / total
    };
    let (cx, cy) = (mean(x), mean(y));
    let mut h = Matrix3::zeros();
    for ((p, q), &wi) in x.iter().zip(y).zip(w) {
        h += (Vector3::from(*q) - cy) * (Vector3::from(*p) - cx).transpose() * wi;
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return (Matrix3::identity(), cy - cx);
    };
    let mut sign = Matrix3::identity();
    if (u * v_t).determinant() < 0.0 {
        sign[(2, 2)] = -1.0;
    }
    let rotation = u * sign * v_t;
    (rotation, cy - rotation * cx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn points() -> Vec<[f64; 3]> {
        (0..40)
            .map(|i| {
                let f = i as f64;
                [
                    f.sin() * 2.0,
                    (0.7 * f).cos(),
                    0.3 * (1.3 * f).sin() + 0.01 * f,
                ]
            })
            .collect()
    }

    #[test]
    fn rigid_fit_recovers_a_rotation_and_translation() {
        let x = points();
        let r = Rotation3::from_euler_angles(0.3, -1.1, 2.0).into_inner();
        let b = Vector3::new(1.0, -2.0, 0.5);
        let y: Vec<[f64; 3]> = x
            .iter()
            .map(|p| (r * Vector3::from(*p) + b).into())
            .collect();
        let w: Vec<f64> = (0..x.len()).map(|i| 1.0 + (i % 3) as f64).collect();
        let (rf, bf) = rigid_fit(&x, &y, &w);
        assert!((rf - r).norm() < 1e-9, "{rf} vs {r}");
        assert!((bf - b).norm() < 1e-9);
    }

    #[test]
    fn rigid_fit_of_a_mirror_image_is_a_proper_rotation() {
        let x = points();
        let y: Vec<[f64; 3]> = x.iter().map(|p| [p[0], p[1], -p[2]]).collect();
        let (r, _) = rigid_fit(&x, &y, &vec![1.0; x.len()]);
        assert!((r.determinant() - 1.0).abs() < 1e-9);
        // The flattest direction (z) is the one left unflipped: close to the identity
        // (not exactly: z is correlated with x and y in these points).
        assert!((r - Matrix3::identity()).norm() < 0.1, "{r}");
    }

    #[test]
    fn a_scrambled_self_map_is_restored() {
        use crate::subsample::tests::grid_mesh;
        use bfm_laplace::{Cotangent, Discretization};
        use bfm_spectral::{DenseSolver, Eigensolver};
        // A bumpy 9 × 9 grid of unit area, mapped to itself from a start with every
        // seventh vertex sent to a far vertex.
        let m = 9;
        let bump = |i: usize| {
            let (x, y) = ((i % m) as f64 / 8.0, (i / m) as f64 / 8.0);
            1.6 * (3.0 * x).sin() * (2.0 * y).cos()
        };
        let mesh = grid_mesh(m, bump).area_normalized();
        let basis = DenseSolver::default()
            .solve(&Cotangent.assemble(&mesh).unwrap(), 12)
            .unwrap();
        let x: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        let n = x.len();
        let start = (0..n).map(|i| if i % 7 == 0 { n - 1 - i } else { i });
        let start = PointMap::from_indices(start, n).unwrap();
        let align = ExtrinsicAlignment {
            k: 10,
            k_deform: 4,
            weight: 1.0,
            iterations: 4,
        };
        let refined = align.refine(&basis, &basis, &x, &x, &start).unwrap();
        assert_eq!(refined.t, PointMap::identity(n));
        assert_eq!(refined.c.dim(), (10, 10));
        // Inputs that do not fit are refused.
        let short = PointMap::from_indices(start.iter().take(n - 1), n).unwrap();
        assert!(align.refine(&basis, &basis, &x, &x, &short).is_err());
        let into_more = PointMap::new(start.as_slice().to_vec(), n + 1).unwrap();
        assert!(align.refine(&basis, &basis, &x, &x, &into_more).is_err());
        let wide = ExtrinsicAlignment {
            k: 13,
            ..align.clone()
        };
        assert!(wide.refine(&basis, &basis, &x, &x, &start).is_err());
    }

    #[test]
    fn a_rigid_motion_fits_exactly_and_a_scrambled_map_does_not() {
        use crate::subsample::tests::grid_mesh;
        use bfm_laplace::{Cotangent, Discretization};
        use bfm_spectral::{DenseSolver, Eigensolver};
        let m = 7;
        let mesh = grid_mesh(m, |i| 0.3 * ((i % m) as f64).sin()).area_normalized();
        let basis = DenseSolver::default()
            .solve(&Cotangent.assemble(&mesh).unwrap(), 8)
            .unwrap();
        let x: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        let r = Rotation3::from_euler_angles(0.4, 0.2, -1.0).into_inner();
        let moved: Vec<[f64; 3]> = x
            .iter()
            .map(|p| (r * Vector3::from(*p) + Vector3::new(0.5, 0.0, 2.0)).into())
            .collect();
        let identity = PointMap::identity(x.len());
        for d in [0, 4] {
            let exact = fit_residual(&basis, &x, &moved, &identity, d).unwrap();
            assert!(exact < 1e-20, "{exact}");
        }
        let reversed = PointMap::from_indices(identity.iter().rev(), x.len()).unwrap();
        let rigid = fit_residual(&basis, &x, &moved, &reversed, 0).unwrap();
        let deformed = fit_residual(&basis, &x, &moved, &reversed, 8).unwrap();
        assert!(rigid > 1e-3, "{rigid}");
        // More deformation functions explain more of it (the residual never grows).
        assert!(deformed <= rigid, "{deformed} > {rigid}");
    }

    #[test]
    fn rigid_fit_without_weight_is_the_identity() {
        let x = points();
        let (r, b) = rigid_fit(&x, &x, &vec![0.0; x.len()]);
        assert_eq!(r, Matrix3::identity());
        assert_eq!(b, Vector3::zeros());
    }
}
