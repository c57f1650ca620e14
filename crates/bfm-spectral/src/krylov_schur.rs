//! Block Krylov–Schur (thick-restart block Lanczos) with locking, on the shift-inverted
//! operator `OP = (W − σM)⁻¹ M`, self-adjoint in the M-inner product.
//!
//! With the Krylov basis `V` (n × j, M-orthonormal), the Rayleigh quotient `H` and the next
//! block `F`, the relation `OP V = V H + F R Eᵀ` holds, where `R` (b × b) couples only the
//! last block. The Ritz pairs `(θ, V y)` of H have OP-residual `F R y_last`; the largest θ are
//! the wanted smallest `λ = σ + 1/θ`.
//!
//! - **H is kept structured**, as ARPACK keeps its tridiagonal matrix: each block column gets
//!   the computed diagonal block `V_jᵀ M OP V_j`, the transposed coupling `Rᵀ` of the previous
//!   step above it and, after a restart, the couplings `(R Y_last)ᵀ` of the kept Ritz
//!   vectors. The other computed projections (zero in exact arithmetic) only orthogonalize.
//!   Recording them would add the rounding of OP, which is relative to its largest
//!   eigenvalue `1/(λ₀ − σ)`, to every entry and stall the small θ.
//! - **Converged pairs are locked**: at a restart they stay in the leading columns of V (new
//!   vectors are still orthogonalized against them) but leave H, so the projected
//!   eigenproblem only holds the active part and its rounding is relative to the active θ.
//! - **Convergence** is judged on the original problem: `‖W φ − λ M φ‖_{D⁻¹} ≤ tol · (λ − σ)`
//!   for `‖φ‖_M = 1`, `D = diag M` (see [`ShiftInvert::residual_gram`]).

use faer::{Mat, Par, Side};
use std::time::Instant;

use crate::error::SpectralError;
use crate::orthogonalize::{m_norms, orthonormalize_block, project_out, rotate_in_place};
use crate::shift_invert::ShiftInvert;
use crate::stats::SolveStats;

/// One run of the iteration: `k` wanted pairs, blocks of `b`, Krylov dimension `m`.
pub(crate) struct KrylovSchur<'a> {
    pub(crate) op: &'a ShiftInvert<'a>,
    pub(crate) n: usize,
    pub(crate) b: usize,
    pub(crate) m: usize,
    pub(crate) k: usize,
    pub(crate) tolerance: f64,
    pub(crate) max_restarts: usize,
    pub(crate) seed: u64,
    pub(crate) par: Par,
}

/// A Ritz pair in the merged, θ-descending list of locked and active pairs.
#[derive(Clone, Copy)]
enum Pair {
    /// Basis column `c` (locked).
    Locked(usize),
    /// Column `i` of the active eigenvector matrix Y.
    Active(usize),
}

