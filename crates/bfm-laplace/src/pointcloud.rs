//! The point-cloud Laplacian of Sharp & Crane (2020; the `robust_laplacian` package): the
//! robust Laplacian of the union of local Delaunay triangulations.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::num::NonZeroUsize;

use bfm_mesh::{IntrinsicMesh, MeshError, Point3, TriMesh, Vector3, EDGE_LENGTH_RANGE};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Matrix3, SymmetricEigen};
use spade::{DelaunayTriangulation, Point2, Triangulation};

use crate::operator::{LaplaceError, LaplaceOperator};
use crate::robust::{robust_cover, RobustCover};
use crate::schemes::Robust;
use crate::tufted::FaceOrder;

/// The default number of neighbours of [`point_cloud_laplacian`], that of the
/// `robust_laplacian` package.
pub const DEFAULT_NEIGHBORS: usize = 30;

/// A cloud is refused as collinear when every point lies within this distance, relative to
/// the cloud's extent, of the line through the first point and the point farthest from it.
pub const COLLINEAR_TOLERANCE: f64 = 1e-10;

/// The Laplacian of a point cloud with the default [`Robust`] settings (barycentric mass,
/// mollification `1e-5`): see [`Robust::assemble_point_cloud`]. `n_neighbors` is usually
/// [`DEFAULT_NEIGHBORS`].
///
/// ```
/// use bfm_laplace::{point_cloud_laplacian, Mass};
/// use bfm_mesh::Point3;
///
/// // The points of a 6 × 6 grid on the unit square.
/// let points: Vec<Point3<f64>> = (0..36)
///     .map(|k| Point3::new((k % 6) as f64 / 5.0, (k / 6) as f64 / 5.0, 0.0))
///     .collect();
/// let op = point_cloud_laplacian(&points, 8)?;
/// assert_eq!(op.n(), 36);
/// // Zero row sums; x is harmonic: W x vanishes at the interior points.
/// for (i, row) in op.stiffness.row_iter().enumerate() {
///     let wx: f64 = row.col_indices().iter().zip(row.values()).map(|(&j, v)| v * points[j].x).sum();
///     let (u, v) = (i % 6, i / 6);
///     if (1..5).contains(&u) && (1..5).contains(&v) {
///         assert!(wx.abs() < 1e-9);
///     }
///     assert!(row.values().iter().sum::<f64>().abs() < 1e-12);
/// }
/// let Mass::Diagonal(mass) = &op.mass else { unreachable!() };
/// assert!(mass.iter().all(|&m| m > 0.0));
/// # Ok::<(), bfm_laplace::LaplaceError>(())
/// ```
pub fn point_cloud_laplacian(
    points: &[Point3<f64>],
    n_neighbors: usize,
) -> Result<LaplaceOperator, LaplaceError> {
    Robust::default().assemble_point_cloud(points, n_neighbors)
}

impl Robust {
    /// The Laplacian of a point cloud (Sharp & Crane 2020; the `robust_laplacian`
    /// package), one row per point:
    ///
    /// 1. the `n_neighbors` nearest neighbours of every point (k-d tree);
    /// 2. a tangent plane per point: the normal is the direction of least spread of the
    ///    offsets to its neighbours (the eigenvector of the smallest eigenvalue of
    ///    `Σ dⱼ dⱼᵀ`, `dⱼ` the offsets from the point, as the package's SVD does);
    /// 3. the point and its neighbours projected to that plane and Delaunay-triangulated
    ///    (neighbours projecting onto the same spot as an earlier one are dropped), keeping
    ///    the triangles incident to the point;
    /// 4. the union of those triangles over all points, with their 3D side lengths, is a
    ///    triangle soup (a triangle found from several of its corners appears once per
    ///    corner);
    /// 5. its robust Laplacian ([`crate::robust_laplacian`], faces ordered by angle around
    ///    each edge), stiffness and mass divided by 3, as each triangle is seen from up to
    ///    three of its corners.
    ///
    /// Everything is deterministic; the result is invariant under rigid motions and
    /// permutations of the points (up to rounding, and for clouds without ties between
    /// neighbour distances), W is invariant under a uniform scaling by `s` and M scales by
    /// `s²`.
    ///
    /// Errors: [`LaplaceError::TooFewPoints`] below 3 points,
    /// [`LaplaceError::NonFinitePoint`], [`LaplaceError::InvalidNeighborCount`] unless
    /// `2 ≤ n_neighbors < points.len()`, [`LaplaceError::DuplicatePoints`] for two equal
    /// points (they are not merged: merge them first), [`LaplaceError::CollinearPoints`]
    /// ([`COLLINEAR_TOLERANCE`]), [`LaplaceError::Mesh`] when the cloud's extent lies
    /// outside [`EDGE_LENGTH_RANGE`], and those of [`crate::robust_laplacian`] (e.g.
    /// [`LaplaceError::ZeroVertexArea`] for a point in no triangle at all).
    pub fn assemble_point_cloud(
        &self,
        points: &[Point3<f64>],
        n_neighbors: usize,
    ) -> Result<LaplaceOperator, LaplaceError> {
        self.assemble_cloud(points, CloudNeighbors::Fixed(n_neighbors))
    }

