//! Isotropic remeshing onto an implicit surface (after Botsch & Kobbelt 2004): split long
//! edges, collapse short ones, flip edges towards valence 6, relax vertices tangentially and
//! project them back onto the surface by Newton steps; finally flip to an (extrinsically)
//! Delaunay triangulation, which keeps cotangent weights non-negative.
//!
//! Every operation preserves a closed oriented 2-manifold and its genus: collapses check
//! the link condition, flips never create an existing edge, and moves and collapses are
//! rejected when they would fold or flatten a triangle.

use bfm_mesh::{Point3, Vector3};

use super::field::Field;

/// A triangle whose doubled area is below this fraction of its longest edge squared counts
/// as too thin to create (an equilateral triangle has 0.87).
const MIN_SHAPE: f64 = 0.02;
/// Triangles below this shape are repaired by [`Remesher::fix_slivers`] (0.1 is a cap with
/// two 11° angles or a needle with a 6° angle).
const SLIVER: f64 = 0.1;

/// A face id with its corners rotated to a chosen start.
type OrientedFace = (u32, [u32; 3]);

/// The mesh being remeshed: positions, faces (with tombstones) and vertex→face incidence.
pub(crate) struct Remesher<'a> {
    pos: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
    alive: Vec<bool>,
    vertex_faces: Vec<Vec<u32>>,
    field: &'a Field,
    target: f64,
}

/// Twice the area vector of the triangle `p`.
fn cross(p: [Point3<f64>; 3]) -> Vector3<f64> {
    (p[1] - p[0]).cross(&(p[2] - p[0]))
}

/// Doubled area over longest edge squared: 0 for a degenerate triangle.
fn shape(p: [Point3<f64>; 3]) -> f64 {
    let longest = (0..3)
        .map(|i| (p[i] - p[(i + 1) % 3]).norm_squared())
        .fold(0.0, f64::max);
    if longest > 0.0 {
        cross(p).norm() / longest
    } else {
        0.0
    }
}

/// `face` rotated so that it starts with `v` (which must be one of its corners).
fn starting_at(face: [u32; 3], v: u32) -> [u32; 3] {
    match face.iter().position(|&x| x == v) {
        Some(0) => face,
        Some(1) => [face[1], face[2], face[0]],
        _ => [face[2], face[0], face[1]],
    }
}

impl<'a> Remesher<'a> {
    /// Starts from a closed oriented manifold mesh lying near `field`'s zero set, aiming at
    /// edges of length `target`.
    pub fn new(pos: Vec<Point3<f64>>, faces: Vec<[u32; 3]>, field: &'a Field, target: f64) -> Self {
        let mut vertex_faces = vec![Vec::new(); pos.len()];
        for (f, face) in faces.iter().enumerate() {
            for &v in face {
                vertex_faces[v as usize].push(f as u32);
            }
        }
        let alive = vec![true; faces.len()];
        Self {
            pos,
            faces,
            alive,
            vertex_faces,
            field,
            target,
        }
    }

    /// Runs `iterations` rounds of split/collapse/flip/relax, then Delaunay flips.
    pub fn run(&mut self, iterations: usize) {
        for v in 0..self.pos.len() {
            self.pos[v] = self.field.project(&self.pos[v]);
        }
        for _ in 0..iterations {
            self.split_long_edges();
            self.collapse_short_edges();
            self.flip_edges(Self::improves_valence);
            self.relax();
            self.fix_slivers();
        }
        for _ in 0..3 {
            if self.flip_edges(Self::is_not_delaunay) == 0 {
                break;
            }
        }
        self.fix_slivers();
    }

    /// Compacts the mesh: live faces and the vertices they use, renumbered.
    pub fn into_parts(self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let mut new_index = vec![u32::MAX; self.pos.len()];
        let mut pos = Vec::new();
        let mut faces = Vec::new();
        for (face, _) in self.faces.iter().zip(&self.alive).filter(|(_, &a)| a) {
            faces.push(face.map(|v| {
                if new_index[v as usize] == u32::MAX {
                    new_index[v as usize] = pos.len() as u32;
                    pos.push(self.pos[v as usize]);
                }
                new_index[v as usize]
            }));
        }
        (pos, faces)
    }

