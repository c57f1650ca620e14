//! [`ShiftInvertLanczos`]: the solver's parameters and its pipeline — shift, sparse
//! Cholesky of `W − σM`, block Krylov–Schur iteration on `OP = (W − σM)⁻¹ M`
//! (module `krylov_schur`), and a final refinement step (module `refine`).

use bfm_laplace::LaplaceOperator;
use faer::Par;
use std::time::Instant;

use crate::basis::SpectralBasis;
use crate::dense::DenseSolver;
use crate::error::SpectralError;
use crate::factor::ShiftedCholesky;
use crate::krylov_schur::KrylovSchur;
use crate::mass::mass_trace;
use crate::refine::refine;
use crate::shift_invert::ShiftInvert;
use crate::solver::{validate, Eigensolver};
use crate::stats::SolveStats;

/// Where the shift σ of `W − σM` sits (it must be below the spectrum, i.e. negative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shift {
    /// `σ = −r · trace(W) / (n · trace(M))`. For a surface Laplacian `trace(W)/n` is the mean
    /// cotangent-weight sum (≈ 3.5 on good meshes) and `trace(M)` the area, so σ scales like
    /// the low spectrum (`∝ 1/area`) and `r = 0.01` puts it at ~1/700 of the sphere's first
    /// nonzero eigenvalue — the relative position of pyFM's σ = −0.01 on unit-area shapes.
    Relative(f64),
    /// A fixed σ (must be negative), e.g. −0.01 to reproduce pyFM.
    Absolute(f64),
}

impl Default for Shift {
    fn default() -> Self {
        Shift::Relative(0.01)
    }
}

/// The default eigensolver: shift-invert block Krylov–Schur Lanczos over a sparse Cholesky
/// factorization of `W − σM` (faer, AMD ordering), with locking of converged pairs and a
/// final refinement (one shift-inverted step on the converged vectors and Rayleigh–Ritz
/// with W and M). See `docs/spectral.md` for the design and measurements.
///
/// Deterministic: the start block comes from a fixed-seed generator, so the same input gives
/// the same basis run to run. Problems too small for a Krylov space of dimension
/// `krylov_dim + block_size` are handed to [`DenseSolver`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftInvertLanczos {
    /// The shift σ.
    pub shift: Shift,
    /// Vectors per Lanczos block (1 = classical thick-restart Lanczos).
    pub block_size: usize,
    /// Maximal Krylov dimension before a restart; `None` picks `2k + 2·block_size`.
    pub krylov_dim: Option<usize>,
    /// Convergence of the Krylov iteration: a Ritz pair `(λ, φ)`, `‖φ‖_M = 1`, is accepted
    /// when its estimated residual `‖W φ − λ M φ‖_{D⁻¹}` (D = diag M) is at most
    /// `tolerance · (λ − σ)`. The final refinement step then typically lowers the residual
    /// by two to three orders of magnitude (to ≈ 1e-13 on meshes up to 80k vertices).
    pub tolerance: f64,
    /// Restart budget before [`SpectralError::NoConvergence`].
    pub max_restarts: usize,
    /// Seed of the start block.
    pub seed: u64,
    /// Threads for the factorization, the solves and the dense products: 1 (the default)
    /// runs everything on the calling thread; `t > 1` uses faer's rayon parallelism with `t`
    /// tasks; 0 uses faer's global setting (`faer::get_global_parallelism`). The work per
    /// step (a b-column triangular solve, n × j by n × b products) is too fine-grained for
    /// faer's fork–join: two threads were 3–5× slower than one (see `docs/spectral.md`).
    pub threads: usize,
}

impl Default for ShiftInvertLanczos {
    fn default() -> Self {
        Self {
            shift: Shift::default(),
            block_size: 4,
            krylov_dim: None,
            tolerance: 1e-10,
            max_restarts: 500,
            seed: 0x5eed_b0f3,
            threads: 1,
        }
    }
}