    /// [`Robust::assemble_point_cloud`] with the neighbourhoods of `neighborhood` (with
    /// [`CloudNeighbors::Fixed`], the same).
    pub fn assemble_cloud(
        &self,
        points: &[Point3<f64>],
        neighborhood: CloudNeighbors,
    ) -> Result<LaplaceOperator, LaplaceError> {
        self.cloud_cover(points, neighborhood)?.operator(self.areas)
    }

    /// The intrinsic triangulation [`Robust::assemble_point_cloud`] is the operator of:
    /// steps 1–4 there, then the mollified tufted cover of the soup flipped to intrinsic
    /// Delaunay ([`crate::robust_cover`]), with weight `½ · ⅓`. So
    /// `cover.operator(self.areas)` is exactly `self.assemble_point_cloud(points,
    /// n_neighbors)`, and per-face computations on the cloud's surface (gradients,
    /// divergences) run on `cover.mesh`, whose vertices are the points.
    ///
    /// ```
    /// use bfm_laplace::{point_cloud_laplacian, Robust, DEFAULT_NEIGHBORS};
    ///
    /// let points = bfm_shapes::fibonacci_sphere(500);
    /// let cover = Robust::default().point_cloud_cover(&points, DEFAULT_NEIGHBORS)?;
    /// assert_eq!(cover.mesh.n_vertices(), 500);
    /// assert!((cover.weight - 1.0 / 6.0).abs() < 1e-15);
    /// let op = cover.operator(Robust::default().areas)?;
    /// assert_eq!(op, point_cloud_laplacian(&points, DEFAULT_NEIGHBORS)?);
    /// # Ok::<(), bfm_laplace::LaplaceError>(())
    /// ```
    ///
    /// Errors: those of [`Robust::assemble_point_cloud`] but the lumped mass's.
    pub fn point_cloud_cover(
        &self,
        points: &[Point3<f64>],
        n_neighbors: usize,
    ) -> Result<RobustCover, LaplaceError> {
        self.cloud_cover(points, CloudNeighbors::Fixed(n_neighbors))
    }

    /// [`Robust::point_cloud_cover`] with the neighbourhoods of `neighborhood`: the
    /// intrinsic triangulation [`Robust::assemble_cloud`] is the operator of.
    pub fn cloud_cover(
        &self,
        points: &[Point3<f64>],
        neighborhood: CloudNeighbors,
    ) -> Result<RobustCover, LaplaceError> {
        let neighbors = cloud_neighbors(points, neighborhood)?;
        let soup = local_triangulations(points, local_rings(points, &neighbors, neighborhood)?)?;
        let cover = robust_cover(&soup, FaceOrder::Angular(points), self.mollification)?;
        Ok(RobustCover {
            weight: cover.weight / 3.0,
            ..cover
        })
    }
}

/// How many nearest neighbours each point's local triangulation is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CloudNeighbors {
    /// The same number for every point, as the `robust_laplacian` package does (30 by
    /// default there, [`DEFAULT_NEIGHBORS`]).
    Fixed(usize),
    /// Per point, the fewest from `min` on (in steps of [`ADAPTIVE_STEP`], at most `max`)
    /// whose local Delaunay ring is closed and settled: no farther neighbour could change
    /// it. Evenly sampled surfaces settle at few neighbours, which keeps a neighbourhood
    /// from reaching across thin parts (limbs, tails) of coarse clouds; unevenly sampled
    /// parts take more.
    Adaptive {
        /// The neighbours tried first.
        min: usize,
        /// The most neighbours taken.
        max: usize,
    },
}

