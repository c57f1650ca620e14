//! The heat method (Crane, Weischedel & Wardetzky 2013): heat flow for a short time, then the
//! function whose gradient best matches the normalized heat gradient.

use bfm_laplace::{
    cotangent_stiffness, intrinsic_delaunay, is_degenerate_triangle, lumped_mass, Robust,
    RobustCover,
};
use bfm_mesh::{IntrinsicMesh, Point3, TriMesh, VertexAreaKind};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

use bfm_mesh::Components;

use crate::components::shift_to_zero;
use crate::error::GeodesicError;
use crate::layout::{dot, layout_triangle, sub, P2};
use crate::solver::{check_index_range, check_output, check_scale, DistanceSolver};
use crate::source::{for_each_seed, Seed, Source};

/// Regularization of the Poisson system `W + ε M`, relative to `tr W / tr M`: it only fixes
/// the additive constant (removed afterwards) and perturbs the rest by about this factor times
/// `(h / diameter)²`.
const POISSON_REGULARIZATION: f64 = 1e-10;

/// Options of [`HeatMethod`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatOptions {
    /// The heat time is `time_factor · h²`, `h` the mean edge length (the paper's `m`; 1 is
    /// its recommendation; larger values smooth more).
    pub time_factor: f64,
    /// The lumped mass used in the heat flow.
    pub areas: VertexAreaKind,
}

impl Default for HeatOptions {
    fn default() -> Self {
        Self {
            time_factor: 1.0,
            areas: VertexAreaKind::Barycentric,
        }
    }
}

/// Heat-method distance solver on the intrinsic Delaunay triangulation of the mesh (or on
/// the intrinsic triangulation of a point cloud's Laplacian,
/// [`HeatMethod::from_point_cloud`]), with both systems prefactored (sparse Cholesky, one
/// shared symbolic analysis), so each solve costs two triangular solve pairs plus one pass
/// over the faces.
///
/// Initial distances other than zero are not supported (the heat method has no notion of
/// them) and give [`GeodesicError::Unsupported`]. Results are smoothed distances: expect a
/// few percent of bias, largest near the sources and cut locus.
#[derive(Debug)]
pub struct HeatMethod {
    mesh: IntrinsicMesh,
    time: f64,
    symbolic: SymbolicCholesky<usize>,
    heat_factor: Vec<f64>,
    poisson_factor: Vec<f64>,
    /// Faces of the intrinsic Delaunay triangulation the operators live on.
    operator_faces: Vec<[u32; 3]>,
    /// Per face of `operator_faces`: its area and the gradients of the three hat functions in the face's layout
    /// frame; `None` for degenerate faces (left out as in the stiffness matrix).
    gradients: Vec<Option<(f64, [P2; 3])>>,
    components: Components,
    solve_scratch: StackReq,
}

/// Per-thread buffers of a [`HeatMethod`] solve.
pub struct HeatWorkspace {
    heat: Vec<f64>,
    seeds: Vec<Seed>,
    reached: Vec<bool>,
    stack: MemBuffer,
}

impl std::fmt::Debug for HeatWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeatWorkspace")
            .field("n_vertices", &self.heat.len())
            .finish_non_exhaustive()
    }
}

impl HeatMethod {
    /// A solver with default options for the intrinsic mesh `mesh`.
    pub fn new(mesh: &IntrinsicMesh) -> Result<Self, GeodesicError> {
        Self::with_options(mesh, HeatOptions::default())
    }