impl ShiftInvertLanczos {
    /// The σ this solver uses for `operator`.
    pub fn sigma(&self, operator: &LaplaceOperator) -> Result<f64, SpectralError> {
        let sigma = match self.shift {
            Shift::Relative(r) => {
                if r.is_nan() || r <= 0.0 || r.is_infinite() {
                    return Err(SpectralError::InvalidParameter(format!(
                        "relative shift must be positive, got {r}"
                    )));
                }
                let trace_w: f64 = operator.stiffness.diagonal_as_csr().values().iter().sum();
                let n = operator.n() as f64;
                -r * trace_w / (n * mass_trace(&operator.mass))
            }
            Shift::Absolute(s) => s,
        };
        if sigma.is_nan() || sigma >= 0.0 || sigma.is_infinite() {
            return Err(SpectralError::InvalidParameter(format!(
                "the shift must be negative and finite, got σ = {sigma}"
            )));
        }
        Ok(sigma)
    }

    /// Like [`Eigensolver::solve`], also reporting where the time went ([`SolveStats`]).
    pub fn solve_with_stats(
        &self,
        operator: &LaplaceOperator,
        k: usize,
    ) -> Result<(SpectralBasis, SolveStats), SpectralError> {
        let start = Instant::now();
        let mut stats = SolveStats::default();
        let basis = self.solve_into(operator, k, &mut stats)?;
        stats.total = start.elapsed();
        Ok((basis, stats))
    }

    fn parallelism(&self) -> Par {
        match self.threads {
            0 => faer::get_global_parallelism(),
            1 => Par::Seq,
            t => Par::rayon(t),
        }
    }

    fn solve_into(
        &self,
        operator: &LaplaceOperator,
        k: usize,
        stats: &mut SolveStats,
    ) -> Result<SpectralBasis, SpectralError> {
        validate(operator, k)?;
        let n = operator.n();
        let b = self.block_size;
        if b == 0 {
            return Err(SpectralError::InvalidParameter("block size 0".into()));
        }
        if self.tolerance.is_nan() || self.tolerance <= 0.0 {
            return Err(SpectralError::InvalidParameter(format!(
                "tolerance must be positive, got {}",
                self.tolerance
            )));
        }
        let m = self.krylov_dim.unwrap_or(2 * k + 2 * b);
        if m < k + b {
            return Err(SpectralError::InvalidParameter(format!(
                "Krylov dimension {m} must be at least k + block size = {}",
                k + b
            )));
        }
        if m + b > n {
            let dense = DenseSolver::default();
            stats.dense = true;
            return if n <= dense.max_n {
                dense.solve(operator, k)
            } else {
                Err(SpectralError::InvalidParameter(format!(
                    "k = {k} is too close to n = {n} for a Krylov space of dimension {m} + {b}; \
                     use DenseSolver with a larger max_n"
                )))
            };
        }
        let sigma = self.sigma(operator)?;
        let par = self.parallelism();
        let cholesky = SolveStats::time(&mut stats.factor, || {
            ShiftedCholesky::new(operator, sigma, par)
        })?;
        stats.supernodal = cholesky.is_supernodal();
        stats.factor_len = cholesky.factor_len();
        let op = ShiftInvert::new(operator, sigma, &cholesky);
        let mut basis = KrylovSchur {
            op: &op,
            n,
            b,
            m,
            k,
            tolerance: self.tolerance,
            max_restarts: self.max_restarts,
            seed: self.seed,
            par,
        }
        .run(stats)?;
        let (eigenvalues, vectors) =
            SolveStats::time(&mut stats.refine, || refine(&op, &mut basis, k, par))?;
        SpectralBasis::new(eigenvalues, vectors, operator.mass.clone())
    }
}

impl Eigensolver for ShiftInvertLanczos {
    fn solve(&self, operator: &LaplaceOperator, k: usize) -> Result<SpectralBasis, SpectralError> {
        self.solve_into(operator, k, &mut SolveStats::default())
    }
}