impl CloudNeighbors {
    /// The adaptive neighbourhoods from 8 to [`DEFAULT_NEIGHBORS`] neighbours.
    pub const DEFAULT_ADAPTIVE: CloudNeighbors = CloudNeighbors::Adaptive {
        min: 8,
        max: DEFAULT_NEIGHBORS,
    };

    /// Whether the neighbourhoods make sense: an adaptive range needs `2 ≤ min ≤ max`
    /// (a fixed count is checked against the cloud when it is used).
    pub fn is_valid_range(&self) -> bool {
        match *self {
            CloudNeighbors::Fixed(_) => true,
            CloudNeighbors::Adaptive { min, max } => (2..=max).contains(&min),
        }
    }

    /// The most neighbours a point takes.
    pub fn max(&self) -> usize {
        match *self {
            CloudNeighbors::Fixed(k) => k,
            CloudNeighbors::Adaptive { max, .. } => max,
        }
    }
}

/// `8..30` (adaptive) or `30` (fixed).
impl std::fmt::Display for CloudNeighbors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CloudNeighbors::Fixed(k) => write!(f, "{k}"),
            CloudNeighbors::Adaptive { min, max } => write!(f, "{min}..{max}"),
        }
    }
}

/// Parses `K` (fixed) or `MIN..MAX` (adaptive, `2 ≤ MIN ≤ MAX`).
impl std::str::FromStr for CloudNeighbors {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let count = |t: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{s}` is not K or MIN..MAX (whole numbers)"))
        };
        let parsed = match s.split_once("..") {
            Some((min, max)) => CloudNeighbors::Adaptive {
                min: count(min)?,
                max: count(max)?,
            },
            None => CloudNeighbors::Fixed(count(s)?),
        };
        if parsed.is_valid_range() {
            Ok(parsed)
        } else {
            Err(format!(
                "`{s}`: the neighbours must run from at least 2 up (MIN ≤ MAX)"
            ))
        }
    }
}

/// How many neighbours [`CloudNeighbors::Adaptive`] adds at a time.
pub const ADAPTIVE_STEP: usize = 4;

/// The checks of a cloud and `neighborhood` ([`check_cloud`], [`check_not_collinear`]),
/// then every point's `neighborhood.max()` nearest neighbours, nearest first.
fn cloud_neighbors(
    points: &[Point3<f64>],
    neighborhood: CloudNeighbors,
) -> Result<Vec<Vec<u32>>, LaplaceError> {
    if let CloudNeighbors::Adaptive { min, .. } = neighborhood {
        if !neighborhood.is_valid_range() {
            return Err(LaplaceError::InvalidNeighborCount {
                n_neighbors: min,
                n_points: points.len(),
            });
        }
    }
    let neighbors = point_cloud_neighbors(points, neighborhood.max())?;
    check_not_collinear(points)?;
    Ok(neighbors)
}

/// The `n_neighbors` nearest other points of every point, nearest first (k-d tree): the
/// neighbourhoods of [`Robust::assemble_point_cloud`], after the same checks of the input
/// ([`LaplaceError::TooFewPoints`], [`LaplaceError::NonFinitePoint`],
/// [`LaplaceError::InvalidNeighborCount`], [`LaplaceError::DuplicatePoints`],
/// [`LaplaceError::Mesh`] for an extent outside [`EDGE_LENGTH_RANGE`]; collinear clouds
/// are accepted). Points at equal distances are ordered by the k-d tree.
///
/// ```
/// use bfm_laplace::point_cloud_neighbors;
/// use bfm_mesh::Point3;
///
/// let points: Vec<_> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
/// let neighbors = point_cloud_neighbors(&points, 2)?;
/// assert_eq!(neighbors[0], [1, 2]);
/// assert_eq!(neighbors[4], [3, 2]);
/// # Ok::<(), bfm_laplace::LaplaceError>(())
/// ```
pub fn point_cloud_neighbors(
    points: &[Point3<f64>],
    n_neighbors: usize,
) -> Result<Vec<Vec<u32>>, LaplaceError> {
    check_cloud(points, n_neighbors)?;
    nearest_neighbors(points, n_neighbors)
}

/// The checks on the input that need no neighbours.
fn check_cloud(points: &[Point3<f64>], n_neighbors: usize) -> Result<(), LaplaceError> {
    let n = points.len();
    if n < 3 {
        return Err(LaplaceError::TooFewPoints { count: n });
    }
    if let Some((index, p)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|x| x.is_finite()))
    {
        return Err(LaplaceError::NonFinitePoint {
            index,
            point: [p.x, p.y, p.z],
        });
    }
    if n_neighbors < 2 || n_neighbors >= n {
        return Err(LaplaceError::InvalidNeighborCount {
            n_neighbors,
            n_points: n,
        });
    }
    let (lo, hi) = points.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
    );
    let extent = (hi - lo).norm();
    if extent > *EDGE_LENGTH_RANGE.end() || !extent.is_finite() {
        return Err(MeshError::Scale {
            longest_edge: extent,
        }
        .into());
    }
    Ok(())
}

