//! Validation report of a [`TriMesh`]: counts, topology and every defect found.

use std::fmt;

use crate::boundary::boundary_curves;
use crate::fans::Fans;
use crate::problem::{write_list, Problem};
use crate::scale::EDGE_LENGTH_RANGE;
use crate::topology::Edges;
use crate::trimesh::TriMesh;
use crate::union_find::{Union, UnionFind};

/// A face is *zero-area* when its area is at most this times the squared mean edge length
/// of the mesh (a relative, scale-free tolerance well above round-off, which is ~1e-16).
pub const ZERO_AREA_TOLERANCE: f64 = 1e-12;

/// A face that is not zero-area is a *needle* when its smallest angle is below this many
/// radians (about 0.006°): its cotangent weights exceed 10⁴, which ruins the conditioning
/// of cotangent Laplacians.
pub const NEEDLE_ANGLE: f64 = 1e-4;

/// Counts, topology and defects of a mesh, built by [`TriMesh::report`].
///
/// Index lists are sorted ascending. [`TriMesh::report`] runs in `O(F log F)` at worst (the
/// half-edges are bucketed by vertex, the rest is linear with union-find). Conventions:
///
/// * **Components** are the pieces of the surface: two faces are connected when they share
///   a vertex (so a bow-tie is one component). This is the number of connected components of
///   the vertex graph restricted to referenced vertices, i.e. the multiplicity of the zero
///   eigenvalue of the mesh Laplacian. Unreferenced vertices are listed separately and are
///   not components.
/// * The **Euler characteristic** is `χ = V − E + F` with `V` the number of *referenced*
///   vertices, so that isolated points do not change the topology of the surface.
/// * **Genus** is given when the mesh is manifold (no non-manifold edge or vertex) and
///   orientable: per component `χ_c = 2 − 2 g_c − b_c` with `b_c` its boundary loops, and
///   the reported genus is `Σ g_c`.
/// * **Orientation** is checked on manifold edges (two faces): the edge is *inconsistent*
///   when both faces traverse it in the same direction. The mesh is *orientable* when some
///   choice of face flips makes every manifold edge consistent; edges with three or more
///   faces are ignored by both checks (they are reported as non-manifold).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshReport {
    /// Number of vertices, including unreferenced ones.
    pub n_vertices: usize,
    /// Number of vertices used by at least one face.
    pub n_referenced_vertices: usize,
    /// Number of faces.
    pub n_faces: usize,
    /// Number of unique undirected edges.
    pub n_edges: usize,
    /// Number of edges with exactly one face.
    pub n_boundary_edges: usize,
    /// Number of connected components of the surface (faces sharing a vertex are connected).
    pub n_components: usize,
    /// `V − E + F`, with `V` the number of referenced vertices.
    pub euler_characteristic: i64,
    /// Total genus `Σ g_c`; `None` unless the mesh is manifold and orientable.
    pub genus: Option<usize>,
    /// Whether the faces can be flipped so that every manifold edge is consistent.
    pub orientable: bool,
    /// Closed boundary loops, each the ordered vertices of one boundary curve (`k` edges as
    /// `k` vertices, the first not repeated). A vertex where boundaries touch appears in each
    /// loop through it. A loop runs in the direction of the face of its lowest-numbered edge.
    pub boundary_loops: Vec<Vec<u32>>,
    /// Open boundary chains (`k` edges as `k + 1` vertices). Only non-manifold edges can
    /// produce them; every boundary edge is in exactly one loop or chain.
    pub boundary_chains: Vec<Vec<u32>>,
    /// Faces of area at most [`ZERO_AREA_TOLERANCE`] × (mean edge length)².
    pub zero_area_faces: Vec<u32>,
    /// Faces, not zero-area, whose smallest angle is below [`NEEDLE_ANGLE`].
    pub needle_faces: Vec<u32>,
    /// Vertices used by no face.
    pub unreferenced_vertices: Vec<u32>,
    /// Faces with the same vertex set as an earlier face (in either orientation); the first
    /// occurrence is not listed.
    pub duplicate_faces: Vec<u32>,
    /// Edges (sorted endpoints) with more than two faces.
    pub non_manifold_edges: Vec<[u32; 2]>,
    /// Vertices whose faces form more than one fan (surface pieces touching at a point).
    /// Vertices whose fans are joined only through a non-manifold edge are not listed here.
    pub non_manifold_vertices: Vec<u32>,
    /// Manifold edges (sorted endpoints) traversed in the same direction by both faces.
    pub inconsistent_edges: Vec<[u32; 2]>,
    /// The longest edge length; outside [`EDGE_LENGTH_RANGE`] the Laplacians and geodesic
    /// solvers refuse the mesh ([`Problem::Scale`]).
    pub longest_edge: f64,
}

