//! Left/right flips repaired through the intrinsic symmetry of the target shape.
//!
//! A map between two bodies that is right on the trunk but sends A's left leg onto B's
//! right leg turns the leg's triangles inside out on B ([`face_orientations`]). Composing
//! the map there with B's own left/right symmetry `S_B` puts the leg back on the correct
//! side, and keeps the rest. This is the symmetric-flip repair of BCICP (Ren, Poulenard,
//! Wonka & Ovsjanikov 2018, "Continuous and orientation-preserving correspondences via
//! functional maps"), with the flipped region found by the orientation of the mapped
//! triangles, low-passed on A's basis so that it is a union of whole parts.

use bfm_assign::NearestNeighbor;
use bfm_fmap::fmap_from_pointmap;
use bfm_mesh::PointMap;
use bfm_spectral::Basis;
use ndarray::{s, Array2};
use rayon::prelude::*;

use crate::candidate::{Start, StartOrigin};
use crate::detail::detail_residual;
use crate::error::PipelineError;
use crate::options::MatchOptions;
use crate::orientation::{face_orientations, orientation_agreement};
use crate::pointmap::{point_map, refine};
use crate::recovery::Recovery;
use crate::shape::PreparedShape;
use crate::starts::SignUpsampler;

/// A self-map counts as orientation-reversing when its [`orientation_agreement`] lies
/// below this.
pub const REVERSING_AGREEMENT: f64 = 0.3;

/// The intrinsic, orientation-reversing self-symmetry of `shape` (its left/right mirror
/// for a body) as a point map on all its vertices, or `None` when the sign search finds no
/// orientation-reversing self-map.
///
/// A symmetric shape's eigenfunctions are even or odd under its symmetry, so the
/// symmetry's functional map is close to `diag(±1)` on the first ones (Ovsjanikov, Sun &
/// Guibas 2008, "Global intrinsic symmetries of shapes"). Every sign choice but the
/// identity on the constant function and the next `m = search.sign_functions` is
/// upsampled by ZoomOut to `basis.k_fmap` functions (as the sign starts are); among the
/// orientation-reversing self-maps, the one that carries the shell detail over best per
/// covered fraction of the shape (a symmetry is a bijection; by the coverage alone when
/// the shape was prepared without its detail) is refined like a screened candidate.
///
/// The symmetry is kept with the shape: matching it as B again with the same options
/// (landmarks aside) finds it at once.
pub fn intrinsic_symmetry(
    shape: &PreparedShape,
    options: &MatchOptions,
) -> Result<Option<PointMap>, PipelineError> {
    shape
        .symmetry
        .get_or_compute(options, || compute_symmetry(shape, options))
}

