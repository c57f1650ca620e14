//! The extrinsic detail of a surface over its smooth shell: how far each vertex lies
//! above or below the surface reconstructed from the first `k` basis functions.

use ndarray::{s, Array2};

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{at_least_one, check_finite, DescriptorError};

/// The signed normal offset of each vertex from the *smooth shell* of its shape, divided
/// by `√area`: `d(v) = ⟨x(v) − x_k(v), n(v)⟩ / √A`, where `x_k = Φ_k Φ_kᵀ M x` are the
/// coordinates low-passed to the first `k` basis functions (the shells of Eisenberger,
/// Lähner & Cremers, "Smooth Shells", CVPR 2020) and `n` the area-weighted vertex normal.
///
/// Noses, toes, ears and fingers stand out of the shell (positive), the hollows between
/// them lie below it (negative). Unlike the intrinsic descriptors it is not symmetric
/// under a rotation of a body that swaps its front and back, yet it is invariant under
/// rigid motions (the low pass commutes with them; the constant function is in the basis)
/// and under uniform scaling, and changes only near the joints under articulation. The
/// start search scores candidate maps by how well they carry it over
/// (`bfm_pipeline::CandidateScore::detail`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShellDetail {
    /// Basis functions of the shell (1 ≤ k ≤ the basis size).
    pub k: usize,
}

impl Default for ShellDetail {
    /// The shell of 20 functions: the limbs and the trunk, but not the face or the feet.
    fn default() -> Self {
        Self { k: 20 }
    }
}

impl Descriptor for ShellDetail {
    fn name(&self) -> &'static str {
        "detail"
    }

    /// An `n × 1` matrix.
    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        at_least_one("shell k", self.k)?;
        let (mesh, basis) = (context.mesh(), context.basis());
        if self.k > basis.k() {
            return Err(DescriptorError::DimensionMismatch(format!(
                "a shell of {} functions from a basis of {}",
                self.k,
                basis.k()
            )));
        }
        let n = mesh.n_vertices();
        let coordinates = Array2::from_shape_fn((n, 3), |(v, d)| mesh.vertices()[v][d]);
        let coefficients = basis.project_first(coordinates.view(), self.k)?;
        let shell = basis
            .eigenvectors()
            .slice(s![.., ..self.k])
            .dot(&coefficients);
        let scale = mesh.total_area().sqrt();
        let normals = mesh.vertex_normals();
        let detail = Array2::from_shape_fn((n, 1), |(v, _)| {
            (0..3)
                .map(|d| (coordinates[[v, d]] - shell[[v, d]]) * normals[v][d])
                .sum::<f64>()
                / scale
        });
        check_finite(detail.iter(), "shell detail")?;
        Ok(detail)
    }
}
