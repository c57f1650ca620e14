//! Meshing a posed figure: sample the implicit field on a randomly rotated and shifted
//! grid, contour it by marching tetrahedra, keep the largest component, remesh it
//! isotropically onto the surface, and validate the result.

use bfm_mesh::{Point3, TriMesh};
use nalgebra::{Isometry3, Quaternion, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::field::Field;
use super::remesh::Remesher;
use super::skeleton::{Bone, Figure, Pose, N_BONES};
use super::tetra::{marching_tetrahedra, SamplingGrid};
use crate::check::{is_sphere, summary};
use crate::error::ShapeError;

/// Smallest accepted `target_vertices` of [`Figure::mesh`].
pub const MIN_TARGET_VERTICES: usize = 1000;
/// Largest accepted `target_vertices` of [`Figure::mesh`].
pub const MAX_TARGET_VERTICES: usize = 200_000;
/// Names of the extremities returned by [`PosedMesh::extremities`], in order.
pub const EXTREMITIES: [&str; 5] = ["head", "left hand", "right hand", "left foot", "right foot"];

/// Longest target edge relative to the thinnest capsule radius: coarser meshes cannot
/// represent the limb's cross-section.
const MAX_EDGE_OVER_RADIUS: f64 = 1.25;
/// Rounds of split/collapse/flip/relax of the remesher.
const REMESH_ITERATIONS: usize = 6;
/// Vertices per unit area of a remeshed surface with unit target edge length (measured;
/// an ideal equilateral mesh would have 1/(√3/2) ≈ 1.15).
const VERTEX_DENSITY: f64 = 1.09;

/// One pose of the figure meshed independently, with what the ground truth needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PosedMesh {
    mesh: TriMesh,
    pose: Pose,
    labels: Vec<Bone>,
    transforms: [Isometry3<f64>; N_BONES],
    extremities: [u32; 5],
    pub(super) field: Field,
}

impl PosedMesh {
    /// The surface mesh: closed, manifold, genus 0, outward oriented.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The pose it was meshed in.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The bone each vertex belongs to (largest blend weight).
    pub fn labels(&self) -> &[Bone] {
        &self.labels
    }

    /// World transform of each bone (bone-local to world), indexed by [`Bone::index`].
    pub fn bone_transforms(&self) -> &[Isometry3<f64>; N_BONES] {
        &self.transforms
    }

    /// Bone-local coordinates of vertex `v` in the frame of its bone ([`Self::labels`]).
    pub fn local_coordinates(&self, v: usize) -> Point3<f64> {
        self.transforms[self.labels[v].index()].inverse_transform_point(&self.mesh.vertices()[v])
    }

    /// Vertex nearest to each extremity, in the order of [`EXTREMITIES`].
    pub fn extremities(&self) -> [u32; 5] {
        self.extremities
    }

    /// Blend weight of every bone at world point `p`.
    pub(super) fn bone_weights(&self, p: &Point3<f64>) -> [f64; N_BONES] {
        self.field.bone_weights(p)
    }
}