    /// A solver with default options for the edge lengths of `mesh`.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Self::new(&mesh.intrinsic())
    }

    /// A solver with the given options; factorizes both systems.
    pub fn with_options(mesh: &IntrinsicMesh, options: HeatOptions) -> Result<Self, GeodesicError> {
        check_index_range("heat method", mesh)?;
        check_scale("heat method", mesh)?;
        check_time_factor(options.time_factor)?;
        // the intrinsic Delaunay triangulation has the same vertices and non-negative
        // cotangent weights, which keeps the heat flow free of sign oscillations on meshes
        // with obtuse triangles (as potpourri3d's `use_robust`)
        let delaunay = intrinsic_delaunay(mesh).map_err(invalid)?;
        Self::on_operator_mesh(mesh, &delaunay.mesh, 1.0, mean_edge_length(mesh), options)
    }

    /// A solver on the intrinsic triangulation of a robust Laplacian (the heat method with
    /// [`RobustCover::operator`]): every operator — heat flow, gradients, divergence,
    /// Poisson — lives on `cover.mesh` with every face weighted by `cover.weight`, and the
    /// heat time is `time_factor · h²` with `h` the mean edge length of the cover. Sources
    /// inside faces ([`Source::in_face`]) refer to the faces of `cover.mesh`.
    pub fn from_cover(cover: &RobustCover, options: HeatOptions) -> Result<Self, GeodesicError> {
        let mesh = &cover.mesh;
        check_index_range("heat method", mesh)?;
        check_scale("heat method", mesh)?;
        check_time_factor(options.time_factor)?;
        if !(cover.weight.is_finite() && cover.weight > 0.0) {
            return Err(invalid(format!(
                "face weight {} must be positive",
                cover.weight
            )));
        }
        Self::on_operator_mesh(mesh, mesh, cover.weight, mean_edge_length(mesh), options)
    }

    /// A solver for the point cloud `points`: the heat method on the intrinsic
    /// triangulation of its Laplacian ([`Robust::point_cloud_cover`] with `n_neighbors`
    /// neighbours, usually [`bfm_laplace::DEFAULT_NEIGHBORS`], mass `options.areas`;
    /// [`HeatMethod::from_cover`]), one distance per point. With vertex sources the
    /// distances are invariant under rigid motions and permutations of the points (up to
    /// rounding, for clouds without ties between neighbour distances) and scale with the
    /// cloud.
    ///
    /// Errors: [`GeodesicError::PointCloud`] for a cloud the Laplacian refuses (fewer than 3
    /// points, a non-finite coordinate, duplicate points, `n_neighbors` not in
    /// `2..points.len()`, collinear points; see [`Robust::assemble_point_cloud`]).
    ///
    /// ```
    /// use bfm_geodesic::{DistanceSolver, HeatMethod, HeatOptions, Source};
    ///
    /// let points = bfm_shapes::fibonacci_sphere(2000);
    /// let heat = HeatMethod::from_point_cloud(&points, 30, HeatOptions::default())?;
    /// let d = heat.distances(&[Source::vertex(0)])?;
    /// // The points farthest from point 0 (the north pole) are near the south pole, at π.
    /// let far = d.iter().cloned().fold(0.0, f64::max);
    /// assert!((far - std::f64::consts::PI).abs() < 0.05 * std::f64::consts::PI);
    /// # Ok::<(), bfm_geodesic::GeodesicError>(())
    /// ```
    pub fn from_point_cloud(
        points: &[Point3<f64>],
        n_neighbors: usize,
        options: HeatOptions,
    ) -> Result<Self, GeodesicError> {
        let robust = Robust {
            areas: options.areas,
            ..Robust::default()
        };
        let cover = robust
            .point_cloud_cover(points, n_neighbors)
            .map_err(GeodesicError::PointCloud)?;
        Self::from_cover(&cover, options)
    }

    /// Factorizes both systems on `operator_mesh` (over the vertices of `mesh`, which the
    /// sources refer to), every face's stiffness, mass and area multiplied by `weight`, heat
    /// time `time_factor · h²`.
    fn on_operator_mesh(
        mesh: &IntrinsicMesh,
        operator_mesh: &IntrinsicMesh,
        weight: f64,
        h: f64,
        options: HeatOptions,
    ) -> Result<Self, GeodesicError> {
        let n = mesh.n_vertices();
        let mass: Vec<f64> = lumped_mass(operator_mesh, options.areas)
            .map_err(invalid)?
            .into_iter()
            .map(|m| weight * m)
            .collect();
        let mut stiffness = cotangent_stiffness(operator_mesh);
        stiffness.values_mut().iter_mut().for_each(|w| *w *= weight);
        let time = options.time_factor * h * h;
        let trace_w: f64 = stiffness
            .triplet_iter()
            .filter(|(i, j, _)| i == j)
            .map(|(_, _, w)| w)
            .sum();
        let trace_m: f64 = mass.iter().sum();
        let eps = POISSON_REGULARIZATION * trace_w / trace_m;

        let lower = |mass_scale: f64, stiffness_scale: f64| -> Result<_, GeodesicError> {
            let mut triplets = Vec::with_capacity(stiffness.nnz() / 2 + n);
            for (i, j, &w) in stiffness.triplet_iter() {
                if i >= j {
                    let m = if i == j { mass[i] } else { 0.0 };
                    triplets.push(Triplet::new(i, j, mass_scale * m + stiffness_scale * w));
                }
            }
            SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
                .map_err(|e| invalid(format!("{e:?}")))
        };
        let heat = lower(1.0, time)?;
        let poisson = lower(eps, 1.0)?;
        let symbolic = factorize_symbolic_cholesky(
            heat.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| invalid(format!("{e:?}")))?;
        let factor = |a: &SparseColMat<usize, f64>, system| {
            let mut values = vec![0.0; symbolic.len_val()];
            let scratch =
                symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
            symbolic
                .factorize_numeric_llt(
                    &mut values,
                    a.as_ref(),
                    Side::Lower,
                    Default::default(),
                    Par::Seq,
                    MemStack::new(&mut MemBuffer::new(scratch)),
                    Default::default(),
                )
                .map_err(|e| GeodesicError::Factorization {
                    system,
                    reason: format!("{e:?}"),
                })?;
            Ok::<_, GeodesicError>(values)
        };
        let heat_factor = factor(&heat, "heat flow")?;
        let poisson_factor = factor(&poisson, "Poisson")?;
        let gradients = operator_mesh
            .lengths()
            .iter()
            .map(|&l| {
                if is_degenerate_triangle(l) {
                    return None;
                }
                layout_triangle(l)
                    .map(hat_gradients)
                    .map(|(a, g)| (weight * a, g))
            })
            .collect();
        let solve_scratch = symbolic.solve_in_place_scratch::<f64>(1, Par::Seq);
        Ok(Self {
            mesh: mesh.clone(),
            operator_faces: operator_mesh.faces().to_vec(),
            time,
            symbolic,
            heat_factor,
            poisson_factor,
            gradients,
            components: mesh.components(),
            solve_scratch,
        })
    }

    /// The heat time `t` used.
    pub fn time(&self) -> f64 {
        self.time
    }

    fn solve_system(&self, factor: &[f64], x: &mut [f64], stack: &mut MemBuffer) {
        let n = x.len();
        LltRef::new(&self.symbolic, factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, 1),
            Par::Seq,
            MemStack::new(stack),
        );
    }
}

