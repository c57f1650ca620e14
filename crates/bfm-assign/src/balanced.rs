//! Balanced point-map recovery (BFM): a pair of point maps, each close to the functional
//! map, penalized for not being mutual inverses. See docs/algorithm.md for the derivation.

use bfm_mesh::PointMap;
use ndarray::{s, Array2, ArrayView2, Axis};
use ndarray_linalg::SVD;

use crate::error::AssignError;
use crate::recovery::{target_embedding, PointMapRecovery};
use crate::search::{nearest_rows, Search};

/// Balanced recovery. With `P: N → M`, `Q: M → N` (as point maps) it minimizes
///
/// `E(P, Q) = Σ_i ‖(Φ_M Cᵀ)[P(i)] − Φ_N[i]‖² + Σ_j ‖(Φ_N C_Qᵀ)[Q(j)] − Φ_M[j]‖²
///          + β (Σ_i ‖Φ_N[Q(P(i))] − Φ_N[i]‖² + Σ_j ‖Φ_M[P(Q(j))] − Φ_M[j]‖²)`,
///
/// i.e. `‖PΦ_M Cᵀ − Φ_N‖² + ‖QΦ_N C_Qᵀ − Φ_M‖² + β(‖PQΦ_N − Φ_N‖² + ‖QPΦ_M − Φ_M‖²)` with
/// `P`, `Q` as pull-back matrices and `C_Q` the reverse functional map ([`ReverseMap`]:
/// `Cᵀ` by default, `C⁺` as the paper writes it) — the paper's energy with each fit term in
/// the orientation of the nearest-neighbour step ([`crate::NearestNeighbor`]; both equal
/// the paper's `‖PΦ_M − Φ_N C‖² + ‖QΦ_N − Φ_M C⁺‖²` for orthogonal `C`) — by exact block-coordinate descent from the two
/// plain nearest-neighbour maps: with `Q` fixed, `E` separates over the vertices `i` of N
/// and each `P(i)` is an exact nearest neighbour in a stacked embedding (then the same for
/// `Q`), until no point changes or `max_iterations` rounds. `E` never increases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balanced {
    /// Weight `β ≥ 0` of the inverse-consistency terms (`β = 0`: plain nearest neighbour).
    pub beta: f64,
    /// Bound on the alternating rounds (one round updates `P` then `Q`).
    pub max_iterations: usize,
    /// Singular values of `C` below `rcond · σ_max` are dropped from `C⁺`
    /// ([`ReverseMap::PseudoInverse`] only).
    pub rcond: f64,
    /// Search strategy of the nearest-neighbour steps.
    pub search: Search,
    /// The functional map of `Q` (N → M on functions) used in its fit term.
    pub reverse: ReverseMap,
}

/// The functional map `C_Q` (coefficients on N to coefficients on M) that `Q`'s fit term
/// `‖QΦ_N C_Qᵀ − Φ_M‖²` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReverseMap {
    /// `C_Q = C⁺`, the Moore–Penrose pseudo-inverse (the paper's choice). A least-squares
    /// `C` has small singular values in its high frequencies, which `C⁺` amplifies: on
    /// TOSCA cats with the ground-truth `C` it makes `Q`, and through the cycle terms `P`,
    /// worse than nearest neighbour (docs/algorithm.md).
    PseudoInverse,
    /// `C_Q = Cᵀ`, the inverse of an orthogonal `C` (area-preserving maps between
    /// orthonormal bases) without the amplification: the default.
    Transpose,
}

impl Default for Balanced {
    fn default() -> Self {
        Self {
            beta: 1.0,
            max_iterations: 30,
            rcond: 1e-10,
            search: Search::Auto,
            reverse: ReverseMap::Transpose,
        }
    }
}

/// Result of [`Balanced::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct BalancedMaps {
    /// `P: N → M` (one entry per vertex of N).
    pub p: PointMap,
    /// `Q: M → N` (one entry per vertex of M).
    pub q: PointMap,
    /// `E(P, Q)` after initialization and after every round.
    pub energies: Vec<f64>,
    /// Whether a round changed no point (rather than hitting the iteration bound).
    pub converged: bool,
}

