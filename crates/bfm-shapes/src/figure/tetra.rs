//! Marching tetrahedra on a (rotated, shifted) cubic sampling grid.
//!
//! Every cube is split into the six Kuhn tetrahedra around its main diagonal, a split that
//! matches across neighbouring cubes. Contouring the sign of a field on such a tetrahedral
//! grid yields a closed, consistently oriented 2-manifold (vertices on crossing edges,
//! shared through an edge index), whatever the field.

use std::collections::HashMap;

use bfm_mesh::{Point3, Vector3};
use nalgebra::UnitQuaternion;
use rayon::prelude::*;

use super::field::Field;

/// A cubic lattice `origin + spacing·(i, j, k)` in a frame rotated by `rotation` from world.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SamplingGrid {
    rotation: UnitQuaternion<f64>,
    origin: Vector3<f64>,
    spacing: f64,
    dims: [usize; 3],
}

impl SamplingGrid {
    /// A grid of `spacing` in the frame `rotation` covering `field`'s capsules with two
    /// cells of margin; `shift ∈ [0,1)³` moves the lattice by a fraction of a cell.
    pub fn covering(
        field: &Field,
        spacing: f64,
        rotation: UnitQuaternion<f64>,
        shift: [f64; 3],
    ) -> Self {
        let inverse = rotation.inverse();
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for c in field.capsules() {
            for p in [c.a, c.b] {
                let q = inverse * p.coords;
                lo = lo.inf(&q.add_scalar(-c.radius));
                hi = hi.sup(&q.add_scalar(c.radius));
            }
        }
        let margin = 2.0 * spacing;
        let origin = lo.add_scalar(-margin) - Vector3::from(shift) * spacing;
        let dims = [0, 1, 2].map(|k| ((hi[k] + margin - origin[k]) / spacing).ceil() as usize + 1);
        Self {
            rotation,
            origin,
            spacing,
            dims,
        }
    }

    /// World position of lattice point `(i, j, k)`.
    fn point(&self, i: usize, j: usize, k: usize) -> Point3<f64> {
        let local = self.origin + Vector3::new(i as f64, j as f64, k as f64) * self.spacing;
        Point3::from(self.rotation * local)
    }

    /// Linear index of lattice point `(i, j, k)`.
    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Field values at every lattice point (parallel over z slices): exact within two
    /// lattice diagonals of the surface, where contouring interpolates them, and of the
    /// right sign elsewhere.
    pub fn sample(&self, field: &Field) -> Vec<f64> {
        let [nx, ny, nz] = self.dims;
        let band = 2.0 * 3f64.sqrt() * self.spacing;
        let mut values = vec![0.0; nx * ny * nz];
        values
            .par_chunks_mut(nx * ny)
            .enumerate()
            .for_each(|(k, slice)| {
                for j in 0..ny {
                    for i in 0..nx {
                        slice[i + nx * j] = field.banded_value(&self.point(i, j, k), band);
                    }
                }
            });
        debug_assert_eq!(values.len(), nx * ny * nz);
        values
    }
}

/// Axis order of the six Kuhn tetrahedra: tetrahedron `p` has corners `0, e[p0],
/// e[p0]+e[p1], (1,1,1)`.
const KUHN: [[usize; 3]; 6] = [
    [0, 1, 2],
    [0, 2, 1],
    [1, 0, 2],
    [1, 2, 0],
    [2, 0, 1],
    [2, 1, 0],
];

type I3 = [i64; 3];

fn sub(a: I3, b: I3) -> I3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: I3, b: I3) -> I3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn cross(a: I3, b: I3) -> I3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: I3, b: I3) -> i64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The contouring state: vertices created on lattice edges so far and the faces.
struct Contour<'a> {
    grid: &'a SamplingGrid,
    values: &'a [f64],
    edge_vertex: HashMap<u64, u32>,
    vertices: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
}

