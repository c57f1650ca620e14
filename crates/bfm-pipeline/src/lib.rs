//! # bfm-pipeline
//!
//! The end-to-end matcher of bfm, fully automatic: for two shapes A and B, each a mesh or a
//! point cloud,
//!
//! 0. **input conditioning** ([`ConditionedMesh`]) — each mesh is repaired
//!    ([`bfm_mesh::repair`]: degenerate and duplicate faces, unreferenced vertices and all
//!    components but the largest by area are dropped), centred on its area-weighted
//!    centroid and scaled to unit area; every later stage works on these meshes, so the
//!    map does not depend on the units, position or pose of the inputs, and comes back
//!    on the input vertices (a dropped vertex of A takes the image of its nearest kept
//!    vertex); a point cloud has its duplicate points merged and is given the oriented
//!    mesh of its local triangulations ([`bfm_laplace::point_cloud_mesh`]), on which every
//!    later stage works beside the cloud's own Laplacian;
//! 1. **spectra** — the chosen Laplace–Beltrami discretization (for a cloud, the
//!    point-cloud Laplacian with [`BasisOptions::cloud_neighbors`]) and its first `basis.k`
//!    eigenpairs on both shapes (in parallel), plus a fast-marching solver;
//! 2. **descriptors** — the constraint functions ([`build_constraints`]): WKS (every
//!    `wks_stride`-th energy), HKS, geodesic distance functions of automatically matched
//!    persistence keypoints, indicators of matched salient regions, user landmarks; each
//!    column scaled to unit L² norm;
//! 3. **functional map** — `k_fmap × k_fmap`, from descriptor preservation, Laplacian
//!    commutativity, descriptor commutativity and the orientation-preserving term
//!    ([`fmap_problem`], minimized by [`minimize`]);
//! 4. **start search** — descriptor-free starting maps from the signs of the first
//!    eigenfunctions ([`sign_starts`]); each start, and the descriptor solve, is refined
//!    cheaply on a few samples and scored by the [`orientation_agreement`] of its map (the
//!    fraction of A's surface whose triangles keep their orientation on B: ≈ 1 for a
//!    correct map, ≈ 0 for a left/right flip) and by how well it carries the extrinsic
//!    shell detail over ([`detail_residual`]: it sees front/back rotations of a body,
//!    which the intrinsic energy does not) per fraction of B its map covers
//!    ([`bfm_assign::coverage`]: folds cover less); [`choose`] keeps one
//!    ([`StartSearch`]). When
//!    the chosen map agrees below [`SelectionRule::widen_below`], more sign starts and the
//!    descriptor solve with a stronger orientation term ([`StartOrigin::Oriented`]) are
//!    screened too, and the choice is made again. When the choice still agrees below
//!    [`SelectionRule::final_below`] and no independent start confirms it
//!    ([`needs_final_round`]), the [`final_round`] refines the best candidates fully, each
//!    also with its left/right flips repaired through B's intrinsic symmetry
//!    ([`repair_flips`], [`intrinsic_symmetry`]; a repaired map competes only if it covers
//!    as much of B, [`repair_competes`]), and chooses among the final maps. These are the
//!    search's [`Round`]s, plain data ([`rounds`] writes them down from the options;
//!    [`MatcherBuilder::rounds`] runs others);
//! 5. **point map** — balanced, nearest-neighbour or exact recovery of the chosen start;
//! 6. **refinement** — none, ICP, or ZoomOut up to `basis.k`;
//! 7. **extrinsic alignment** — the refined map in the spectral embedding beside the 3D
//!    positions of both unit-area shapes, A carried onto B by a proper rigid fit and a
//!    smooth deformation fitted to the map ([`extrinsic_alignment`]; off with
//!    `extrinsic_weight = 0`).
//!
//! A final map that hits too little of B is flagged as [`MatchResult::collapsed`]
//! ([`COLLAPSE_COVERAGE`]). Every stage reports to a [`Progress`] and is timed. Defaults
//! ([`MatchOptions`]) are chosen by measurement on the benchmarks (docs/experiments.md;
//! current numbers in docs/results.md). The output map goes from A to B: `map.target(v)`
//! is the vertex of B for vertex `v` of A (a [`PointMap`]). In the terms of the lower crates (`bfm-fmap`,
//! `bfm-refine`, `bfm-assign`: a point map `N → M`, a functional map `C` of `k_N × k_M`
//! from M to N), **B is M and A is N**: the pipeline's `C` takes coefficients on B to
//! coefficients on A, and its calls pass B's basis first.
//!
//! ```
//! use bfm_pipeline::{match_shapes, BasisOptions, MatchOptions, Silent, Stage};
//!
//! let pair = bfm_shapes::pose_pair(1000, 1)?;
//! let (a, b) = (pair.a.mesh(), pair.b.mesh());
//! let options = MatchOptions { basis: BasisOptions::sized(40, 20), ..Default::default() };
//! let result = match_shapes(a, b, &options, &mut Silent)?;
//! assert_eq!(result.map.len(), a.n_vertices());
//! assert_eq!(result.map.n_target(), b.n_vertices());
//! assert!(result.timings.seconds(Stage::Spectra) > 0.0);
//! assert!((0.0..=1.0).contains(&result.orientation_agreement));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod builder;
mod candidate;
mod constraints;
mod coverage;
mod detail;
mod error;
mod extrinsic;
mod final_round;
mod input;
mod matcher;
mod options;
mod orientation;
mod parts;
mod pointmap;
mod progress;
mod recovery;
mod result;
mod round;
mod search;
mod select;
mod shape;
mod solve;
mod starts;
mod surface;
mod symmetry;
mod validate;