/// One side of the problem, for the map from a source shape to a target shape: the target
/// embedding compared with the queries in the fit term (`fit`: `Φ_M Cᵀ` for `P`), the
/// queries (`queries`: the source's own basis `Φ_N`), and the target's basis (`cycle`:
/// `Φ_M`), in which the other map's cycle term is measured.
struct Side<'a> {
    fit: ArrayView2<'a, f64>,
    queries: ArrayView2<'a, f64>,
    cycle: ArrayView2<'a, f64>,
}

impl Balanced {
    /// Both maps, with the energy trace.
    pub fn solve(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<BalancedMaps, AssignError> {
        if !(self.beta.is_finite() && self.beta >= 0.0) {
            return Err(AssignError::InvalidParameter(format!(
                "beta = {}",
                self.beta
            )));
        }
        if !(self.rcond.is_finite() && self.rcond >= 0.0) {
            return Err(AssignError::InvalidParameter(format!(
                "rcond = {}",
                self.rcond
            )));
        }
        let fit_p = target_embedding(phi_m, phi_n, c)?;
        let fit_q = match self.reverse {
            ReverseMap::PseudoInverse => phi_n.dot(&pseudo_inverse(c, self.rcond)?.t()),
            ReverseMap::Transpose => phi_n.dot(&c),
        };
        let side_p = Side {
            fit: fit_p.view(),
            queries: phi_n,
            cycle: phi_m,
        };
        let side_q = Side {
            fit: fit_q.view(),
            queries: phi_m,
            cycle: phi_n,
        };
        let mut p = nearest_rows(side_p.fit, phi_n, self.search);
        let mut q = nearest_rows(side_q.fit, phi_m, self.search);
        let mut energies = vec![energy(&side_p, &side_q, &p, &q, self.beta)];
        let mut converged = self.beta == 0.0;
        for _ in 0..self.max_iterations {
            if converged {
                break;
            }
            let new_p = self.step(&side_p, &q);
            let changed_p = new_p != p;
            p = new_p;
            let new_q = self.step(&side_q, &p);
            let changed_q = new_q != q;
            q = new_q;
            energies.push(energy(&side_p, &side_q, &p, &q, self.beta));
            converged = !changed_p && !changed_q;
        }
        Ok(BalancedMaps {
            p: PointMap::from_indices(p, phi_m.nrows())?,
            q: PointMap::from_indices(q, phi_n.nrows())?,
            energies,
            converged,
        })
    }

    /// The exact update of the map of `side` (vertex `i` of the source → vertex `v` of the
    /// target) with the reverse map `back` (target → source) fixed. With `F` the fit
    /// embedding, `a_i` the query, `T` the target's basis, `O` the source's basis (= the
    /// queries) and the preimage `R_i = back⁻¹(i)` (size `r_i`, `T`-sum `s_i`):
    /// `cost(v) = ‖F[v] − a_i‖² + β ‖O[back(v)] − O[i]‖² + β Σ_{j∈R_i} ‖T[v] − T[j]‖²
    ///          = ‖F[v] − a_i‖² + β r_i ‖T[v] − s_i/r_i‖² + β ‖O[back(v)] − O[i]‖² + const`,
    /// a nearest-neighbour problem in the stacked embedding
    /// `[F[v], √(β r) T[v], √β O[back(v)]]`, solved exactly for each distinct preimage size.
    fn step(&self, side: &Side<'_>, back: &[usize]) -> Vec<usize> {
        let n_source = side.queries.nrows();
        let (k_f, k_t, k_o) = (side.fit.ncols(), side.cycle.ncols(), side.queries.ncols());
        let mut counts = vec![0usize; n_source];
        let mut sums = Array2::<f64>::zeros((n_source, k_t));
        for (j, &i) in back.iter().enumerate() {
            counts[i] += 1;
            sums.row_mut(i).scaled_add(1.0, &side.cycle.row(j));
        }
        let mut sizes = counts.clone();
        sizes.sort_unstable();
        sizes.dedup();
        let sqrt_beta = self.beta.sqrt();
        let back_own = side.queries.select(Axis(0), back);
        let mut result = vec![0usize; n_source];
        for &r in &sizes {
            let members: Vec<usize> = (0..n_source).filter(|&i| counts[i] == r).collect();
            let w = (self.beta * r as f64).sqrt();
            let mut targets = Array2::<f64>::zeros((side.fit.nrows(), k_f + k_t + k_o));
            targets.slice_mut(s![.., ..k_f]).assign(&side.fit);
            targets
                .slice_mut(s![.., k_f..k_f + k_t])
                .assign(&(&side.cycle * w));
            targets
                .slice_mut(s![.., k_f + k_t..])
                .assign(&(&back_own * sqrt_beta));
            let mut queries = Array2::<f64>::zeros((members.len(), k_f + k_t + k_o));
            for (row, &i) in members.iter().enumerate() {
                let mut dst = queries.row_mut(row);
                dst.slice_mut(s![..k_f]).assign(&side.queries.row(i));
                if r > 0 {
                    for k in 0..k_t {
                        dst[k_f + k] = w * sums[[i, k]] / r as f64;
                    }
                }
                for k in 0..k_o {
                    dst[k_f + k_t + k] = sqrt_beta * side.queries[[i, k]];
                }
            }
            let found = nearest_rows(targets.view(), queries.view(), self.search);
            for (&i, v) in members.iter().zip(found) {
                result[i] = v;
            }
        }
        result
    }
}

fn squared(a: ndarray::ArrayView1<'_, f64>, b: ndarray::ArrayView1<'_, f64>) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// `E(P, Q)` of [`Balanced`].
fn energy(side_p: &Side<'_>, side_q: &Side<'_>, p: &[usize], q: &[usize], beta: f64) -> f64 {
    let fit = |side: &Side<'_>, map: &[usize]| -> f64 {
        map.iter()
            .enumerate()
            .map(|(i, &v)| squared(side.fit.row(v), side.queries.row(i)))
            .sum()
    };
    // The cycle through the other map, measured in the source's own basis.
    let cycle = |side: &Side<'_>, map: &[usize], back: &[usize]| -> f64 {
        map.iter()
            .enumerate()
            .map(|(i, &v)| squared(side.queries.row(back[v]), side.queries.row(i)))
            .sum()
    };
    fit(side_p, p) + fit(side_q, q) + beta * (cycle(side_p, p, q) + cycle(side_q, q, p))
}

/// Moore–Penrose pseudo-inverse by SVD, dropping singular values below `rcond · σ_max`.
fn pseudo_inverse(c: ArrayView2<'_, f64>, rcond: f64) -> Result<Array2<f64>, AssignError> {
    let (u, s, vt) = c
        .to_owned()
        .svd(true, true)
        .map_err(|e| AssignError::InvalidParameter(format!("SVD of C failed: {e}")))?;
    let (u, vt) = (u.expect("requested U"), vt.expect("requested Vᵀ"));
    let cutoff = rcond * s.iter().fold(0.0f64, |m, &v| m.max(v));
    let mut pinv = Array2::<f64>::zeros((c.ncols(), c.nrows()));
    for (r, &sigma) in s.iter().enumerate() {
        if sigma > cutoff && sigma > 0.0 {
            let v = vt.row(r);
            let ur = u.column(r);
            for a in 0..c.ncols() {
                for b in 0..c.nrows() {
                    pinv[[a, b]] += v[a] * ur[b] / sigma;
                }
            }
        }
    }
    Ok(pinv)
}

impl PointMapRecovery for Balanced {
    fn name(&self) -> &'static str {
        "balanced"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        Ok(self.solve(phi_m, phi_n, c)?.p)
    }
}