    fn points(&self, face: [u32; 3]) -> [Point3<f64>; 3] {
        face.map(|v| self.pos[v as usize])
    }

    /// Unique undirected edges of the live faces.
    fn edges(&self) -> Vec<[u32; 2]> {
        let mut edges: Vec<[u32; 2]> = self
            .faces
            .iter()
            .zip(&self.alive)
            .filter(|(_, &a)| a)
            .flat_map(|(f, _)| (0..3).map(move |i| [f[i], f[(i + 1) % 3]]))
            .filter(|[a, b]| a < b)
            .collect();
        edges.sort_unstable();
        edges
    }

    /// The two faces of edge `a–b` as `([a, b, c], [b, a, d])` with their ids, if it is an
    /// interior manifold edge.
    fn edge_faces(&self, a: u32, b: u32) -> Option<(OrientedFace, OrientedFace)> {
        let mut found = self.vertex_faces[a as usize]
            .iter()
            .filter(|&&f| self.faces[f as usize].contains(&b));
        let (&f, &g) = (found.next()?, found.next()?);
        if found.next().is_some() {
            return None;
        }
        let (rf, rg) = (
            starting_at(self.faces[f as usize], a),
            starting_at(self.faces[g as usize], a),
        );
        // in [a, b, c] the edge runs a→b; in the other face it runs b→a, i.e. [a, d, b]
        if rf[1] == b && rg[2] == b {
            Some(((f, rf), (g, [b, a, rg[1]])))
        } else if rg[1] == b && rf[2] == b {
            Some(((g, rg), (f, [b, a, rf[1]])))
        } else {
            None
        }
    }

    /// Sorted neighbours of `v`.
    fn neighbours(&self, v: u32) -> Vec<u32> {
        let mut n: Vec<u32> = self.vertex_faces[v as usize]
            .iter()
            .flat_map(|&f| self.faces[f as usize])
            .filter(|&w| w != v)
            .collect();
        n.sort_unstable();
        n.dedup();
        n
    }

    fn detach(&mut self, v: u32, f: u32) {
        self.vertex_faces[v as usize].retain(|&g| g != f);
    }

    fn attach(&mut self, v: u32, f: u32) {
        self.vertex_faces[v as usize].push(f);
    }

    fn add_face(&mut self, face: [u32; 3]) {
        let f = self.faces.len() as u32;
        self.faces.push(face);
        self.alive.push(true);
        for v in face {
            self.attach(v, f);
        }
    }

    fn length(&self, a: u32, b: u32) -> f64 {
        (self.pos[a as usize] - self.pos[b as usize]).norm()
    }

    fn split_long_edges(&mut self) {
        let limit = 4.0 / 3.0 * self.target;
        for [a, b] in self.edges() {
            if self.length(a, b) <= limit {
                continue;
            }
            let Some(((f, [_, _, c]), (g, [_, _, d]))) = self.edge_faces(a, b) else {
                continue;
            };
            let mid =
                Point3::from((self.pos[a as usize].coords + self.pos[b as usize].coords) / 2.0);
            let m = self.pos.len() as u32;
            self.pos.push(self.field.project(&mid));
            self.vertex_faces.push(Vec::new());
            // [a, b, c] → [a, m, c] + [m, b, c];  [b, a, d] → [b, m, d] + [m, a, d]
            self.faces[f as usize] = [a, m, c];
            self.detach(b, f);
            self.attach(m, f);
            self.add_face([m, b, c]);
            self.faces[g as usize] = [b, m, d];
            self.detach(a, g);
            self.attach(m, g);
            self.add_face([m, a, d]);
        }
    }

    fn collapse_short_edges(&mut self) {
        let short = 4.0 / 5.0 * self.target;
        for [a, b] in self.edges() {
            if self.vertex_faces[a as usize].is_empty() || self.vertex_faces[b as usize].is_empty()
            {
                continue;
            }
            if self.length(a, b) < short {
                self.try_collapse(a, b, 4.0 / 3.0 * self.target);
            }
        }
    }