impl Contour<'_> {
    fn value(&self, c: I3) -> f64 {
        self.values[self.grid.index(c[0] as usize, c[1] as usize, c[2] as usize)]
    }

    /// The vertex on the lattice edge `lo–hi` (`hi − lo ∈ {0,1}³ \ 0`).
    fn vertex(&mut self, lo: I3, hi: I3) -> u32 {
        let d = sub(hi, lo);
        let dir = (d[0] | d[1] << 1 | d[2] << 2) as u64;
        let base = self
            .grid
            .index(lo[0] as usize, lo[1] as usize, lo[2] as usize) as u64;
        let key = base * 8 + dir;
        if let Some(&v) = self.edge_vertex.get(&key) {
            return v;
        }
        let (f0, f1) = (self.value(lo), self.value(hi));
        let t = (f0 / (f0 - f1)).clamp(0.01, 0.99);
        let p = |c: I3| self.grid.point(c[0] as usize, c[1] as usize, c[2] as usize);
        let (p0, p1) = (p(lo), p(hi));
        let v = self.vertices.len() as u32;
        self.vertices.push(p0 + (p1 - p0) * t);
        self.edge_vertex.insert(key, v);
        v
    }

    /// Emits the polygon whose corners lie on the given lattice edges (`lo ≤ hi`), turned
    /// so that its normal points along `outward` (computed on edge midpoints, exactly).
    fn polygon(&mut self, edges: &[(I3, I3)], outward: I3) {
        let mid: Vec<I3> = edges.iter().map(|&(a, b)| add(a, b)).collect();
        let n = cross(sub(mid[1], mid[0]), sub(mid[2], mid[0]));
        let mut ids: Vec<u32> = edges.iter().map(|&(a, b)| self.vertex(a, b)).collect();
        if dot(n, outward) < 0 {
            ids.reverse();
        }
        if ids.len() == 3 {
            self.faces.push([ids[0], ids[1], ids[2]]);
        } else {
            let d = |a: u32, b: u32| (self.vertices[a as usize] - self.vertices[b as usize]).norm();
            if d(ids[0], ids[2]) <= d(ids[1], ids[3]) {
                self.faces.push([ids[0], ids[1], ids[2]]);
                self.faces.push([ids[0], ids[2], ids[3]]);
            } else {
                self.faces.push([ids[0], ids[1], ids[3]]);
                self.faces.push([ids[1], ids[2], ids[3]]);
            }
        }
    }

    /// Contours one tetrahedron given as a Kuhn chain of lattice points (`c[0] ≤ … ≤ c[3]`).
    fn tetrahedron(&mut self, c: [I3; 4]) {
        let inside: Vec<usize> = (0..4).filter(|&i| self.value(c[i]) < 0.0).collect();
        let outside: Vec<usize> = (0..4).filter(|&i| self.value(c[i]) >= 0.0).collect();
        // lattice edge between chain corners, lower corner first
        let edge = |i: usize, j: usize| (c[i.min(j)], c[i.max(j)]);
        let sum = |ids: &[usize]| ids.iter().fold([0; 3], |s, &i| add(s, c[i]));
        let scaled = |a: I3, k: i64| [a[0] * k, a[1] * k, a[2] * k];
        // from the inside corners' centroid towards the outside corners' centroid
        let outward = sub(
            scaled(sum(&outside), inside.len() as i64),
            scaled(sum(&inside), outside.len() as i64),
        );
        match (inside.len(), outside.len()) {
            (1, 3) | (3, 1) => {
                let (single, others) = if inside.len() == 1 {
                    (inside[0], &outside)
                } else {
                    (outside[0], &inside)
                };
                let edges: Vec<_> = others.iter().map(|&o| edge(single, o)).collect();
                self.polygon(&edges, outward);
            }
            (2, 2) => {
                let ([a, b], [p, q]) = ([inside[0], inside[1]], [outside[0], outside[1]]);
                self.polygon(&[edge(a, p), edge(a, q), edge(b, q), edge(b, p)], outward);
            }
            _ => {}
        }
    }
}

/// Contours the zero level set of `values` sampled on `grid` (negative = inside), with
/// faces oriented from inside to outside. Returns vertex positions and faces.
pub(crate) fn marching_tetrahedra(
    grid: &SamplingGrid,
    values: &[f64],
) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let [nx, ny, nz] = grid.dims;
    let mut contour = Contour {
        grid,
        values,
        edge_vertex: HashMap::new(),
        vertices: Vec::new(),
        faces: Vec::new(),
    };
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let base = [i as i64, j as i64, k as i64];
                let corner = |o: [i64; 3]| add(base, o);
                let signs = (0..8)
                    .filter(|&b| contour.value(corner([b & 1, (b >> 1) & 1, (b >> 2) & 1])) < 0.0);
                let n_inside = signs.count();
                if n_inside == 0 || n_inside == 8 {
                    continue;
                }
                for perm in KUHN {
                    let mut chain = [base; 4];
                    for s in 0..3 {
                        chain[s + 1] = chain[s];
                        chain[s + 1][perm[s]] += 1;
                    }
                    contour.tetrahedron(chain);
                }
            }
        }
    }
    (contour.vertices, contour.faces)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::skeleton::Capsule;
    use crate::figure::Bone;
    use bfm_mesh::TriMesh;

    #[test]
    fn capsule_contour_is_an_oriented_sphere() {
        let field = Field::new(
            vec![Capsule {
                bone: Bone::Torso,
                a: Point3::new(0.0, 0.0, 0.0),
                b: Point3::new(0.0, 1.0, 0.0),
                radius: 0.3,
            }],
            0.01,
        );
        let rotation = UnitQuaternion::from_euler_angles(0.3, 0.2, -0.5);
        let grid = SamplingGrid::covering(&field, 0.05, rotation, [0.3, 0.7, 0.1]);
        let (v, f) = marching_tetrahedra(&grid, &grid.sample(&field));
        let mesh = TriMesh::new(v, f).unwrap();
        assert!(crate::check::is_sphere(&mesh.report()));
        // area close to the capsule's 2πrh + 4πr²
        let exact = std::f64::consts::TAU * 0.3 + 4.0 * std::f64::consts::PI * 0.09;
        assert!((mesh.total_area() - exact).abs() / exact < 0.05);
        // outward: the signed enclosed volume is close to the capsule's πr²h + 4/3·πr³
        let volume: f64 = (0..mesh.n_faces())
            .map(|f| {
                let [a, b, c] = mesh.face_points(f);
                a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
            })
            .sum();
        let exact = std::f64::consts::PI * (0.09 + 4.0 / 3.0 * 0.027);
        assert!((volume - exact).abs() / exact < 0.05, "volume {volume}");
    }
}
