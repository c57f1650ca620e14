//! Fast marching on triangle meshes (Kimmel & Sethian 1998) from intrinsic edge lengths,
//! with obtuse corners split by unfolding.

use bfm_mesh::{IntrinsicMesh, TriMesh};

use crate::error::GeodesicError;
use crate::front::FrontWorkspace;
use crate::solver::{check_index_range, check_output, check_scale, DistanceSolver};
use crate::source::Source;
use crate::stencil::{StencilTable, UnfoldStats, MAX_EDGES, MAX_TARGETS};
use crate::update::{nan_unless, PlanarWave, PointWave, Wave};

/// The two-neighbour update of a vertex from two accepted vertices of a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpdateRule {
    /// Kimmel–Sethian: the distance is locally linear in the triangle (a planar wavefront)
    /// with unit gradient; first-order accurate.
    PlanarFront,
    /// The two known distances locate a virtual point source in the unfolded plane (a
    /// circular wavefront, as in Novotni & Klein 2002); exact for point sources on flat
    /// meshes, and markedly more accurate near sources on curved ones.
    #[default]
    PointSource,
}

/// Options of [`FastMarching`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FastMarchingOptions {
    /// The triangle update.
    pub update: UpdateRule,
    /// Split obtuse corners by unfolding (Kimmel–Sethian); when off, obtuse triangles are
    /// updated like the others.
    pub unfold_obtuse: bool,
}

impl Default for FastMarchingOptions {
    fn default() -> Self {
        Self {
            update: UpdateRule::default(),
            unfold_obtuse: true,
        }
    }
}

/// Fast marching distance solver (see the crate docs for the algorithm).
///
/// Precomputes, for every vertex, the update stencils it supports (CSR rows grouped by update
/// edge), so a solve does no allocation and touches only the stencils, the workspace and the
/// output.
#[derive(Debug, Clone)]
pub struct FastMarching {
    mesh: IntrinsicMesh,
    options: FastMarchingOptions,
    stencils: StencilTable,
}

impl FastMarching {
    /// A solver with default options for the intrinsic mesh `mesh`.
    pub fn new(mesh: &IntrinsicMesh) -> Result<Self, GeodesicError> {
        Self::with_options(mesh, FastMarchingOptions::default())
    }

    /// A solver with default options for the edge lengths of `mesh`.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Self::new(&mesh.intrinsic())
    }

    /// A solver with the given options.
    pub fn with_options(
        mesh: &IntrinsicMesh,
        options: FastMarchingOptions,
    ) -> Result<Self, GeodesicError> {
        check_index_range("fast marching", mesh)?;
        check_scale("fast marching", mesh)?;
        Ok(Self {
            mesh: mesh.clone(),
            options,
            stencils: StencilTable::new(mesh, options.unfold_obtuse),
        })
    }

    /// The options the solver was built with.
    pub fn options(&self) -> FastMarchingOptions {
        self.options
    }

    /// How many obtuse corners the mesh has and how many were split by unfolding.
    pub fn unfold_stats(&self) -> UnfoldStats {
        self.stencils.stats()
    }

    /// The front propagation with the two-neighbour update `W`. With `CORRECT`, accepted
    /// vertices that a later update lowers are reopened (label correction); with `MULTI`,
    /// two-neighbour updates only combine supports reached from the same source.
    fn march<W: Wave, const CORRECT: bool, const MULTI: bool>(
        &self,
        front: &mut FrontWorkspace,
        dist: &mut [f64],
    ) {
        // per window: the wavefront of each update edge, then the candidate of each target
        let mut waves = [W::fit(0.0, f64::NAN, 0.0); MAX_EDGES];
        let mut candidates = [0.0; MAX_TARGETS];
        while let Some((s, ds)) = front.pop() {
            let origin = if MULTI { front.origin(s) } else { 0 };
            for (edges, targets) in self.stencils.windows(s) {
                // passes 1 (a wave per edge) and 2 (a candidate per target) are branch-free and
                // independent across edges and targets: the arithmetic is long (a division
                // and two square roots) and whether a neighbour is accepted or a
                // characteristic crosses is as good as random, so a branch here would stall
                // the pipeline on every misprediction
                for (wave, e) in waves.iter_mut().zip(edges) {
                    let o = e.other;
                    // two supports reached from different sources locate no single source
                    let same = !MULTI || front.origin(o) == origin;
                    let two_point = (e.c > 0.0) & front.is_accepted(o) & same;
                    // NaN when there is no second support
                    *wave = W::fit(ds, nan_unless(dist[o as usize], two_point), e.c);
                }
                for (d, t) in candidates.iter_mut().zip(targets) {
                    // `edge < MAX_EDGES` by construction; the mask spares the bounds check
                    let wave = waves[t.edge as usize & (MAX_EDGES - 1)].at(t);
                    let edge = ds + t.len;
                    // false for NaN (no two-point update): the edge update
                    *d = if wave < edge { wave } else { edge };
                }
                // pass 3: keep the candidates that beat the current distance; for an
                // accepted vertex, only a clear improvement (it was accepted before its
                // upwind triangle was complete: label correction), or none without correction
                for (&d, t) in candidates.iter().zip(targets) {
                    let v = t.vertex;
                    let accepted = front.is_accepted(v);
                    // one test for both cases, in arithmetic (the accepted flag is as good as
                    // random here): the bound is the distance, a little below it for an
                    // accepted vertex, or negative without correction
                    let drop = if CORRECT { REOPEN_TOLERANCE } else { 2.0 };
                    let factor = 1.0 - drop * f64::from(u8::from(accepted));
                    if d < dist[v as usize] * factor {
                        if accepted {
                            front.reopen(dist, v, d, origin);
                        } else {
                            front.improve(dist, v, d, origin);
                        }
                    }
                }
            }
        }
    }
}