/// The `k` nearest other points of every point, nearest first;
/// [`LaplaceError::DuplicatePoints`] if a point has another one at distance zero.
fn nearest_neighbors(points: &[Point3<f64>], k: usize) -> Result<Vec<Vec<u32>>, LaplaceError> {
    let coords: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords)
        .map_err(|e| LaplaceError::Unsupported(format!("k-d tree construction failed: {e}")))?;
    let with_self = NonZeroUsize::new(k + 1).expect("k + 1 > 0");
    coords
        .iter()
        .enumerate()
        .map(|(i, q)| {
            let found = tree
                .query(q)
                .nearest_n::<SquaredEuclidean<f64>>(with_self)
                .execute();
            let others: Vec<_> = found.iter().filter(|r| r.item as usize != i).collect();
            if let Some(twin) = others.iter().find(|r| r.distance == 0.0) {
                let j = twin.item as usize;
                return Err(LaplaceError::DuplicatePoints {
                    first: i.min(j),
                    second: i.max(j),
                });
            }
            Ok(others.iter().take(k).map(|r| r.item).collect())
        })
        .collect()
}

/// [`LaplaceError::CollinearPoints`] if every point lies on the line through the first
/// point and the point farthest from it, within [`COLLINEAR_TOLERANCE`] times that
/// distance (the points are distinct).
fn check_not_collinear(points: &[Point3<f64>]) -> Result<(), LaplaceError> {
    let origin = points[0];
    let far = points
        .iter()
        .map(|p| p - origin)
        .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
        .expect("at least 3 points");
    let length = far.norm();
    let direction = far / length;
    let off_line = points
        .iter()
        .map(|p| (p - origin).cross(&direction).norm())
        .fold(0.0, f64::max);
    if off_line <= COLLINEAR_TOLERANCE * length {
        return Err(LaplaceError::CollinearPoints {
            count: points.len(),
            tolerance: COLLINEAR_TOLERANCE,
        });
    }
    Ok(())
}

/// A unit normal of the plane of least spread of `offsets` (from the point itself): the
/// eigenvector of the smallest eigenvalue of `Σ d dᵀ`.
fn normal(offsets: &[Vector3<f64>]) -> Vector3<f64> {
    let moment: Matrix3<f64> = offsets.iter().map(|d| d * d.transpose()).sum();
    let eigen = SymmetricEigen::new(moment);
    let smallest = eigen.eigenvalues.imin();
    eigen.eigenvectors.column(smallest).normalize()
}

/// Two unit vectors completing the unit `normal` to a right-handed orthonormal frame.
fn tangent_basis(normal: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let least = normal.iamin();
    let u = normal.cross(&Vector3::ith(least, 1.0)).normalize();
    (u, normal.cross(&u))
}

/// The offsets from point `i` to its neighbours `around`.
fn offsets_at(points: &[Point3<f64>], i: usize, around: &[u32]) -> Vec<Vector3<f64>> {
    around
        .iter()
        .map(|&j| points[j as usize] - points[i])
        .collect()
}