impl TriMesh {
    /// Checks the mesh: counts, components, boundaries, manifoldness, orientation, Euler
    /// characteristic, genus, degenerate and duplicate faces. `O(F log F)`.
    ///
    /// ```
    /// use bfm_mesh::{Point3, TriMesh};
    /// // A tetrahedron: closed, orientable, genus 0.
    /// let tet = TriMesh::new(
    ///     vec![
    ///         Point3::new(0.0, 0.0, 0.0),
    ///         Point3::new(1.0, 0.0, 0.0),
    ///         Point3::new(0.0, 1.0, 0.0),
    ///         Point3::new(0.0, 0.0, 1.0),
    ///     ],
    ///     vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    /// )?;
    /// let report = tet.report();
    /// assert!(report.is_closed_manifold());
    /// assert_eq!((report.euler_characteristic, report.genus), (2, Some(0)));
    /// assert!(report.problems().is_empty());
    /// # Ok::<(), bfm_mesh::MeshError>(())
    /// ```
    pub fn report(&self) -> MeshReport {
        let faces = self.faces();
        let edges = self.edges();
        let fans = Fans::new(self.n_vertices(), faces, &edges);
        let n_edges = edges.len();

        let (mut unreferenced_vertices, mut non_manifold_vertices) = (Vec::new(), Vec::new());
        for (v, &n) in fans.per_vertex().iter().enumerate() {
            match n {
                0 => unreferenced_vertices.push(v as u32),
                1 => {}
                _ => non_manifold_vertices.push(v as u32),
            }
        }
        let n_referenced_vertices = self.n_vertices() - unreferenced_vertices.len();

        let non_manifold_edges: Vec<[u32; 2]> = (0..n_edges)
            .filter(|&e| edges.valence(e) > 2)
            .map(|e| edges.endpoints()[e])
            .collect();
        let n_boundary_edges = (0..n_edges).filter(|&e| edges.is_boundary(e)).count();
        let curves = boundary_curves(faces, &edges, &fans);
        let (inconsistent_edges, orientable) = orientation(faces, &edges);
        let components = vertex_components(self);
        let (zero_area_faces, needle_faces) = degenerate_faces(self, &edges);
        let longest_edge = self.longest_edge();

        let euler_characteristic =
            n_referenced_vertices as i64 - n_edges as i64 + self.n_faces() as i64;
        let manifold = non_manifold_edges.is_empty() && non_manifold_vertices.is_empty();
        let genus = (manifold && orientable)
            .then(|| total_genus(faces, &edges, &components, &curves.loops))
            .flatten();

        MeshReport {
            n_vertices: self.n_vertices(),
            n_referenced_vertices,
            n_faces: self.n_faces(),
            n_edges,
            n_boundary_edges,
            n_components: components.count,
            euler_characteristic,
            genus,
            orientable,
            boundary_loops: curves.loops,
            boundary_chains: curves.chains,
            zero_area_faces,
            needle_faces,
            unreferenced_vertices,
            duplicate_faces: duplicate_faces(faces, &edges),
            non_manifold_edges,
            non_manifold_vertices,
            inconsistent_edges,
            longest_edge,
        }
    }
}

impl MeshReport {
    /// No edge with more than two faces and no vertex with more than one fan.
    pub fn is_manifold(&self) -> bool {
        self.non_manifold_edges.is_empty() && self.non_manifold_vertices.is_empty()
    }

    /// No boundary edge.
    pub fn is_closed(&self) -> bool {
        self.n_boundary_edges == 0
    }

    /// Manifold without boundary (a watertight surface, possibly of several components).
    pub fn is_closed_manifold(&self) -> bool {
        self.is_manifold() && self.is_closed()
    }

