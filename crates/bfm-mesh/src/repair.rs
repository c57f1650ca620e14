//! Repair of scanned meshes for the intrinsic algorithms: [`repair`] keeps the largest
//! clean connected piece of a mesh and says what it dropped ([`RepairReport`]).

use std::collections::HashSet;
use std::fmt;

use crate::components::Components;
use crate::error::MeshError;
use crate::intrinsic::is_degenerate_triangle;
use crate::trimesh::TriMesh;

/// A repaired mesh, the vertex it keeps of the input for each of its vertices, and what was
/// dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Repaired {
    /// The repaired mesh: `kept.len()` vertices, the kept faces in their input order.
    pub mesh: TriMesh,
    /// `kept[v]` is the input vertex that vertex `v` of [`Repaired::mesh`] is (ascending,
    /// so the vertices keep their relative order).
    pub kept: Vec<u32>,
    /// What was dropped, in counts.
    pub report: RepairReport,
}

/// What [`repair`] dropped, in counts. The dropped vertices are the
/// [`RepairReport::unreferenced_vertices`], the [`RepairReport::degenerate_vertices`] and
/// the [`RepairReport::component_vertices`], and, for a point cloud, the
/// [`RepairReport::duplicate_points`]; every other vertex is kept.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RepairReport {
    /// Vertices of the input that no face uses.
    pub unreferenced_vertices: usize,
    /// Faces dropped as degenerate ([`crate::is_degenerate_triangle`]: zero area,
    /// collinear corners, or thinner than [`crate::DEGENERATE_AREA_RATIO`] times their
    /// longest edge squared).
    pub degenerate_faces: usize,
    /// Faces dropped because an earlier face has the same three vertices (in either
    /// orientation).
    pub duplicate_faces: usize,
    /// Vertices whose every face was degenerate (dropped with those faces).
    pub degenerate_vertices: usize,
    /// Connected components dropped: every one but the largest by area.
    pub dropped_components: usize,
    /// Vertices of the dropped components.
    pub component_vertices: usize,
    /// The dropped components' share of the area of the non-degenerate faces, in `[0, 1)`.
    pub component_area: f64,
    /// Points of a point cloud at the same position as an earlier point, merged into it
    /// (a mesh's vertices are never merged: [`repair`] leaves this 0).
    pub duplicate_points: usize,
}

impl RepairReport {
    /// Whether nothing was dropped (the repaired mesh is the input).
    pub fn is_empty(&self) -> bool {
        self.unreferenced_vertices == 0
            && self.degenerate_faces == 0
            && self.duplicate_faces == 0
            && self.degenerate_vertices == 0
            && self.dropped_components == 0
            && self.duplicate_points == 0
    }

    /// Vertices dropped in all.
    pub fn dropped_vertices(&self) -> usize {
        self.unreferenced_vertices
            + self.degenerate_vertices
            + self.component_vertices
            + self.duplicate_points
    }
}

/// One line listing what was dropped, e.g. `dropped 3 degenerate faces, 1 unreferenced
/// vertex, 2 small components (41 vertices, 0.3% of the area)`, or `nothing dropped`.
impl fmt::Display for RepairReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return write!(f, "nothing dropped");
        }
        let plural =
            |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let mut parts = Vec::new();
        if self.degenerate_faces > 0 {
            let vertices = if self.degenerate_vertices > 0 {
                format!(
                    " (and {} only on them)",
                    plural(self.degenerate_vertices, "vertex", "vertices")
                )
            } else {
                String::new()
            };
            parts.push(format!(
                "{}{vertices}",
                plural(self.degenerate_faces, "degenerate face", "degenerate faces")
            ));
        }
        if self.duplicate_faces > 0 {
            let what = ("duplicate face", "duplicate faces");
            parts.push(plural(self.duplicate_faces, what.0, what.1));
        }
        if self.duplicate_points > 0 {
            let what = ("duplicate point", "duplicate points");
            parts.push(plural(self.duplicate_points, what.0, what.1));
        }
        if self.unreferenced_vertices > 0 {
            let what = ("unreferenced vertex", "unreferenced vertices");
            parts.push(plural(self.unreferenced_vertices, what.0, what.1));
        }
        if self.dropped_components > 0 {
            let what = ("small component", "small components");
            let percent = 100.0 * self.component_area;
            let share = if percent < 0.05 {
                "less than 0.1%".to_string()
            } else {
                format!("{percent:.1}%")
            };
            parts.push(format!(
                "{} ({}, {share} of the area)",
                plural(self.dropped_components, what.0, what.1),
                plural(self.component_vertices, "vertex", "vertices"),
            ));
        }
        write!(f, "dropped {}", parts.join(", "))
    }
}