/// The triangles incident to point `i` in the Delaunay triangulation of it and its
/// neighbours `around` projected to its tangent plane (perpendicular to the unit
/// `normal`), counter-clockwise seen from the side `normal` points to, starting at `i`.
fn triangles_at(
    points: &[Point3<f64>],
    i: usize,
    around: &[u32],
    normal: &Vector3<f64>,
) -> Result<Vec<[u32; 3]>, LaplaceError> {
    let offsets = offsets_at(points, i, around);
    let (u, v) = tangent_basis(normal);
    let scale = offsets.iter().map(|d| d.norm()).fold(0.0, f64::max);
    // Coordinates in [−1, 1]; spade refuses non-zero magnitudes below its minimum.
    let flush = |x: f64| {
        if x.abs() < spade::MIN_ALLOWED_VALUE {
            0.0
        } else {
            x
        }
    };
    let mut plane = DelaunayTriangulation::<Point2<f64>>::new();
    // `local[k]`: the point of the triangulation's vertex k (the centre first).
    let mut local = vec![i as u32];
    plane.insert(Point2::new(0.0, 0.0)).map_err(insertion)?;
    for (&j, d) in around.iter().zip(&offsets) {
        let p = Point2::new(flush(u.dot(d) / scale), flush(v.dot(d) / scale));
        if plane.insert(p).map_err(insertion)?.index() == local.len() {
            local.push(j);
        }
    }
    Ok(plane
        .inner_faces()
        .filter_map(|face| {
            let [a, b, c] = face.vertices().map(|x| x.fix().index());
            let rotated = match (a, b, c) {
                (0, _, _) => [a, b, c],
                (_, 0, _) => [b, c, a],
                (_, _, 0) => [c, a, b],
                _ => return None,
            };
            Some(rotated.map(|k| local[k]))
        })
        .collect())
}

/// One point's part of a cloud's local triangulations.
struct LocalRing {
    /// The unit normal of the point's tangent plane (of arbitrary sign).
    normal: Vector3<f64>,
    /// Its triangles, counter-clockwise around `normal`, each starting at the point.
    triangles: Vec<[u32; 3]>,
}

/// Every point's [`LocalRing`] from its nearest `neighbors` (nearest first), taking as
/// many of them as `neighborhood` says.
fn local_rings(
    points: &[Point3<f64>],
    neighbors: &[Vec<u32>],
    neighborhood: CloudNeighbors,
) -> Result<Vec<LocalRing>, LaplaceError> {
    neighbors
        .iter()
        .enumerate()
        .map(|(i, around)| local_ring(points, i, around, neighborhood))
        .collect()
}

/// The [`LocalRing`] of point `i` from the first `k` of its neighbours `around`: all of
/// them for [`CloudNeighbors::Fixed`]; for [`CloudNeighbors::Adaptive`], from `min` on,
/// [`ADAPTIVE_STEP`] more at a time, the first `k` whose ring [`is_settled`].
fn local_ring(
    points: &[Point3<f64>],
    i: usize,
    around: &[u32],
    neighborhood: CloudNeighbors,
) -> Result<LocalRing, LaplaceError> {
    let mut k = match neighborhood {
        CloudNeighbors::Fixed(_) => around.len(),
        CloudNeighbors::Adaptive { min, .. } => min.min(around.len()),
    };
    loop {
        let used = &around[..k];
        let normal = normal(&offsets_at(points, i, used));
        let triangles = triangles_at(points, i, used, &normal)?;
        let ring = LocalRing { normal, triangles };
        if k == around.len() {
            return Ok(ring);
        }
        let next = (points[around[k] as usize] - points[i]).norm();
        if is_settled(points, i, &ring, next) {
            return Ok(ring);
        }
        k = (k + ADAPTIVE_STEP).min(around.len());
    }
}