impl KrylovSchur<'_> {
    /// Runs the iteration to convergence. Returns the basis matrix itself (no copy); its
    /// first k columns are the converged Ritz vectors of the k largest θ, in no particular
    /// order (the final Rayleigh–Ritz sorts them).
    pub(crate) fn run(&self, stats: &mut SolveStats) -> Result<Mat<f64>, SpectralError> {
        let (n, b, m, k) = (self.n, self.b, self.m, self.k);
        let mass = self.op.mass();
        let par = self.par;
        let mut rng = SplitMix64(self.seed);
        // Columns 0..l: locked Ritz vectors; l..j: the active basis; j..j+b: the next block F.
        let mut v = Mat::<f64>::zeros(n, m + b);
        // The active Rayleigh quotient lives in rows/columns l..j (upper triangle read).
        let mut h = Mat::<f64>::zeros(m, m);
        // H[l..j, j..j + b] as the relation prescribes it for the next block column.
        let mut incoming = Mat::<f64>::zeros(m, b);
        let mut z = Mat::<f64>::zeros(n, b);
        let mut mz = Mat::<f64>::zeros(n, b);
        let mut coupling = Mat::<f64>::zeros(b, b);
        let mut locked_thetas: Vec<f64> = Vec::new();

        for c in 0..b {
            z.col_as_slice_mut(c)
                .iter_mut()
                .for_each(|x| *x = rng.next_signed());
        }
        let start_norms = m_norms(mass, &z, &mut mz);
        orthonormalize_block(mass, &mut v, 0, &z, &start_norms, &mut rng, par);

        let mut j = 0;
        let mut restarts = 0;
        let mut fresh = true;
        loop {
            let l = locked_thetas.len();
            while j + b <= m {
                SolveStats::time(&mut stats.apply, || self.op.apply(&v, j..j + b, z.as_mut()));
                let ortho_start = Instant::now();
                let before = m_norms(mass, &z, &mut mz);
                // Exact-arithmetic couplings: the previous block, or all kept Ritz vectors
                // right after a restart.
                let local = if fresh { l } else { j - b };
                fresh = false;
                let (coeffs, passes) = project_out(
                    mass,
                    v.as_ref().subcols(0, j + b),
                    local,
                    &mut z,
                    &mut mz,
                    par,
                );
                h.as_mut()
                    .submatrix_mut(l, j, j - l, b)
                    .copy_from(incoming.as_ref().subrows(l, j - l));
                h.as_mut()
                    .submatrix_mut(j, j, b, b)
                    .copy_from(coeffs.as_ref().subrows(j, b));
                coupling = orthonormalize_block(mass, &mut v, j + b, &z, &before, &mut rng, par);
                incoming.fill(0.0);
                incoming
                    .as_mut()
                    .subrows_mut(j, b)
                    .copy_from(coupling.transpose());
                stats.orthogonalize += ortho_start.elapsed();
                stats.block_steps += 1;
                stats.projection_passes += passes;
                j += b;
            }

            let rr_start = Instant::now();
            let a = j - l;
            let eig = h
                .as_ref()
                .submatrix(l, l, a, a)
                .self_adjoint_eigen(Side::Upper)
                .map_err(|e| SpectralError::Dense(format!("projected eigenproblem: {e:?}")))?;
            // descending θ: column a-1-i of U
            let thetas: Vec<f64> = eig.S().column_vector().iter().rev().copied().collect();
            let y = Mat::<f64>::from_fn(a, a, |r, c| eig.U()[(r, a - 1 - c)]);
            // s_i = R y_last,i: the coupling of active Ritz vector i to F.
            let s = Mat::<f64>::from_fn(b, a, |r, i| {
                (0..b).map(|c| coupling[(r, c)] * y[(a - b + c, i)]).sum()
            });
            let gram = self.op.residual_gram(&v, j..j + b);
            let converged_active = |i: usize| {
                let residual = (0..b)
                    .flat_map(|r| (0..b).map(move |c| (r, c)))
                    .map(|(r, c)| s[(r, i)] * gram[(r, c)] * s[(c, i)])
                    .sum::<f64>();
                thetas[i] > 0.0 && residual.max(0.0).sqrt() <= self.tolerance
            };
            let merged = merge(&locked_thetas, &thetas);
            let converged = merged
                .iter()
                .take_while(|&&p| match p {
                    Pair::Locked(_) => true,
                    Pair::Active(i) => converged_active(i),
                })
                .count();
            // The active pairs among the converged prefix are the leading active ones.
            let newly = merged[..converged]
                .iter()
                .filter(|p| matches!(p, Pair::Active(_)))
                .count();
            stats.rayleigh_ritz += rr_start.elapsed();
            stats.rounds.push((j, converged));

            if converged >= k {
                SolveStats::time(&mut stats.rotate, || {
                    rotate_in_place(&mut v, l..j, y.as_ref().subcols(0, newly), par)
                });
                let mut columns: Vec<usize> = merged[..k]
                    .iter()
                    .map(|&p| match p {
                        Pair::Locked(c) => c,
                        Pair::Active(i) => l + i,
                    })
                    .collect();
                columns.sort_unstable();
                // Ascending sources, each at or after its destination: a forward copy never
                // overwrites a column still to be read.
                for (t, &c) in columns.iter().enumerate() {
                    if c != t {
                        let column = v.col_as_slice(c).to_vec();
                        v.col_as_slice_mut(t).copy_from_slice(&column);
                    }
                }
                return Ok(v);
            }
            if restarts == self.max_restarts || thetas.iter().any(|t| !t.is_finite()) {
                return Err(SpectralError::NoConvergence {
                    converged,
                    wanted: k,
                    restarts,
                });
            }
            restarts += 1;
            // Lock what converged, leaving room for at least one more block step.
            let newly = newly.min((m - b).saturating_sub(l + b));
            let p = (converged + (j - converged) / 2)
                .max(k)
                .max(l + newly)
                .min(m - b);
            let keep = p - l;
            SolveStats::time(&mut stats.rotate, || {
                rotate_in_place(&mut v, l..j, y.as_ref().subcols(0, keep), par)
            });
            for c in 0..b {
                let next = v.col_as_slice(j + c).to_vec();
                v.col_as_slice_mut(p + c).copy_from_slice(&next);
            }
            locked_thetas.extend_from_slice(&thetas[..newly]);
            h.fill(0.0);
            incoming.fill(0.0);
            for i in newly..keep {
                h[(l + i, l + i)] = thetas[i];
                for r in 0..b {
                    incoming[(l + i, r)] = s[(r, i)];
                }
            }
            j = p;
            fresh = true;
        }
    }
}

/// Locked and active pairs in one θ-descending list (each input is descending within
/// itself only for the active part; locked θ are sorted here).
fn merge(locked: &[f64], active: &[f64]) -> Vec<Pair> {
    let mut all: Vec<(f64, Pair)> = locked
        .iter()
        .enumerate()
        .map(|(c, &t)| (t, Pair::Locked(c)))
        .chain(
            active
                .iter()
                .enumerate()
                .map(|(i, &t)| (t, Pair::Active(i))),
        )
        .collect();
    // Stable: equal θ keep locked first and the active order.
    all.sort_by(|x, y| y.0.total_cmp(&x.0));
    all.into_iter().map(|(_, p)| p).collect()
}

/// A tiny deterministic generator for start vectors (SplitMix64).
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    /// Uniform in `[-1, 1)`.
    pub(crate) fn next_signed(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^= x >> 31;
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