/// Repairs `mesh` for the intrinsic algorithms: drops degenerate faces
/// ([`crate::is_degenerate_triangle`], scale-free), faces repeating an earlier face's
/// vertices, every connected component but the largest by area (faces sharing a vertex
/// are connected, as in [`crate::MeshReport`]), and every vertex left without a face
/// (unreferenced ones included). Faces that repeat a vertex cannot occur: [`TriMesh::new`]
/// rejects them.
///
/// Returns the repaired mesh (a copy of the input when nothing is dropped), the input
/// vertex of each of its vertices and a [`RepairReport`]; [`MeshError::AllFacesDegenerate`]
/// when no face is left. `O(F)` expected time.
///
/// ```
/// use bfm_mesh::{repair, Point3, TriMesh};
/// // Two triangles sharing an edge, a collinear face (0, 1, 4) and an unused vertex 5.
/// let mesh = TriMesh::new(
///     vec![
///         Point3::new(0.0, 0.0, 0.0),
///         Point3::new(1.0, 0.0, 0.0),
///         Point3::new(1.0, 1.0, 0.0),
///         Point3::new(0.0, 1.0, 0.0),
///         Point3::new(2.0, 0.0, 0.0),
///         Point3::new(5.0, 5.0, 5.0),
///     ],
///     vec![[0, 1, 2], [0, 2, 3], [0, 1, 4]],
/// )?;
/// let repaired = repair(&mesh)?;
/// assert_eq!(repaired.kept, vec![0, 1, 2, 3]);
/// assert_eq!(repaired.mesh.n_faces(), 2);
/// let report = repaired.report;
/// assert_eq!((report.degenerate_faces, report.degenerate_vertices), (1, 1));
/// assert_eq!(report.unreferenced_vertices, 1);
/// assert_eq!(report.dropped_vertices(), 2);
/// assert_eq!(
///     report.to_string(),
///     "dropped 1 degenerate face (and 1 vertex only on them), 1 unreferenced vertex"
/// );
/// # Ok::<(), bfm_mesh::MeshError>(())
/// ```
pub fn repair(mesh: &TriMesh) -> Result<Repaired, MeshError> {
    let n = mesh.n_vertices();
    let mut report = RepairReport::default();
    let mut referenced = vec![false; n];
    for face in mesh.faces() {
        face.iter().for_each(|&v| referenced[v as usize] = true);
    }
    report.unreferenced_vertices = referenced.iter().filter(|&&r| !r).count();

    // Clean faces: neither degenerate nor repeating an earlier face's vertex set.
    let intrinsic = mesh.intrinsic();
    let unit = mesh.coordinate_unit();
    let areas = mesh.relative_face_areas(unit);
    let mut seen = HashSet::with_capacity(mesh.n_faces());
    let mut clean = Vec::with_capacity(mesh.n_faces());
    for (f, face) in mesh.faces().iter().enumerate() {
        if is_degenerate_triangle(intrinsic.lengths()[f]) {
            report.degenerate_faces += 1;
            continue;
        }
        let mut key = *face;
        key.sort_unstable();
        if !seen.insert(key) {
            report.duplicate_faces += 1;
            continue;
        }
        clean.push(f);
    }
    if clean.is_empty() {
        return Err(MeshError::AllFacesDegenerate {
            faces: mesh.n_faces(),
        });
    }
    let mut on_clean = vec![false; n];
    for &f in &clean {
        mesh.faces()[f]
            .iter()
            .for_each(|&v| on_clean[v as usize] = true);
    }
    report.degenerate_vertices = (0..n).filter(|&v| referenced[v] && !on_clean[v]).count();

    // The largest component by area, then by faces (the first on ties).
    let faces: Vec<[u32; 3]> = clean.iter().map(|&f| mesh.faces()[f]).collect();
    let components = Components::new(n, &faces);
    let mut component_area = vec![0.0; components.count()];
    let mut component_faces = vec![0usize; components.count()];
    for (&f, face) in clean.iter().zip(&faces) {
        let c = components.label(face[0] as usize);
        component_area[c] += areas[f];
        component_faces[c] += 1;
    }
    let size = |c: usize| (component_area[c], component_faces[c]);
    let largest = (0..components.count())
        .filter(|&c| component_faces[c] > 0)
        .reduce(|best, c| if size(c) > size(best) { c } else { best })
        .expect("a clean face makes a component");
    let total: f64 = component_area.iter().sum();
    let is_kept = |v: usize| on_clean[v] && components.label(v) == largest;
    let mut dropped = vec![false; components.count()];
    for v in (0..n).filter(|&v| on_clean[v] && !is_kept(v)) {
        dropped[components.label(v)] = true;
        report.component_vertices += 1;
    }
    report.dropped_components = dropped.iter().filter(|&&d| d).count();
    if total > 0.0 {
        report.component_area = (total - component_area[largest]) / total;
    }

    let kept: Vec<u32> = (0..n as u32).filter(|&v| is_kept(v as usize)).collect();
    if report.is_empty() {
        return Ok(Repaired {
            mesh: mesh.clone(),
            kept,
            report,
        });
    }
    let mut new_index = vec![u32::MAX; n];
    for (i, &v) in kept.iter().enumerate() {
        new_index[v as usize] = i as u32;
    }
    let kept_faces = faces
        .iter()
        .filter(|face| is_kept(face[0] as usize))
        .map(|face| face.map(|v| new_index[v as usize]))
        .collect();
    let vertices = kept.iter().map(|&v| mesh.vertices()[v as usize]).collect();
    Ok(Repaired {
        mesh: TriMesh::new(vertices, kept_faces)?,
        kept,
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    /// A closed tetrahedron (vertices 0..4) of area ≈ 2.37 and a small far triangle
    /// (vertices 4..7, area 0.005).
    fn tetrahedron_and_chip() -> TriMesh {
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [5.0, 5.0, 5.0],
            [5.1, 5.0, 5.0],
            [5.0, 5.1, 5.0],
        ]
        .map(Point3::from)
        .to_vec();
        let f = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2], [4, 5, 6]];
        TriMesh::new(v, f).unwrap()
    }

    #[test]
    fn a_clean_mesh_is_kept_whole() {
        let m = TriMesh::new(
            tetrahedron_and_chip().vertices()[..4].to_vec(),
            tetrahedron_and_chip().faces()[..4].to_vec(),
        )
        .unwrap();
        let r = repair(&m).unwrap();
        assert_eq!(r.mesh, m);
        assert_eq!(r.kept, vec![0, 1, 2, 3]);
        assert!(r.report.is_empty());
        assert_eq!(r.report.to_string(), "nothing dropped");
    }

    #[test]
    fn keeps_the_largest_component_by_area() {
        let r = repair(&tetrahedron_and_chip()).unwrap();
        assert_eq!(r.kept, vec![0, 1, 2, 3]);
        assert_eq!(r.mesh.n_faces(), 4);
        assert_eq!(r.report.dropped_components, 1);
        assert_eq!(r.report.component_vertices, 3);
        assert!((r.report.component_area - 0.005 / (0.005 + 2.366_025)).abs() < 1e-6);
        assert_eq!(
            r.report.to_string(),
            "dropped 1 small component (3 vertices, 0.2% of the area)"
        );
        let tiny = RepairReport {
            dropped_components: 2,
            component_vertices: 41,
            component_area: 1e-4,
            ..RepairReport::default()
        };
        assert_eq!(
            tiny.to_string(),
            "dropped 2 small components (41 vertices, less than 0.1% of the area)"
        );
    }

    #[test]
    fn drops_duplicates_degenerate_faces_and_unreferenced_vertices() {
        let mut v = tetrahedron_and_chip().vertices()[..4].to_vec();
        v.push(Point3::new(0.5, 0.0, 0.0)); // 4: on edge 0-1
        v.push(Point3::new(9.0, 9.0, 9.0)); // 5: unused
        let mut f = tetrahedron_and_chip().faces()[..4].to_vec();
        f.push([0, 4, 1]); // collinear
        f.push([1, 0, 2]); // face 0 reversed
        let r = repair(&TriMesh::new(v, f).unwrap()).unwrap();
        assert_eq!(r.kept, vec![0, 1, 2, 3]);
        assert_eq!(r.mesh.faces(), &tetrahedron_and_chip().faces()[..4]);
        let report = r.report;
        assert_eq!(
            (report.degenerate_faces, report.duplicate_faces),
            (1, 1),
            "{report:?}"
        );
        assert_eq!(
            (report.degenerate_vertices, report.unreferenced_vertices),
            (1, 1)
        );
        assert_eq!(report.dropped_components, 0);
        assert_eq!(report.dropped_vertices(), 2);
    }

    #[test]
    fn degeneracy_is_scale_free() {
        let base = tetrahedron_and_chip();
        for scale in [1e-200, 1e-22, 1.0, 1e160, 1e200] {
            let m = base.scaled(scale).unwrap();
            let r = repair(&m).unwrap();
            assert_eq!(r.kept, vec![0, 1, 2, 3], "scale {scale}");
            assert_eq!(r.report.degenerate_faces, 0, "scale {scale}");
        }
    }

    #[test]
    fn nothing_left_is_an_error() {
        let flat = TriMesh::new(
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]
                .map(Point3::from)
                .to_vec(),
            vec![[0, 1, 2]],
        )
        .unwrap();
        let e = repair(&flat).unwrap_err();
        assert_eq!(e, MeshError::AllFacesDegenerate { faces: 1 });
        assert!(e.to_string().contains("every face is degenerate"), "{e}");
    }
}