/// [`intrinsic_symmetry`], computed.
fn compute_symmetry(
    shape: &PreparedShape,
    options: &MatchOptions,
) -> Result<Option<PointMap>, PipelineError> {
    let search = &options.search;
    let k = options.basis.k_fmap;
    let m = search.sign_functions.min(k.saturating_sub(1));
    if m == 0 {
        return Ok(None);
    }
    let upsampler = SignUpsampler::new(shape, shape, k, m, 1.0, search);
    let plain = NearestNeighbor::default();
    let scored = (1..1u32 << m)
        .into_par_iter()
        .map(|signs| {
            let c = upsampler.upsample(shape, shape, signs)?;
            let map = point_map(shape, shape, c.view(), &plain)?;
            let agreement = orientation_agreement(shape.mesh(), shape.mesh(), &map);
            let detail = detail_residual(shape, shape, &map);
            let detail = if detail.is_nan() { 1.0 } else { detail };
            Ok((agreement, detail / map.coverage(), c))
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    let Some((_, _, c)) = scored
        .into_iter()
        .filter(|(agreement, _, _)| *agreement < REVERSING_AGREEMENT)
        .min_by(|x, y| x.1.total_cmp(&y.1))
    else {
        return Ok(None);
    };
    let (_, map) = refine(
        shape,
        shape,
        c.view(),
        &options.screening(),
        &Recovery::NearestNeighbor,
    )?;
    let reversing = orientation_agreement(shape.mesh(), shape.mesh(), &map) < REVERSING_AGREEMENT;
    Ok(reversing.then_some(map))
}

/// A point map with its flipped parts repaired ([`repair_flips`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FlipRepair {
    /// The repaired map A → B.
    pub map: PointMap,
    /// The fraction of A's area found flipped and sent through the symmetry (barycentric
    /// vertex areas; 0 when nothing was repaired).
    pub flipped_area: f64,
}

/// `map` (A → B) with its flipped parts composed with `symmetry` (B → B): where the
/// orientation of A's mapped triangles, averaged per vertex (area-weighted, +1 kept, −1
/// turned inside out) and low-passed to A's first `smooth_k` basis functions, is
/// negative, vertex `v` goes to `symmetry[map[v]]` instead of `map[v]`.
pub fn repair_flips(
    a: &PreparedShape,
    b: &PreparedShape,
    map: &PointMap,
    symmetry: &PointMap,
    smooth_k: usize,
) -> Result<FlipRepair, PipelineError> {
    let n = a.mesh().n_vertices();
    let (mut signed, mut total) = (vec![0.0; n], vec![0.0; n]);
    let orientations = face_orientations(a.mesh(), b.mesh(), map);
    for ((face, sign), area) in a
        .mesh()
        .faces()
        .iter()
        .zip(orientations)
        .zip(a.mesh().face_areas())
    {
        let value = match sign {
            Some(true) => area,
            Some(false) => -area,
            None => 0.0,
        };
        for &v in face {
            signed[v as usize] += value;
            total[v as usize] += area;
        }
    }
    let local = Array2::from_shape_fn((n, 1), |(v, _)| {
        if total[v] > 0.0 {
            signed[v] / total[v]
        } else {
            0.0
        }
    });
    let k = smooth_k.clamp(1, a.basis.k());
    let coefficients = a
        .basis
        .project_first(local.view(), k)
        .map_err(|source| PipelineError::Spectral { shape: 'A', source })?;
    let smooth = a.basis.eigenvectors().slice(s![.., ..k]).dot(&coefficients);
    let mut flipped_area = 0.0;
    let repaired = map.iter().enumerate().map(|(v, w)| {
        if w < symmetry.len() && smooth[[v, 0]] < 0.0 {
            flipped_area += total[v];
            symmetry.target(w)
        } else {
            w
        }
    });
    let map = PointMap::from_indices(repaired, map.n_target())?;
    let area: f64 = total.iter().sum();
    Ok(FlipRepair {
        map,
        flipped_area: if area > 0.0 { flipped_area / area } else { 0.0 },
    })
}

/// The start of [`StartOrigin::Repaired`]: the `k_fmap × k_fmap` functional map of the
/// repaired point map `repaired` (A → B, [`repair_flips`]).
pub fn repaired_start(
    a: &PreparedShape,
    b: &PreparedShape,
    repaired: &PointMap,
    options: &MatchOptions,
) -> Result<Start, PipelineError> {
    let k = options.basis.k_fmap;
    Ok(Start {
        c: fmap_from_pointmap(&b.basis, &a.basis, repaired, k, k)?,
        origin: StartOrigin::Repaired,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::BasisOptions;
    use bfm_mesh::{Point3, TriMesh};

    /// An ellipsoid with three distinct axes: mirror-symmetric in each coordinate plane.
    fn ellipsoid() -> TriMesh {
        let sphere = bfm_shapes::icosphere(3);
        let points = sphere
            .vertices()
            .iter()
            .map(|p| Point3::new(1.0 * p.x, 0.75 * p.y, 0.5 * p.z))
            .collect();
        sphere.with_vertices(points).expect("same connectivity")
    }

    /// The vertex of `mesh` nearest to `p`.
    fn nearest(mesh: &TriMesh, p: Point3<f64>) -> usize {
        let points = mesh.vertices();
        (0..points.len())
            .min_by(|&i, &j| (points[i] - p).norm().total_cmp(&(points[j] - p).norm()))
            .expect("a mesh has vertices")
    }

    fn options() -> MatchOptions {
        MatchOptions {
            basis: BasisOptions::sized(40, 20),
            ..MatchOptions::default()
        }
    }

    #[test]
    fn the_symmetry_of_an_ellipsoid_is_one_of_its_mirrors() {
        let mesh = ellipsoid();
        let options = options();
        let shape = PreparedShape::new(&mesh, &options, 'B').unwrap();
        let symmetry = intrinsic_symmetry(&shape, &options)
            .unwrap()
            .expect("found");
        assert!(orientation_agreement(&mesh, &mesh, &symmetry) < REVERSING_AGREEMENT);
        // Sent near its mirror image through one coordinate plane, for every vertex.
        let points = mesh.vertices();
        let best = (0..3)
            .map(|axis| {
                let mirror = |p: &Point3<f64>| {
                    let mut q = *p;
                    q[axis] = -q[axis];
                    q
                };
                let sum: f64 = (0..points.len())
                    .map(|v| (points[symmetry.target(v)] - mirror(&points[v])).norm())
                    .sum();
                sum / points.len() as f64
            })
            .fold(f64::INFINITY, f64::min);
        assert!(best < 0.05, "mean distance to the mirror image {best}");
    }

    #[test]
    fn the_symmetry_is_kept_with_the_shape_for_its_options() {
        let mesh = ellipsoid();
        let options = options();
        let shape = PreparedShape::new(&mesh, &options, 'B').unwrap();
        let first = intrinsic_symmetry(&shape, &options).unwrap();
        // Kept: the same options (other landmarks) find it without computing.
        let mut landmarks = options.clone();
        landmarks.descriptors.landmarks = vec![(0, 1)];
        let kept = shape
            .symmetry
            .get_or_compute(&landmarks, || panic!("computed again"))
            .unwrap();
        assert_eq!(kept, first);
        // Other search options compute it again, as a fresh shape would.
        let mut other = options.clone();
        other.search.sign_functions = 3;
        let fresh = PreparedShape::new(&mesh, &options, 'B').unwrap();
        assert_eq!(
            intrinsic_symmetry(&shape, &other).unwrap(),
            intrinsic_symmetry(&fresh, &other).unwrap()
        );
    }

    #[test]
    fn a_half_flipped_map_is_repaired_through_the_mirror() {
        let mesh = ellipsoid();
        let options = options();
        let shape = PreparedShape::new(&mesh, &options, 'A').unwrap();
        let points = mesh.vertices();
        let n = points.len();
        let mirror = points
            .iter()
            .map(|p| nearest(&mesh, Point3::new(-p.x, p.y, p.z)));
        let mirror = PointMap::from_indices(mirror, n).unwrap();
        // The identity, flipped through the mirror x → −x on the half x > 0.2.
        let flipped = (0..n).map(|v| {
            if points[v].x > 0.2 {
                mirror.target(v)
            } else {
                v
            }
        });
        let flipped = PointMap::from_indices(flipped, n).unwrap();
        let repair = repair_flips(&shape, &shape, &flipped, &mirror, 20).unwrap();
        let repaired = repair.map;
        let wrong = |map: &PointMap| map.iter().enumerate().filter(|&(v, w)| v != w).count();
        assert!(wrong(&flipped) > points.len() / 5);
        assert!(
            wrong(&repaired) * 10 < points.len(),
            "{} of {} still wrong",
            wrong(&repaired),
            points.len()
        );
        // About the area of the cap x > 0.2 was found flipped.
        assert!(
            (0.3..0.5).contains(&repair.flipped_area),
            "flipped area {}",
            repair.flipped_area
        );
        // A map without flips is left alone.
        let identity = PointMap::identity(n);
        let untouched = repair_flips(&shape, &shape, &identity, &mirror, 20).unwrap();
        assert_eq!(untouched.map, identity);
        assert_eq!(untouched.flipped_area, 0.0);
    }
}