    /// Collapses edge `a–b` into `a`, placed at the projected midpoint, if that keeps the
    /// mesh manifold, creates no edge longer than `max_edge`, and folds or flattens no
    /// triangle.
    fn try_collapse(&mut self, a: u32, b: u32, max_edge: f64) -> bool {
        let Some(((f, _), (g, _))) = self.edge_faces(a, b) else {
            return false;
        };
        let (na, nb) = (self.neighbours(a), self.neighbours(b));
        let common = na.iter().filter(|v| nb.binary_search(v).is_ok()).count();
        if common != 2 {
            return false; // link condition
        }
        let mid = Point3::from((self.pos[a as usize].coords + self.pos[b as usize].coords) / 2.0);
        let p = self.field.project(&mid);
        if na
            .iter()
            .chain(&nb)
            .any(|&w| w != a && w != b && (self.pos[w as usize] - p).norm() > max_edge)
        {
            return false;
        }
        let moved: Vec<u32> = self.vertex_faces[a as usize]
            .iter()
            .chain(&self.vertex_faces[b as usize])
            .copied()
            .filter(|&h| h != f && h != g)
            .collect();
        for &h in &moved {
            let old = self.points(self.faces[h as usize]);
            let new = self.faces[h as usize].map(|v| {
                if v == a || v == b {
                    p
                } else {
                    self.pos[v as usize]
                }
            });
            if !self.acceptable_change(old, new) {
                return false;
            }
        }
        for h in [f, g] {
            self.alive[h as usize] = false;
            for v in self.faces[h as usize] {
                self.detach(v, h);
            }
        }
        for h in std::mem::take(&mut self.vertex_faces[b as usize]) {
            for v in self.faces[h as usize].iter_mut() {
                if *v == b {
                    *v = a;
                }
            }
            self.attach(a, h);
        }
        self.pos[a as usize] = p;
        true
    }

    /// Whether a triangle may move from `old` to `new`: it faces outward (along the field's
    /// gradient), keeps its orientation (normals within 60°) unless the old triangle was a
    /// sliver or tiny, and does not become thinner than [`MIN_SHAPE`] unless it already was.
    fn acceptable_change(&self, old: [Point3<f64>; 3], new: [Point3<f64>; 3]) -> bool {
        let (n0, n1) = (cross(old), cross(new));
        let (s0, s1) = (shape(old), shape(new));
        if !(s1 > 0.0 && s1 >= MIN_SHAPE.min(s0)) {
            return false;
        }
        let centroid = Point3::from((new[0].coords + new[1].coords + new[2].coords) / 3.0);
        if n1.dot(&self.field.value_gradient(&centroid).1) <= 0.0 {
            return false;
        }
        let tiny = n0.norm() < 1e-4 * self.target * self.target;
        tiny || s0 < MIN_SHAPE || n0.dot(&n1) > 0.5 * n0.norm() * n1.norm()
    }

    /// Flips every edge for which `wants` holds and the flip is valid ([`Self::try_flip`]).
    /// Returns the number of flips.
    fn flip_edges(&mut self, wants: fn(&Self, [u32; 4]) -> bool) -> usize {
        let mut flips = 0;
        for [a, b] in self.edges() {
            flips += usize::from(self.try_flip(a, b, wants, 0.5, MIN_SHAPE));
        }
        flips
    }

    /// Flips edge `a–b` (faces `[a, b, c]`, `[b, a, d]` become `[c, a, d]`, `[d, b, c]`) if
    /// `wants(self, [a, b, c, d])`, the edge `c–d` does not exist yet, `a` and `b` keep at
    /// least three neighbours, and the new triangles face outward, have a shape of at least
    /// `min_shape` and normals within `acos(min_cos)` of the old pair's.
    fn try_flip(
        &mut self,
        a: u32,
        b: u32,
        wants: fn(&Self, [u32; 4]) -> bool,
        min_cos: f64,
        min_shape: f64,
    ) -> bool {
        let Some(((f, [_, _, c]), (g, [_, _, d]))) = self.edge_faces(a, b) else {
            return false;
        };
        let valence = |v: u32| self.vertex_faces[v as usize].len();
        if c == d
            || valence(a) <= 3
            || valence(b) <= 3
            || self.neighbours(c).binary_search(&d).is_ok()
        {
            return false;
        }
        if !wants(self, [a, b, c, d]) {
            return false;
        }
        let (new_f, new_g) = ([c, a, d], [d, b, c]);
        // area-weighted, so that a degenerate old triangle does not count
        let average = cross(self.points([a, b, c])) + cross(self.points([b, a, d]));
        let (pf, pg) = (self.points(new_f), self.points(new_g));
        let keeps = |p: [Point3<f64>; 3]| {
            let n = cross(p);
            let centroid = Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
            n.dot(&average) > min_cos * n.norm() * average.norm()
                && shape(p) >= min_shape
                && n.dot(&self.field.value_gradient(&centroid).1) > 0.0
        };
        if !(keeps(pf) && keeps(pg) && cross(pf).dot(&cross(pg)) > 0.0) {
            return false;
        }
        self.faces[f as usize] = new_f;
        self.detach(b, f);
        self.attach(d, f);
        self.faces[g as usize] = new_g;
        self.detach(a, g);
        self.attach(c, g);
        true
    }

