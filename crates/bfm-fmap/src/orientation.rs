//! The orientation-aware operator of Ren et al. 2018, projected in a basis.

use bfm_mesh::{TriMesh, Vector3};
use bfm_spectral::Basis;
use ndarray::{Array2, ArrayView1, Axis};

use crate::error::FmapError;
use crate::terms::check_k;

/// The operator `g ↦ ⟨n × ∇f, ∇g⟩` of a descriptor `f` (one value per vertex) in the first
/// `k` functions of `basis` (`k × k`), for the orientation-preserving term of Ren et al.
/// 2018 (use it in an [`crate::OperatorCommutativity`]).
///
/// Discretization: `f` and `g` are piecewise linear, so on face `t` (unit normal `n_t`,
/// area `a_t`) `∇f_t` is constant and the field is `X_t = n_t × ∇f_t / |∇f_t|` — normalized
/// to unit length as in the reference code of Ren et al. (faces where `f` is constant get
/// no field), so the term weighs every descriptor alike whatever its scale. The operator is
/// integrated against the hat functions, `W[v, w] = Σ_{t ∋ v} a_t/3 · ⟨X_t, ∇φ_w^t⟩`,
/// turned into pointwise values by the barycentric vertex areas `A` and projected like any
/// function: `Φᵀ M A⁻¹ W Φ`. Zero-area faces are skipped.
pub fn orientation_operator<B: Basis + ?Sized>(
    mesh: &TriMesh,
    basis: &B,
    f: ArrayView1<'_, f64>,
    k: usize,
) -> Result<Array2<f64>, FmapError> {
    check_k(k, basis.k(), "the basis")?;
    let n = mesh.n_vertices();
    if basis.n() != n || f.len() != n {
        return Err(FmapError::DimensionMismatch(format!(
            "mesh has {n} vertices, basis {}, descriptor {}",
            basis.n(),
            f.len()
        )));
    }
    if f.iter().any(|v| !v.is_finite()) {
        return Err(FmapError::NonFinite("descriptor function"));
    }
    let phi = basis.eigenvectors();
    // Row-major copies: the face loop reads and writes the rows of its corners.
    let phi_rows: Vec<f64> = phi
        .slice_axis(Axis(1), (..k).into())
        .rows()
        .into_iter()
        .flatten()
        .copied()
        .collect();
    let f_scale = f
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut integrated = vec![0.0; n * k];
    let mut areas = vec![0.0; n];
    let mut s = vec![0.0; k];
    for face in mesh.faces() {
        let idx = face.map(|v| v as usize);
        let p = idx.map(|v| mesh.vertices()[v].coords);
        let cross = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let double_area = cross.norm();
        if double_area <= 0.0 || !double_area.is_finite() {
            continue;
        }
        let third = double_area / 6.0;
        // The barycentric areas belong to the mesh, not to `f`: every face counts, also
        // those where `f` is constant (as a region indicator is away from its region).
        for &v in &idx {
            areas[v] += third;
        }
        let normal = cross / double_area;
        // ∇φ_c = n × e_c / (2a), e_c the edge opposite corner c, counter-clockwise.
        let hat: [Vector3<f64>; 3] =
            std::array::from_fn(|c| normal.cross(&(p[(c + 2) % 3] - p[(c + 1) % 3])) / double_area);
        let grad_f: Vector3<f64> = (0..3).map(|c| hat[c] * f[idx[c]]).sum();
        let length = grad_f.norm();
        if length <= f64::EPSILON * f_scale {
            continue;
        }
        let field = normal.cross(&(grad_f / length));
        let weights = hat.map(|h| field.dot(&h));
        let rows = idx.map(|v| &phi_rows[v * k..(v + 1) * k]);
        for (l, x) in s.iter_mut().enumerate() {
            *x = third
                * (weights[0] * rows[0][l] + weights[1] * rows[1][l] + weights[2] * rows[2][l]);
        }
        for &v in &idx {
            for (dst, &x) in integrated[v * k..(v + 1) * k].iter_mut().zip(&s) {
                *dst += x;
            }
        }
    }
    if let Some(vertex) = areas.iter().position(|&a| a <= 0.0) {
        return Err(FmapError::DegenerateMesh(format!(
            "vertex {vertex} has no face of positive area"
        )));
    }
    for (row, a) in integrated.chunks_exact_mut(k).zip(&areas) {
        row.iter_mut().for_each(|x| *x /= *a);
    }
    let integrated = Array2::from_shape_vec((n, k), integrated).expect("n × k values, row-major");
    Ok(basis.project_first(integrated.view(), k)?)
}
