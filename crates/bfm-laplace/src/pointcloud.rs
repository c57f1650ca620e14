//! The point-cloud Laplacian of Sharp & Crane (2020; the `robust_laplacian` package): the
//! robust Laplacian of the union of local Delaunay triangulations.

use std::num::NonZeroUsize;

use bfm_mesh::{IntrinsicMesh, MeshError, Point3, Vector3, EDGE_LENGTH_RANGE};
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
        self.point_cloud_cover(points, n_neighbors)?
            .operator(self.areas)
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
        let neighbors = point_cloud_neighbors(points, n_neighbors)?;
        check_not_collinear(points)?;
        let soup = local_triangulations(points, &neighbors)?;
        let cover = robust_cover(&soup, FaceOrder::Angular(points), self.mollification)?;
        Ok(RobustCover {
            weight: cover.weight / 3.0,
            ..cover
        })
    }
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

/// The triangles incident to point `i` in the Delaunay triangulation of it and its
/// neighbours `around` projected to its tangent plane, counter-clockwise in that plane,
/// starting at `i`.
fn triangles_at(
    points: &[Point3<f64>],
    i: usize,
    around: &[u32],
) -> Result<Vec<[u32; 3]>, LaplaceError> {
    let center = points[i];
    let offsets: Vec<Vector3<f64>> = around
        .iter()
        .map(|&j| points[j as usize] - center)
        .collect();
    let (u, v) = tangent_basis(&normal(&offsets));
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

/// The union over all points of their [`triangles_at`], in point order, as a soup with 3D
/// side lengths.
fn local_triangulations(
    points: &[Point3<f64>],
    neighbors: &[Vec<u32>],
) -> Result<IntrinsicMesh, LaplaceError> {
    let per_point = neighbors
        .iter()
        .enumerate()
        .map(|(i, around)| triangles_at(points, i, around))
        .collect::<Result<Vec<_>, _>>()?;
    let faces: Vec<[u32; 3]> = per_point.into_iter().flatten().collect();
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