pub use bfm_mesh::{PointMap, PointMapError};
pub use builder::MatcherBuilder;
pub use candidate::{CandidateScore, Screened, Start, StartOrigin};
pub use constraints::{
    build_constraints, build_constraints_with, ConstraintSummary, UserDescriptors,
};
pub use coverage::{collapsed, COLLAPSE_COVERAGE};
pub use detail::detail_residual;
pub use error::PipelineError;
pub use extrinsic::{extrinsic_alignment, ExtrinsicScore};
pub use final_round::{final_round, needs_final_round, repair_competes, FinalRound};
pub use input::{ConditionedMesh, Repairs};
pub use matcher::{match_prepared, match_shapes, Matcher};
pub use options::{
    descriptor_list, option_key, option_name, parse_count_or_off, parse_descriptor_list,
    BasisOptions, CandidateRank, ConfigError, DescriptorOptions, EnergyOptions, EnergyWeights,
    FmapSolverKind, LaplacianKind, MatchOptions, Preset, RecoveryKind, RefineKind, RefineOptions,
    SelectionRule, StartSearch, UnknownChoice, OPTION_NAMES,
};
pub use orientation::{face_orientations, orientation_agreement};
pub use parts::{BuiltinDistances, DistanceMethod, Distances, ShapeParts};
pub use pointmap::{point_map, refine, refine_chosen, BuiltinRefinement, Refinement};
pub use progress::{Progress, Silent, Stage, Timings};
pub use recovery::Recovery;
pub use result::MatchResult;
pub use round::{check_rounds, rounds, CandidateSource, Round, RoundRefinement, RoundTrigger};
pub use select::{choose, eligible, map_overlap, overlap_waived};
pub use shape::{Preparation, PreparedShape};
pub use solve::{
    fmap_energy, fmap_problem, fmap_problem_with, minimize, solve_fmap, EnergyTerm, UserTerms,
};
pub use starts::{candidate_score, oriented_start, screen, sign_starts, DUPLICATE_START_DISTANCE};
pub use surface::{laplace_operator, Surface};
pub use symmetry::{
    intrinsic_symmetry, repair_flips, repaired_start, FlipRepair, REVERSING_AGREEMENT,
};
pub use validate::{check_options, OPTION_FIELDS};