/// Area and gradients of the hat functions of a counter-clockwise layout `p`: the gradient of
/// corner `i`'s hat function is the edge opposite `i` rotated a quarter turn inwards, over
/// twice the area.
fn hat_gradients(p: [P2; 3]) -> (f64, [P2; 3]) {
    let e1 = sub(p[1], p[0]);
    let e2 = sub(p[2], p[0]);
    let twice_area = e1[0] * e2[1] - e1[1] * e2[0];
    let g = std::array::from_fn(|i| {
        let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
        [-e[1] / twice_area, e[0] / twice_area]
    });
    (0.5 * twice_area, g)
}

/// [`GeodesicError::InvalidMesh`] of the heat method for `reason`.
fn invalid(reason: impl std::fmt::Display) -> GeodesicError {
    GeodesicError::InvalidMesh {
        solver: "heat method",
        reason: reason.to_string(),
    }
}

fn check_time_factor(time_factor: f64) -> Result<(), GeodesicError> {
    if time_factor.is_finite() && time_factor > 0.0 {
        Ok(())
    } else {
        Err(invalid(format!(
            "time factor {time_factor} must be positive"
        )))
    }
}

fn mean_edge_length(mesh: &IntrinsicMesh) -> f64 {
    let total: f64 = mesh.lengths().iter().flatten().sum();
    total / (3 * mesh.lengths().len()) as f64
}

impl DistanceSolver for HeatMethod {
    type Workspace = HeatWorkspace;

    fn name(&self) -> &'static str {
        "heat"
    }

    fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    fn workspace(&self) -> HeatWorkspace {
        HeatWorkspace {
            heat: vec![0.0; self.n_vertices()],
            seeds: Vec::new(),
            reached: vec![false; self.components.count()],
            stack: MemBuffer::new(self.solve_scratch),
        }
    }

    fn solve_into(
        &self,
        ws: &mut HeatWorkspace,
        sources: &[Source],
        out: &mut [f64],
    ) -> Result<(), GeodesicError> {
        check_output(out, self.n_vertices())?;
        if sources.iter().any(|s| s.initial_distance != 0.0) {
            return Err(GeodesicError::Unsupported {
                solver: "the heat method",
                what: "non-zero initial distances",
            });
        }
        ws.seeds.clear();
        for_each_seed(&self.mesh, sources, |s| ws.seeds.push(s))?;

        // 1. heat flow (M + tW) u = δ
        let u = &mut ws.heat;
        u.fill(0.0);
        for seed in &ws.seeds {
            match *seed {
                Seed::Vertex(v, _) => u[v as usize] += 1.0,
                Seed::Face { vertices, bary, .. } => {
                    for (v, b) in vertices.iter().zip(bary) {
                        u[*v as usize] += b;
                    }
                }
            }
        }
        self.solve_system(&self.heat_factor, u, &mut ws.stack);

        // 2. X = −∇u/|∇u| per face; 3. its integrated divergence b_i = Σ_f A_f ∇φ_i·X_f
        out.fill(0.0);
        for (face, grad) in self.operator_faces.iter().zip(&self.gradients) {
            let Some((area, g)) = grad else { continue };
            let mut gu = [0.0; 2];
            for (k, &v) in face.iter().enumerate() {
                gu[0] += u[v as usize] * g[k][0];
                gu[1] += u[v as usize] * g[k][1];
            }
            let len = gu[0].hypot(gu[1]);
            if !(len > 0.0 && len.is_finite()) {
                continue;
            }
            let x = [-gu[0] / len, -gu[1] / len];
            for (k, &v) in face.iter().enumerate() {
                out[v as usize] += area * dot(g[k], x);
            }
        }

        // 4. Poisson (W + εM) φ = b
        self.solve_system(&self.poisson_factor, out, &mut ws.stack);

        // 5. shift each reached component so that its smallest value is zero
        ws.reached.fill(false);
        for seed in &ws.seeds {
            let v = seed.vertices().next().map_or(0, |(v, _)| v);
            ws.reached[self.components.label(v as usize)] = true;
        }
        shift_to_zero(&self.components, out, &ws.reached);
        Ok(())
    }
}