/// Relative improvement above which an accepted vertex is reopened.
const REOPEN_TOLERANCE: f64 = 1e-9;

impl DistanceSolver for FastMarching {
    type Workspace = FrontWorkspace;

    fn name(&self) -> &'static str {
        "fmm"
    }

    fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    fn workspace(&self) -> FrontWorkspace {
        FrontWorkspace::new(self.n_vertices())
    }

    fn solve_into(
        &self,
        front: &mut FrontWorkspace,
        sources: &[Source],
        dist: &mut [f64],
    ) -> Result<(), GeodesicError> {
        check_output(dist, self.n_vertices())?;
        front.start(&self.mesh, sources, dist)?;
        // label correction suits the point-source update, whose values are exact distances
        // to a reconstructed source; the planar front keeps Kimmel–Sethian's label setting
        let multi = sources.len() > 1;
        match (self.options.update, multi) {
            (UpdateRule::PointSource, false) => self.march::<PointWave, true, false>(front, dist),
            (UpdateRule::PointSource, true) => self.march::<PointWave, true, true>(front, dist),
            (UpdateRule::PlanarFront, false) => self.march::<PlanarWave, false, false>(front, dist),
            (UpdateRule::PlanarFront, true) => self.march::<PlanarWave, false, true>(front, dist),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular fan of `k` triangles around a centre vertex 0.
    fn fan(k: usize) -> IntrinsicMesh {
        let side = 2.0 * (std::f64::consts::PI / k as f64).sin();
        let faces = (0..k)
            .map(|i| [0, 1 + i as u32, 1 + ((i + 1) % k) as u32])
            .collect();
        IntrinsicMesh::new(k + 1, faces, vec![[side, 1.0, 1.0]; k]).unwrap()
    }

    #[test]
    fn fan_distances() {
        let m = fan(6);
        let fmm = FastMarching::new(&m).unwrap();
        let d = fmm.distances(&[Source::vertex(0)]).unwrap();
        for x in &d[1..] {
            assert!((x - 1.0).abs() < 1e-12);
        }
        // from a rim vertex, the opposite rim vertex is 2 away (through the centre)
        let d = fmm.distances(&[Source::vertex(1)]).unwrap();
        assert!((d[4] - 2.0).abs() < 1e-9, "{}", d[4]);
        assert!((d[2] - 1.0).abs() < 1e-12 && (d[3] - 3f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn unreachable_vertices_are_infinite_and_bad_output_is_rejected() {
        let mut faces = fan(6).faces().to_vec();
        let mut lengths = fan(6).lengths().to_vec();
        faces.push([7, 8, 9]);
        lengths.push([1.0; 3]);
        let m = IntrinsicMesh::new(10, faces, lengths).unwrap();
        let fmm = FastMarching::new(&m).unwrap();
        let d = fmm.distances(&[Source::vertex(0)]).unwrap();
        assert!(d[7..].iter().all(|x| x.is_infinite()));
        let mut short = vec![0.0; 3];
        assert!(matches!(
            fmm.solve_into(&mut fmm.workspace(), &[Source::vertex(0)], &mut short),
            Err(GeodesicError::OutputSize { .. })
        ));
    }
}