impl Figure {
    /// Meshes the figure's surface in `pose` with about `target_vertices` vertices
    /// (within ±5%; between [`MIN_TARGET_VERTICES`] and [`MAX_TARGET_VERTICES`], and fine
    /// enough that edges are at most 1.25 times the thinnest limb's radius).
    ///
    /// The triangulation depends only on the pose and `seed`, which rotates and shifts the
    /// sampling grid: different poses or seeds give unrelated triangulations, the same
    /// arguments give an identical mesh.
    pub fn mesh(
        &self,
        pose: &Pose,
        target_vertices: usize,
        seed: u64,
    ) -> Result<PosedMesh, ShapeError> {
        if !(MIN_TARGET_VERTICES..=MAX_TARGET_VERTICES).contains(&target_vertices) {
            return Err(ShapeError::InvalidParameter {
                name: "target_vertices",
                value: target_vertices as f64,
                reason: format!("must lie in [{MIN_TARGET_VERTICES}, {MAX_TARGET_VERTICES}]"),
            });
        }
        self.check_pose(pose)?;
        let field = Field::new(self.posed_capsules(pose), self.blend);
        let min_radius = self
            .capsules
            .iter()
            .map(|c| c.radius)
            .fold(f64::INFINITY, f64::min);
        let estimate = edge_length(self.area_estimate(), target_vertices);
        if estimate > MAX_EDGE_OVER_RADIUS * min_radius {
            let needed =
                self.area_estimate() * VERTEX_DENSITY / (MAX_EDGE_OVER_RADIUS * min_radius).powi(2);
            return Err(ShapeError::InvalidParameter {
                name: "target_vertices",
                value: target_vertices as f64,
                reason: format!(
                    "too coarse for this figure's thinnest limb: needs at least {}",
                    needed.ceil()
                ),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let rotation = random_rotation(&mut rng);
        let shift = [0; 3].map(|_| rng.random_range(0.0..1.0));
        let contour = contour(
            &field,
            (1.2 * estimate).min(min_radius / 1.5),
            rotation,
            shift,
        )?;
        let target = edge_length(contour.total_area(), target_vertices);
        let (vertices, faces) = contour.into_parts();
        let mut remesher = Remesher::new(vertices, faces, &field, target);
        remesher.run(REMESH_ITERATIONS);
        let (vertices, faces) = remesher.into_parts();
        let mesh = TriMesh::new(vertices, faces)?;
        validate(&mesh, &field)?;

        let labels = mesh
            .vertices()
            .iter()
            .map(|p| {
                let w = field.bone_weights(p);
                let best = (0..N_BONES).fold(0, |b, i| if w[i] > w[b] { i } else { b });
                Bone::ALL[best]
            })
            .collect();
        let extremities = self.extremities(pose).map(|e| nearest_vertex(&mesh, &e));
        Ok(PosedMesh {
            mesh,
            pose: *pose,
            labels,
            transforms: self.transforms(pose),
            extremities,
            field,
        })
    }

    /// Rough surface area (sum of capsule areas, less a third for overlaps), used only to
    /// pick the sampling resolution.
    fn area_estimate(&self) -> f64 {
        let tau = std::f64::consts::TAU;
        let total: f64 = self
            .capsules
            .iter()
            .map(|c| tau * c.radius * (c.b - c.a).norm() + 2.0 * tau * c.radius * c.radius)
            .sum();
        total * 2.0 / 3.0
    }
}

/// Attempts of [`contour`], each with a finer grid.
const CONTOUR_ATTEMPTS: usize = 4;

/// The largest component of the marching-tetrahedra contour of `field`, starting at grid
/// `spacing` and refining it while the contour is not a genus-0 sphere (a grid too coarse
/// for a narrow gap between two limbs can bridge it).
fn contour(
    field: &Field,
    mut spacing: f64,
    rotation: UnitQuaternion<f64>,
    shift: [f64; 3],
) -> Result<TriMesh, ShapeError> {
    let mut last = String::new();
    for _ in 0..CONTOUR_ATTEMPTS {
        let grid = SamplingGrid::covering(field, spacing, rotation, shift);
        let (vertices, faces) = marching_tetrahedra(&grid, &grid.sample(field));
        let (vertices, faces) = largest_component(vertices, faces);
        let mesh = TriMesh::new(vertices, faces)?;
        let report = mesh.report();
        if is_sphere(&report) {
            return Ok(mesh);
        }
        last = summary(&report);
        spacing *= 0.7;
    }
    Err(ShapeError::InvalidSurface(format!(
        "contour is not a sphere even at grid spacing {spacing:.4}: {last}"
    )))
}

/// Target edge length giving about `vertices` vertices on `area`.
fn edge_length(area: f64, vertices: usize) -> f64 {
    (area * VERTEX_DENSITY / vertices as f64).sqrt()
}

/// A uniformly random rotation (normalized 4D Gaussian-free sample from the unit ball).
fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    loop {
        let q = [0; 4].map(|_| rng.random_range(-1.0..1.0));
        let n2: f64 = q.iter().map(|x| x * x).sum();
        if n2 > 1e-4 && n2 <= 1.0 {
            return UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        }
    }
}

/// The faces of the largest connected component and the vertices they use, renumbered.
fn largest_component(
    vertices: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let components = bfm_mesh::Components::new(vertices.len(), &faces);
    let (labels, count) = (components.labels(), components.count());
    let mut size = vec![0usize; count];
    for f in &faces {
        size[labels[f[0] as usize] as usize] += 1;
    }
    let keep = (0..count).max_by_key(|&c| size[c]).unwrap_or(0) as u32;
    let mut index = vec![u32::MAX; vertices.len()];
    let mut kept = Vec::new();
    let mut kept_faces = Vec::new();
    for f in faces.iter().filter(|f| labels[f[0] as usize] == keep) {
        kept_faces.push(f.map(|v| {
            if index[v as usize] == u32::MAX {
                index[v as usize] = kept.len() as u32;
                kept.push(vertices[v as usize]);
            }
            index[v as usize]
        }));
    }
    (kept, kept_faces)
}

/// Index of the vertex of `mesh` nearest to `p`.
fn nearest_vertex(mesh: &TriMesh, p: &Point3<f64>) -> u32 {
    let d = |i: usize| (mesh.vertices()[i] - p).norm_squared();
    (0..mesh.n_vertices()).fold(0, |b, i| if d(i) < d(b) { i } else { b }) as u32
}

/// Checks the final surface: closed oriented manifold, connected, genus 0, no degenerate
/// face, every face normal agreeing with the field's outward gradient.
fn validate(mesh: &TriMesh, field: &Field) -> Result<(), ShapeError> {
    let report = mesh.report();
    if !is_sphere(&report) {
        return Err(ShapeError::InvalidSurface(format!(
            "not a closed genus-0 surface: {}",
            summary(&report)
        )));
    }
    let mean_area = mesh.total_area() / mesh.n_faces() as f64;
    let areas = mesh.face_areas();
    if let Some(f) = (0..mesh.n_faces()).find(|&f| areas[f] < 1e-6 * mean_area) {
        return Err(ShapeError::InvalidSurface(format!(
            "face {f} is degenerate (area {:e})",
            areas[f]
        )));
    }
    let normals = mesh.face_normals();
    for (f, n) in normals.iter().enumerate() {
        let [a, b, c] = mesh.face_points(f);
        let centroid = Point3::from((a.coords + b.coords + c.coords) / 3.0);
        let (_, g) = field.value_gradient(&centroid);
        if n.dot(&g) <= 0.0 {
            return Err(ShapeError::InvalidSurface(format!(
                "face {f} points inward"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::FigureParams;

    fn signed_volume(m: &TriMesh) -> f64 {
        (0..m.n_faces())
            .map(|f| {
                let [a, b, c] = m.face_points(f);
                a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
            })
            .sum()
    }

    /// Smallest and largest corner angle, in degrees.
    fn angle_range(m: &TriMesh) -> (f64, f64) {
        let i = m.intrinsic();
        (0..m.n_faces())
            .flat_map(|f| (0..3).map(move |c| (f, c)))
            .map(|(f, c)| i.corner_angle(f, c).to_degrees())
            .fold((180.0, 0.0), |(lo, hi), a| (a.min(lo), a.max(hi)))
    }

    #[test]
    fn meshes_are_closed_genus_zero_at_several_resolutions_and_poses() {
        let figure = Figure::new(FigureParams::default()).unwrap();
        let thin = Figure::new(FigureParams {
            limb_thickness: 0.7,
            ..FigureParams::default()
        })
        .unwrap();
        let cases = [
            (&figure, Pose::rest(), 2000),
            (&figure, Pose::bent(&figure, 1), 2000),
            (&figure, Pose::bent(&figure, 2), 8000),
            (&thin, Pose::bent(&thin, 3), 3000),
        ];
        let mut volumes = Vec::new();
        for (fig, pose, target) in cases {
            let posed = fig.mesh(&pose, target, 11).unwrap();
            let m = posed.mesh();
            // validate() already ran; check its claims independently
            assert!(is_sphere(&m.report()));
            assert!((m.n_vertices() as f64 / target as f64 - 1.0).abs() < 0.05);
            let mean = m.total_area() / m.n_faces() as f64;
            assert!(m.face_areas().iter().all(|&a| a > 1e-3 * mean));
            volumes.push(signed_volume(m));
            // well-shaped triangles, no slivers
            let (lo, hi) = angle_range(m);
            assert!(lo > 20.0 && hi < 125.0, "angles in [{lo}, {hi}]");
            // every vertex lies on the implicit surface
            assert!(m
                .vertices()
                .iter()
                .all(|p| posed.field.value(p).abs() < 1e-6));
            assert_eq!(posed.labels().len(), m.n_vertices());
        }
        // outward orientation: positive volume, and bending limbs barely changes it
        assert!(volumes.iter().all(|&v| v > 0.0));
        assert!((volumes[0] - volumes[1]).abs() / volumes[0] < 0.05);
        assert!((volumes[0] - volumes[2]).abs() / volumes[0] < 0.05);
    }

    #[test]
    fn meshing_is_deterministic_in_the_seed() {
        let figure = Figure::new(FigureParams::default()).unwrap();
        let pose = Pose::bent(&figure, 5);
        assert_eq!(Pose::bent(&figure, 5), pose);
        let a = figure.mesh(&pose, 2000, 7).unwrap();
        assert_eq!(a, figure.mesh(&pose, 2000, 7).unwrap());
        let b = figure.mesh(&pose, 2000, 8).unwrap();
        assert_ne!(a.mesh(), b.mesh());
    }

    #[test]
    fn bone_local_coordinates_are_pose_invariant_on_rigid_parts() {
        let figure = Figure::new(FigureParams::default()).unwrap();
        let posed = figure.mesh(&Pose::bent(&figure, 4), 2000, 3).unwrap();
        // a forearm vertex far from the elbow lies on the rest forearm's surface: its local
        // coordinates are at the capsule radius from the local −y axis
        let v = (0..posed.mesh().n_vertices())
            .find(|&v| {
                posed.labels()[v] == Bone::LeftForearm
                    && (-0.2..-0.1).contains(&posed.local_coordinates(v).y)
            })
            .unwrap();
        let local = posed.local_coordinates(v);
        assert!(((local.x * local.x + local.z * local.z).sqrt() - 0.045).abs() < 1e-3);
    }

    #[test]
    fn rejects_bad_input() {
        let figure = Figure::new(FigureParams::default()).unwrap();
        assert!(matches!(
            figure.mesh(&Pose::rest(), 10, 0),
            Err(ShapeError::InvalidParameter { .. })
        ));
        let mut crossed = Pose::rest();
        crossed.limbs[0].abduct = -0.5; // left arm through the torso
        assert!(matches!(
            figure.mesh(&crossed, 2000, 0),
            Err(ShapeError::SelfContact { .. })
        ));
        for params in [
            FigureParams {
                limb_thickness: 0.0,
                ..FigureParams::default()
            },
            FigureParams {
                limb_thickness: 3.0,
                ..FigureParams::default()
            },
            FigureParams {
                blend: f64::NAN,
                ..FigureParams::default()
            },
            FigureParams {
                blend: 0.04,
                ..FigureParams::default()
            },
        ] {
            assert!(Figure::new(params).is_err());
        }
    }
}
