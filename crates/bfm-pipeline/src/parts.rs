//! The parts that prepare a shape, replaceable by one's own: the discretization of a
//! mesh's Laplacian, its eigensolver and the method of its geodesic distances
//! ([`ShapeParts`]).

use std::fmt;
use std::sync::Arc;

use bfm_descriptors::GeodesicDistances;
use bfm_geodesic::{Dijkstra, FastMarching, GeodesicError, HeatMethod};
use bfm_laplace::Discretization;
use bfm_mesh::TriMesh;
use bfm_spectral::{Eigensolver, ShiftInvertLanczos};

/// A geodesic distance solver of any kind, as a prepared shape holds it.
pub type Distances = Box<dyn GeodesicDistances + Send>;

/// How a prepared shape gets its geodesic distances (the keypoints' distance functions and
/// their matching): a builder of a solver for the conditioned mesh.
pub trait DistanceMethod: Send + Sync {
    /// Short name (`fmm`, `dijkstra`, `heat`).
    fn name(&self) -> &'static str;

    /// The solver on `mesh` (the conditioned mesh: repaired, centred, unit area).
    fn build(&self, mesh: &TriMesh) -> Result<Distances, GeodesicError>;
}

/// The distance solvers of `bfm-geodesic` as [`DistanceMethod`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BuiltinDistances {
    /// First-order fast marching on the mesh ([`FastMarching`], the default).
    #[default]
    FastMarching,
    /// Shortest paths along the edges ([`Dijkstra`]; longer than the surface's).
    Dijkstra,
    /// The heat method of Crane et al. ([`HeatMethod`]).
    Heat,
}

impl DistanceMethod for BuiltinDistances {
    fn name(&self) -> &'static str {
        match self {
            Self::FastMarching => "fmm",
            Self::Dijkstra => "dijkstra",
            Self::Heat => "heat",
        }
    }

    fn build(&self, mesh: &TriMesh) -> Result<Distances, GeodesicError> {
        Ok(match self {
            Self::FastMarching => Box::new(FastMarching::from_mesh(mesh)?),
            Self::Dijkstra => Box::new(Dijkstra::from_mesh(mesh)?),
            Self::Heat => Box::new(HeatMethod::from_mesh(mesh)?),
        })
    }
}

/// The parts a shape is prepared with ([`crate::PreparedShape::with_parts`]): the
/// discretization of a mesh's Laplacian (`None`: the one [`crate::BasisOptions::laplacian`]
/// names; a point cloud always has the point-cloud Laplacian), the eigensolver of the
/// Laplacian (`None`: [`ShiftInvertLanczos`] seeded by [`crate::MatchOptions::seed`]) and
/// the distance method (default: fast marching).
#[derive(Clone)]
pub struct ShapeParts {
    /// The discretization of meshes, or `None` for the options' built-in one.
    pub discretization: Option<Arc<dyn Discretization + Send + Sync>>,
    /// The eigensolver, or `None` for the built-in one.
    pub eigensolver: Option<Arc<dyn Eigensolver + Send + Sync>>,
    /// The distance method.
    pub distances: Arc<dyn DistanceMethod>,
}

impl Default for ShapeParts {
    fn default() -> Self {
        Self {
            discretization: None,
            eigensolver: None,
            distances: Arc::new(BuiltinDistances::default()),
        }
    }
}

impl fmt::Debug for ShapeParts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let custom = |plugged: bool| if plugged { "custom" } else { "built-in" };
        f.debug_struct("ShapeParts")
            .field("discretization", &custom(self.discretization.is_some()))
            .field("eigensolver", &custom(self.eigensolver.is_some()))
            .field("distances", &self.distances.name())
            .finish()
    }
}

impl ShapeParts {
    /// The eigensolver these parts use with `seed` (the built-in one's start block).
    pub(crate) fn solver(&self, seed: u64) -> Arc<dyn Eigensolver + Send + Sync> {
        self.eigensolver.clone().unwrap_or_else(|| {
            Arc::new(ShiftInvertLanczos {
                seed,
                ..Default::default()
            })
        })
    }
}