/// Whether the ring of point `i` is closed (every ring vertex is in two of its triangles,
/// so the point is inside its neighbourhood) and settled: no point at distance `next` or
/// more can change it, as every triangle's circumcircle in the tangent plane lies within
/// that distance of the point (a point outside a triangle's circumcircle does not break
/// it in the Delaunay triangulation). Points are measured in 3D and projected to the
/// plane, where they can only come closer, so this is the test on the neighbours
/// themselves.
fn is_settled(points: &[Point3<f64>], i: usize, ring: &LocalRing, next: f64) -> bool {
    let mut starts: Vec<u32> = ring.triangles.iter().map(|t| t[1]).collect();
    let mut ends: Vec<u32> = ring.triangles.iter().map(|t| t[2]).collect();
    starts.sort_unstable();
    ends.sort_unstable();
    if starts.is_empty() || starts != ends {
        return false;
    }
    let (u, v) = tangent_basis(&ring.normal);
    let plane = |j: u32| {
        let d = points[j as usize] - points[i];
        (u.dot(&d), v.dot(&d))
    };
    ring.triangles.iter().all(|&[_, b, c]| {
        let ((ax, ay), (bx, by)) = (plane(b), plane(c));
        let det = 2.0 * (ax * by - ay * bx);
        let (a2, b2) = (ax * ax + ay * ay, bx * bx + by * by);
        let centre = ((by * a2 - ay * b2) / det, (ax * b2 - bx * a2) / det);
        // The circumcircle passes through the point itself: its farthest point is twice
        // the centre's distance away.
        2.0 * centre.0.hypot(centre.1) < next
    })
}

/// The union over all points of their ring's triangles, in point order.
fn local_triangles(rings: Vec<LocalRing>) -> Vec<[u32; 3]> {
    rings.into_iter().flat_map(|r| r.triangles).collect()
}

/// The triangles of `rings` as a soup with 3D side lengths.
fn local_triangulations(
    points: &[Point3<f64>],
    rings: Vec<LocalRing>,
) -> Result<IntrinsicMesh, LaplaceError> {
    let faces = local_triangles(rings);
    let lengths = faces
        .iter()
        .map(|f: &[u32; 3]| {
            std::array::from_fn(|c| {
                (points[f[(c + 1) % 3] as usize] - points[f[(c + 2) % 3] as usize]).norm()
            })
        })
        .collect();
    Ok(IntrinsicMesh::new(points.len(), faces, lengths)
        .expect("local triangulations index the points and have finite lengths"))
}

/// A spade insertion failure (not expected: coordinates are finite, in [−1, 1] and
/// flushed to zero below spade's minimum magnitude).
fn insertion(e: spade::InsertionError) -> LaplaceError {
    LaplaceError::Unsupported(format!("local Delaunay triangulation failed: {e:?}"))
}