    /// Every manifold edge is traversed in opposite directions by its two faces.
    pub fn is_consistently_oriented(&self) -> bool {
        self.inconsistent_edges.is_empty()
    }

    /// Exactly one component.
    pub fn is_connected(&self) -> bool {
        self.n_components == 1
    }

    /// Every defect found, most serious first (empty for a clean mesh).
    ///
    /// Boundaries are not defects (partial scans are legitimate input); they are shown by
    /// the report's [`Display`](fmt::Display).
    pub fn problems(&self) -> Vec<Problem<'_>> {
        let mut problems = Vec::new();
        if !EDGE_LENGTH_RANGE.contains(&self.longest_edge) {
            problems.push(Problem::Scale(self.longest_edge));
        }
        if !self.orientable {
            problems.push(Problem::NonOrientable);
        }
        if self.n_components > 1 {
            problems.push(Problem::Disconnected(self.n_components));
        }
        let lists = [
            Problem::NonManifoldEdges(&self.non_manifold_edges),
            Problem::NonManifoldVertices(&self.non_manifold_vertices),
            Problem::InconsistentOrientation(&self.inconsistent_edges),
            Problem::DuplicateFaces(&self.duplicate_faces),
            Problem::ZeroAreaFaces(&self.zero_area_faces),
            Problem::NeedleFaces(&self.needle_faces),
            Problem::UnreferencedVertices(&self.unreferenced_vertices),
        ];
        problems.extend(lists.into_iter().filter(|p| p.count() > 0));
        problems
    }
}

/// A multi-line summary: counts, topology, boundary loops, then one line per problem.
impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} vertices ({} referenced), {} faces, {} edges",
            self.n_vertices, self.n_referenced_vertices, self.n_faces, self.n_edges
        )?;
        let genus = match self.genus {
            Some(g) => g.to_string(),
            None => "undefined".to_string(),
        };
        writeln!(
            f,
            "{} component(s), Euler characteristic {}, genus {}, {}",
            self.n_components,
            self.euler_characteristic,
            genus,
            if self.orientable {
                "orientable"
            } else {
                "non-orientable"
            }
        )?;
        if self.is_closed() {
            write!(f, "closed (no boundary)")?;
        } else {
            let lengths: Vec<usize> = self.boundary_loops.iter().map(Vec::len).collect();
            write!(
                f,
                "{} boundary edges in {} loop(s)",
                self.n_boundary_edges,
                self.boundary_loops.len()
            )?;
            if !lengths.is_empty() {
                write!(f, " of length ")?;
                write_list(f, &lengths)?;
            }
            if !self.boundary_chains.is_empty() {
                write!(f, " and {} open chain(s)", self.boundary_chains.len())?;
            }
        }
        let problems = self.problems();
        if problems.is_empty() {
            write!(f, "\nno problems found")?;
        }
        for p in problems {
            write!(f, "\nproblem: {p}")?;
        }
        Ok(())
    }
}

/// Manifold edges traversed in the same direction by both faces, and whether the faces can
/// be flipped to make all of them consistent (a two-colouring with parity union-find).
fn orientation(faces: &[[u32; 3]], edges: &Edges) -> (Vec<[u32; 2]>, bool) {
    let mut uf = UnionFind::new(faces.len());
    let mut inconsistent = Vec::new();
    let mut orientable = true;
    for e in 0..edges.len() {
        let &[(f, i), (g, j)] = edges.faces_of(e) else {
            continue;
        };
        // A face traverses the edge opposite corner i from corner i+1 to corner i+2.
        let same_direction =
            faces[f as usize][(i as usize + 1) % 3] == faces[g as usize][(j as usize + 1) % 3];
        if same_direction {
            inconsistent.push(edges.endpoints()[e]);
        }
        if uf.union(f, g, same_direction) == Union::Conflict {
            orientable = false;
        }
    }
    (inconsistent, orientable)
}

/// Connected components of the surface, as a component id per referenced vertex.
struct SurfaceComponents {
    /// Component of each vertex (`u32::MAX` for unreferenced vertices).
    of_vertex: Vec<u32>,
    count: usize,
}

