//! [`MatcherBuilder`]: a [`Matcher`] from options and the parts plugged into its stages.

use std::sync::Arc;

use bfm_assign::PointMapRecovery;
use bfm_descriptors::Descriptor;
use bfm_laplace::Discretization;
use bfm_spectral::Eigensolver;

use crate::matcher::{Matcher, Plugged, PluggedRefinement};
use crate::options::MatchOptions;
use crate::parts::DistanceMethod;
use crate::pointmap::Refinement;
use crate::recovery::Recovery;
use crate::round::Round;
use crate::solve::EnergyTerm;

impl Matcher {
    /// A builder starting from the default options and the built-in parts.
    pub fn builder() -> MatcherBuilder {
        MatcherBuilder::default()
    }
}

/// Builds a [`Matcher`]: the options, then any part to replace.
///
/// ```
/// use bfm_assign::NearestNeighbor;
/// use bfm_pipeline::MatcherBuilder;
///
/// let matcher = MatcherBuilder::default().recovery(NearestNeighbor::default()).build();
/// assert_eq!(matcher.recovery().method().name(), "nn");
/// ```
#[derive(Debug, Clone, Default)]
pub struct MatcherBuilder {
    options: MatchOptions,
    recovery: Option<Recovery>,
    plugged: Plugged,
}

impl MatcherBuilder {
    /// The options (default: [`MatchOptions::default`]); the built-in parts they name are
    /// used where no part is plugged in.
    pub fn options(mut self, options: MatchOptions) -> Self {
        self.options = options;
        self
    }

    /// The point-map recovery, in place of [`MatchOptions::recovery`]'s: it recovers the
    /// initial, screened and final point maps ([`Recovery::Method`]).
    pub fn recovery(mut self, method: impl PointMapRecovery + Send + 'static) -> Self {
        self.recovery = Some(Recovery::custom(method));
        self
    }

    /// A descriptor family of one's own, appended to the built-in families of
    /// [`crate::DescriptorOptions::kinds`] as constraint columns ([`crate::UserDescriptors`]);
    /// call it once per family.
    pub fn descriptor(mut self, descriptor: impl Descriptor + Send + Sync + 'static) -> Self {
        self.plugged.descriptors.0.push(Arc::new(descriptor));
        self
    }

    /// The discretization of both shapes' Laplacians when they are meshes, in place of the
    /// one [`crate::BasisOptions::laplacian`] names ([`crate::ShapeParts::discretization`]; a point
    /// cloud keeps the point-cloud Laplacian). Shapes prepared with it record no Laplacian
    /// ([`crate::Preparation::laplacian`]).
    pub fn discretization(
        mut self,
        discretization: impl Discretization + Send + Sync + 'static,
    ) -> Self {
        self.plugged.parts.discretization = Some(Arc::new(discretization));
        self
    }

    /// The eigensolver of both shapes' Laplacians, in place of the built-in shift-invert
    /// Lanczos ([`crate::ShapeParts::eigensolver`]): it must return the `k` smallest eigenpairs,
    /// orthonormal for the operator's mass.
    pub fn eigensolver(mut self, solver: impl Eigensolver + Send + Sync + 'static) -> Self {
        self.plugged.parts.eigensolver = Some(Arc::new(solver));
        self
    }

    /// The geodesic distances of both shapes, in place of fast marching
    /// ([`crate::ShapeParts::distances`]; the built-in others are [`crate::BuiltinDistances`]).
    pub fn distances(mut self, method: impl DistanceMethod + 'static) -> Self {
        self.plugged.parts.distances = Arc::new(method);
        self
    }

    /// A term of one's own in the functional-map energy, added to the built-in terms at its
    /// own weight ([`EnergyTerm`]); call it once per term.
    pub fn energy(mut self, term: impl EnergyTerm + 'static) -> Self {
        self.plugged.terms.0.push(Arc::new(term));
        self
    }

    /// The rounds of the start search, in place of those the options describe
    /// ([`crate::rounds`]); the search's other settings ([`crate::StartSearch`]: samples, steps,
    /// the selection rule) still apply, and it must be on. Checked when a match starts
    /// ([`Matcher::rounds`]).
    pub fn rounds(mut self, rounds: Vec<Round>) -> Self {
        self.plugged.rounds = Some(rounds);
        self
    }

    /// The refinement of every candidate and of the final map, in place of the built-in one
    /// ([`crate::Refinement`]; the start search's screening calls it with the screening's
    /// reduced options, [`crate::MatchOptions::screening`]).
    pub fn refinement(mut self, refinement: impl Refinement + 'static) -> Self {
        self.plugged.refinement = Some(PluggedRefinement(Arc::new(refinement)));
        self
    }

    /// The matcher.
    pub fn build(self) -> Matcher {
        let mut matcher = Matcher::from(self.options);
        if let Some(recovery) = self.recovery {
            matcher.recovery = recovery;
        }
        matcher.plugged = self.plugged;
        matcher
    }
}