    /// Removes triangles thinner than [`SLIVER`]: a cap (an angle above 120°) by flipping
    /// its longest edge, a needle (or a cap that cannot be flipped) by collapsing its
    /// shortest edge. Repairs accept more than
    /// regular remeshing does (normals turning up to 90°, edges up to twice the target) as
    /// long as the sliver's replacements are better shaped than it.
    fn fix_slivers(&mut self) {
        for f in 0..self.faces.len() {
            if !self.alive[f] {
                continue;
            }
            let face = self.faces[f];
            let p = self.points(face);
            let sliver = shape(p);
            if sliver >= SLIVER {
                continue;
            }
            // edge i is opposite corner i
            let length = |i: usize| (p[(i + 1) % 3] - p[(i + 2) % 3]).norm();
            let by_length = |x: &usize, y: &usize| length(*x).total_cmp(&length(*y));
            let long = (0..3).max_by(by_length).unwrap_or(0);
            let short = (0..3).min_by(by_length).unwrap_or(0);
            let edge = |i: usize| (face[(i + 1) % 3], face[(i + 2) % 3]);
            let apex = (p[(long + 1) % 3] - p[long]).angle(&(p[(long + 2) % 3] - p[long]));
            let (a, b) = edge(long);
            if apex <= 120f64.to_radians() || !self.try_flip(a, b, |_, _| true, 0.0, 2.0 * sliver) {
                let (a, b) = edge(short);
                self.try_collapse(a, b, 2.0 * self.target);
            }
        }
    }

    /// Flip criterion: the squared deviation of the four valences from 6 decreases.
    fn improves_valence(&self, [a, b, c, d]: [u32; 4]) -> bool {
        let dev = |v: u32, delta: i64| {
            let x = self.vertex_faces[v as usize].len() as i64 + delta - 6;
            x * x
        };
        let before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
        let after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
        after < before
    }

    /// Flip criterion: the angles opposite edge `a–b` sum to more than π.
    fn is_not_delaunay(&self, [a, b, c, d]: [u32; 4]) -> bool {
        let angle = |apex: u32| {
            let p = self.pos[apex as usize];
            let (u, v) = (self.pos[a as usize] - p, self.pos[b as usize] - p);
            u.angle(&v)
        };
        angle(c) + angle(d) > std::f64::consts::PI + 1e-9
    }

    /// One sweep of tangential smoothing towards the neighbours' centroid, each move
    /// projected back onto the surface and kept only if no incident triangle degrades.
    fn relax(&mut self) {
        for v in 0..self.pos.len() as u32 {
            let nbrs = self.neighbours(v);
            if nbrs.is_empty() {
                continue;
            }
            let p = self.pos[v as usize];
            let centroid = nbrs
                .iter()
                .fold(Vector3::zeros(), |s, &w| s + self.pos[w as usize].coords)
                / nbrs.len() as f64;
            let (_, grad) = self.field.value_gradient(&p);
            let Some(n) = grad.try_normalize(1e-9) else {
                continue;
            };
            let delta = centroid - p.coords;
            let q = self.field.project(&(p + 0.8 * (delta - n * n.dot(&delta))));
            let ok = self.vertex_faces[v as usize].iter().all(|&f| {
                let face = self.faces[f as usize];
                let old = self.points(face);
                let new = face.map(|w| if w == v { q } else { self.pos[w as usize] });
                self.acceptable_change(old, new)
            });
            if ok {
                self.pos[v as usize] = q;
            }
        }
    }
}