/// The triangle mesh of a point cloud's local triangulations, consistently oriented: the
/// surface the cloud's extrinsic stages (normals, orientation, geodesic distances,
/// farthest-point samples) work on, beside its [`point_cloud_laplacian`].
///
/// 1. the nearest neighbours (as many as `neighborhood` says), the normal and the local
///    Delaunay triangles of every point, as in [`Robust::assemble_cloud`];
/// 2. the normals oriented consistently over the edges of those triangles
///    ([`orient_normals`]), and each point's triangles made counter-clockwise around its
///    oriented normal;
/// 3. their union, each triangle once (in the orientation it was first found in, in point
///    order), is the mesh's faces on the cloud's points, in their order.
///
/// The result is usually not manifold (the local triangulations of neighbouring points
/// need not agree), which the stages that take it allow. It is invariant under rigid
/// motions and uniform scaling (faces up to the same rounding as the Laplacian's), and
/// for a closed surface its faces are oriented outwards. Errors as for
/// [`Robust::assemble_point_cloud`].
///
/// ```
/// use bfm_laplace::{point_cloud_mesh, CloudNeighbors};
/// use bfm_mesh::Point3;
///
/// // Points on the unit sphere (a Fibonacci spiral).
/// let n = 400;
/// let points: Vec<Point3<f64>> = (0..n)
///     .map(|i| {
///         let z = 1.0 - (2 * i + 1) as f64 / n as f64;
///         let phi = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
///         let r = (1.0 - z * z).sqrt();
///         Point3::new(r * phi.cos(), r * phi.sin(), z)
///     })
///     .collect();
/// let mesh = point_cloud_mesh(&points, CloudNeighbors::DEFAULT_ADAPTIVE)?;
/// assert_eq!(mesh.n_vertices(), n);
/// // Every face is oriented outwards, and the faces cover about the sphere's area 4π.
/// for f in 0..mesh.n_faces() {
///     let [p, q, r] = mesh.face_points(f);
///     assert!((q - p).cross(&(r - p)).dot(&p.coords) > 0.0);
/// }
/// assert!((mesh.total_area() / (4.0 * std::f64::consts::PI) - 1.0).abs() < 0.1);
/// # Ok::<(), bfm_laplace::LaplaceError>(())
/// ```
pub fn point_cloud_mesh(
    points: &[Point3<f64>],
    neighborhood: CloudNeighbors,
) -> Result<TriMesh, LaplaceError> {
    let neighbors = cloud_neighbors(points, neighborhood)?;
    let mut rings = local_rings(points, &neighbors, neighborhood)?;
    let edges: Vec<Vec<u32>> = rings
        .iter()
        .map(|ring| {
            ring.triangles
                .iter()
                .flat_map(|&[_, b, c]| [b, c])
                .collect()
        })
        .collect();
    let mut oriented: Vec<Vector3<f64>> = rings.iter().map(|ring| ring.normal).collect();
    orient_normals(points, &edges, &mut oriented);
    for (ring, after) in rings.iter_mut().zip(&oriented) {
        if ring.normal.dot(after) < 0.0 {
            ring.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
    }
    let mut seen = HashSet::new();
    let faces = local_triangles(rings)
        .into_iter()
        .filter(|f| {
            let mut key = *f;
            key.sort_unstable();
            seen.insert(key)
        })
        .collect();
    Ok(TriMesh::new(points.to_vec(), faces)?)
}

/// Flips unit `normals` (one per point, of arbitrary sign) to a consistent orientation,
/// as Hoppe, DeRose, Duchamp, McDonald & Stuetzle (1992, "Surface reconstruction from
/// unorganized points") do: over the graph `adjacent` (made symmetric; e.g. the points'
/// nearest neighbours or their local triangulations' edges), a minimum spanning tree
/// with the weight `1 − |nᵢ · nⱼ|` (nearly parallel normals first) is grown per connected
/// component, and each normal reached is flipped to agree with its tree parent's. Then
/// each component is flipped as a whole if its normals point inwards on the whole: if
/// the flux `Σᵢ nᵢ · (pᵢ − c)` of the positions about the component's centroid `c` (by
/// the divergence theorem, about three times the enclosed volume per point's area for a
/// closed surface sampled evenly) is negative.
pub fn orient_normals(points: &[Point3<f64>], adjacent: &[Vec<u32>], normals: &mut [Vector3<f64>]) {
    let n = points.len();
    let mut graph: Vec<Vec<u32>> = adjacent.to_vec();
    for (i, around) in adjacent.iter().enumerate() {
        for &j in around {
            graph[j as usize].push(i as u32);
        }
    }
    for around in &mut graph {
        around.sort_unstable();
        around.dedup();
    }
    let mut reached = vec![false; n];
    for seed in 0..n {
        if reached[seed] {
            continue;
        }
        let mut component = Vec::new();
        let mut heap = BinaryHeap::from([Edge {
            weight: 0.0,
            to: seed,
            from: seed,
        }]);
        while let Some(Edge { to, from, .. }) = heap.pop() {
            if reached[to] {
                continue;
            }
            reached[to] = true;
            component.push(to);
            if normals[to].dot(&normals[from]) < 0.0 {
                normals[to] = -normals[to];
            }
            for &j in &graph[to] {
                let j = j as usize;
                if !reached[j] {
                    let weight = 1.0 - normals[to].dot(&normals[j]).abs();
                    heap.push(Edge {
                        weight,
                        to: j,
                        from: to,
                    });
                }
            }
        }
        let centroid = component
            .iter()
            .map(|&i| points[i].coords)
            .sum::<Vector3<f64>>()
            / component.len() as f64;
        let flux: f64 = component
            .iter()
            .map(|&i| normals[i].dot(&(points[i].coords - centroid)))
            .sum();
        if flux < 0.0 {
            for &i in &component {
                normals[i] = -normals[i];
            }
        }
    }
}

/// A candidate tree edge of [`orient_normals`], the lightest first out of a
/// [`BinaryHeap`] (ties by the lower point indices, so the tree is deterministic).
struct Edge {
    weight: f64,
    to: usize,
    from: usize,
}

impl Ord for Edge {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .weight
            .total_cmp(&self.weight)
            .then(other.to.cmp(&self.to))
            .then(other.from.cmp(&self.from))
    }
}

impl PartialOrd for Edge {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Edge {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Edge {}