fn vertex_components(mesh: &TriMesh) -> SurfaceComponents {
    let all = mesh.components();
    let mut referenced = vec![false; mesh.n_vertices()];
    for face in mesh.faces() {
        for &v in face {
            referenced[v as usize] = true;
        }
    }
    // Renumber the components that contain a face; unreferenced vertices get u32::MAX.
    let mut id = vec![u32::MAX; all.count()];
    let mut count = 0;
    let of_vertex = (0..mesh.n_vertices())
        .map(|v| {
            if !referenced[v] {
                return u32::MAX;
            }
            let c = all.label(v);
            if id[c] == u32::MAX {
                id[c] = count;
                count += 1;
            }
            id[c]
        })
        .collect();
    SurfaceComponents {
        of_vertex,
        count: count as usize,
    }
}

/// `Σ g_c` from `χ_c = 2 − 2 g_c − b_c` per component; `None` if some component gives a
/// negative or half-integer genus (impossible on a manifold orientable mesh).
fn total_genus(
    faces: &[[u32; 3]],
    edges: &Edges,
    components: &SurfaceComponents,
    loops: &[Vec<u32>],
) -> Option<usize> {
    // Per component: 2 − b_c − χ_c = 2 − b_c − V_c + E_c − F_c, accumulated term by term.
    let mut twice_genus = vec![2i64; components.count];
    let of = |v: u32| components.of_vertex[v as usize] as usize;
    for (v, &c) in components.of_vertex.iter().enumerate() {
        if c != u32::MAX {
            twice_genus[of(v as u32)] -= 1;
        }
    }
    for &[a, _] in edges.endpoints() {
        twice_genus[of(a)] += 1;
    }
    for face in faces {
        twice_genus[of(face[0])] -= 1;
    }
    for boundary in loops {
        twice_genus[of(boundary[0])] -= 1;
    }
    twice_genus.iter().try_fold(0usize, |total, &t| {
        (t >= 0 && t % 2 == 0).then_some(total + t as usize / 2)
    })
}

/// Zero-area faces and needles (see [`ZERO_AREA_TOLERANCE`] and [`NEEDLE_ANGLE`]), measured
/// in units of [`TriMesh::coordinate_unit`] so that no square overflows.
fn degenerate_faces(mesh: &TriMesh, edges: &Edges) -> (Vec<u32>, Vec<u32>) {
    let unit = mesh.coordinate_unit();
    let lengths = mesh.relative_edge_lengths(edges, unit);
    let areas = mesh.relative_face_areas(unit);
    let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let area_tolerance = ZERO_AREA_TOLERANCE * mean * mean;
    let sin_needle = NEEDLE_ANGLE.sin();
    let (mut zero_area, mut needles) = (Vec::new(), Vec::new());
    for (f, fe) in edges.face_edges().iter().enumerate() {
        if areas[f] <= area_tolerance {
            zero_area.push(f as u32);
            continue;
        }
        // The smallest angle is opposite the shortest edge, between the two longest ones:
        // its sine is 2 A / (l_max l_mid).
        let mut l = fe.map(|e| lengths[e as usize]);
        l.sort_by(f64::total_cmp);
        if 2.0 * areas[f] < sin_needle * l[1] * l[2] {
            needles.push(f as u32);
        }
    }
    (zero_area, needles)
}

/// Faces whose vertex set repeats an earlier face's (later occurrences, sorted): two faces
/// with the same vertex set share each edge and have the same vertex opposite it.
fn duplicate_faces(faces: &[[u32; 3]], edges: &Edges) -> Vec<u32> {
    let mut duplicate = vec![false; faces.len()];
    let mut opposite: Vec<(u32, u32)> = Vec::new();
    for e in 0..edges.len() {
        let incident = edges.faces_of(e);
        if incident.len() < 2 {
            continue;
        }
        opposite.clear();
        opposite.extend(
            incident
                .iter()
                .map(|&(f, i)| (faces[f as usize][i as usize], f)),
        );
        opposite.sort_unstable();
        for w in opposite.windows(2) {
            if w[0].0 == w[1].0 {
                duplicate[w[1].1 as usize] = true;
            }
        }
    }
    (0..faces.len() as u32)
        .filter(|&f| duplicate[f as usize])
        .collect()
}
