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
    OrientationOperators::new(mesh, basis, k)?.operator(f)
}

/// [`orientation_operator`] for many functions on one mesh: the basis rows, every face's
/// normal, area and hat-function gradients and the barycentric vertex areas are computed
/// once, and each [`OrientationOperators::operator`] only runs the face loop of its
/// function and the projection (`k × k`, the same values as [`orientation_operator`]).
pub struct OrientationOperators<'a, B: ?Sized> {
    basis: &'a B,
    k: usize,
    /// The first `k` basis functions, row after row (`n × k`): the face loop reads and
    /// writes the rows of its corners.
    phi_rows: Vec<f64>,
    /// The faces of positive area.
    faces: Vec<FaceGeometry>,
    /// The barycentric vertex areas (all positive).
    areas: Vec<f64>,
}

/// What the face loop needs of one face of positive area.
struct FaceGeometry {
    corners: [usize; 3],
    /// A third of the area.
    third: f64,
    normal: Vector3<f64>,
    /// The gradients of the corners' hat functions.
    hat: [Vector3<f64>; 3],
}

impl<'a, B: Basis + ?Sized> OrientationOperators<'a, B> {
    /// The per-mesh part, for operators in the first `k` functions of `basis` (on the
    /// vertices of `mesh`). A vertex without a face of positive area is an error.
    pub fn new(mesh: &TriMesh, basis: &'a B, k: usize) -> Result<Self, FmapError> {
        check_k(k, basis.k(), "the basis")?;
        let n = mesh.n_vertices();
        if basis.n() != n {
            return Err(FmapError::DimensionMismatch(format!(
                "mesh has {n} vertices, basis {}",
                basis.n()
            )));
        }
        let phi_rows: Vec<f64> = basis
            .eigenvectors()
            .slice_axis(Axis(1), (..k).into())
            .rows()
            .into_iter()
            .flatten()
            .copied()
            .collect();
        let mut areas = vec![0.0; n];
        let mut faces = Vec::with_capacity(mesh.n_faces());
        for face in mesh.faces() {
            let corners = face.map(|v| v as usize);
            let p = corners.map(|v| mesh.vertices()[v].coords);
            let cross = (p[1] - p[0]).cross(&(p[2] - p[0]));
            let double_area = cross.norm();
            if double_area <= 0.0 || !double_area.is_finite() {
                continue;
            }
            let third = double_area / 6.0;
            // The barycentric areas belong to the mesh, not to a function: every face
            // counts, also those where the function is constant.
            for &v in &corners {
                areas[v] += third;
            }
            let normal = cross / double_area;
            // ∇φ_c = n × e_c / (2a), e_c the edge opposite corner c, counter-clockwise.
            let hat = std::array::from_fn(|c| {
                normal.cross(&(p[(c + 2) % 3] - p[(c + 1) % 3])) / double_area
            });
            faces.push(FaceGeometry {
                corners,
                third,
                normal,
                hat,
            });
        }
        if let Some(vertex) = areas.iter().position(|&a| a <= 0.0) {
            return Err(FmapError::DegenerateMesh(format!(
                "vertex {vertex} has no face of positive area"
            )));
        }
        Ok(Self {
            basis,
            k,
            phi_rows,
            faces,
            areas,
        })
    }

    /// The operator of `f` (one value per vertex): `k × k`.
    pub fn operator(&self, f: ArrayView1<'_, f64>) -> Result<Array2<f64>, FmapError> {
        let (n, k) = (self.areas.len(), self.k);
        if f.len() != n {
            return Err(FmapError::DimensionMismatch(format!(
                "descriptor has {} values, the mesh {n} vertices",
                f.len()
            )));
        }
        if f.iter().any(|v| !v.is_finite()) {
            return Err(FmapError::NonFinite("descriptor function"));
        }
        let f_scale = f
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let mut integrated = vec![0.0; n * k];
        let mut s = vec![0.0; k];
        for face in &self.faces {
            let (idx, hat) = (face.corners, &face.hat);
            let grad_f: Vector3<f64> = (0..3).map(|c| hat[c] * f[idx[c]]).sum();
            let length = grad_f.norm();
            if length <= f64::EPSILON * f_scale {
                continue;
            }
            let field = face.normal.cross(&(grad_f / length));
            let weights = hat.map(|h| field.dot(&h));
            let rows = idx.map(|v| &self.phi_rows[v * k..(v + 1) * k]);
            for (l, x) in s.iter_mut().enumerate() {
                *x = face.third
                    * (weights[0] * rows[0][l] + weights[1] * rows[1][l] + weights[2] * rows[2][l]);
            }
            for &v in &idx {
                for (dst, &x) in integrated[v * k..(v + 1) * k].iter_mut().zip(&s) {
                    *dst += x;
                }
            }
        }
        for (row, a) in integrated.chunks_exact_mut(k).zip(&self.areas) {
            row.iter_mut().for_each(|x| *x /= *a);
        }
        let integrated =
            Array2::from_shape_vec((n, k), integrated).expect("n × k values, row-major");
        Ok(self.basis.project_first(integrated.view(), k)?)
    }
}
