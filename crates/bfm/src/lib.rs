//! # bfm
//!
//! Balanced functional maps for non-rigid 3D shape correspondence. This facade re-exports
//! every stage of the pipeline under one name, so an application can depend on `bfm` alone;
//! libraries can instead pick the individual `bfm-*` crates.
//!
//! ```
//! use bfm::mesh::VertexAreaKind;
//! let sphere = bfm::shapes::icosphere(2);
//! let areas = sphere.vertex_areas(VertexAreaKind::MixedVoronoi);
//! assert_eq!(areas.len(), sphere.n_vertices());
//! ```

pub use bfm_assign as assign;
pub use bfm_descriptors as descriptors;
pub use bfm_eval as eval;
pub use bfm_fmap as fmap;
pub use bfm_geodesic as geodesic;
pub use bfm_io as io;
pub use bfm_laplace as laplace;
pub use bfm_mesh as mesh;
pub use bfm_pipeline as pipeline;
pub use bfm_refine as refine;
pub use bfm_render as render;
pub use bfm_shapes as shapes;
pub use bfm_spectral as spectral;

/// The traits of the plug-in points, so that their methods resolve with one import:
/// `use bfm::prelude::*;`.
///
/// ```
/// use bfm::prelude::*;
///
/// let sphere = bfm::shapes::icosphere(2);
/// let operator = bfm::laplace::Cotangent.assemble(&sphere)?;
/// let basis = bfm::spectral::ShiftInvertLanczos::default().solve(&operator, 4)?;
/// assert_eq!(basis.eigenvectors().ncols(), 4);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub mod prelude {
    pub use bfm_assign::PointMapRecovery;
    pub use bfm_descriptors::{Descriptor, GeodesicDistances};
    pub use bfm_fmap::Energy;
    pub use bfm_geodesic::DistanceSolver;
    pub use bfm_laplace::Discretization;
    pub use bfm_mesh::PointMap;
    pub use bfm_pipeline::{DistanceMethod, EnergyTerm, Progress, Refinement};
    pub use bfm_spectral::{Basis, Eigensolver};
}
