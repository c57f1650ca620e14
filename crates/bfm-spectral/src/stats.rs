//! [`SolveStats`]: where a [`ShiftInvertLanczos`](crate::ShiftInvertLanczos) solve spent its
//! time, and how the iteration progressed.

use std::time::{Duration, Instant};

/// Per-phase wall-clock times and iteration counts of one
/// [`ShiftInvertLanczos::solve_with_stats`](crate::ShiftInvertLanczos::solve_with_stats) call.
///
/// The phases partition the solve: their sum is the total up to the untimed bookkeeping
/// (input validation, output assembly). A problem handed to the dense solver reports
/// `dense = true` and only `total`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolveStats {
    /// The problem went to [`DenseSolver`](crate::DenseSolver) (too small for the Krylov space).
    pub dense: bool,
    /// Symbolic analysis (AMD ordering) and numeric Cholesky factorization of `W − σM`.
    pub factor: Duration,
    /// faer chose the supernodal factorization (otherwise simplicial).
    pub supernodal: bool,
    /// Stored values of the Cholesky factor.
    pub factor_len: usize,
    /// Applying OP: mass products and block triangular solves.
    pub apply: Duration,
    /// Orthogonalization: block Gram–Schmidt against the basis and inside the new block.
    pub orthogonalize: Duration,
    /// Rayleigh–Ritz: the projected eigenproblem and the convergence test.
    pub rayleigh_ritz: Duration,
    /// Restarts and the final Ritz vectors: `V ← V Y`.
    pub rotate: Duration,
    /// The final refinement: one OP step on the Ritz vectors and Rayleigh–Ritz with W, M.
    pub refine: Duration,
    /// The whole solve.
    pub total: Duration,
    /// Block steps (each applies OP to one block of vectors).
    pub block_steps: usize,
    /// Gram–Schmidt passes against the basis, over all block steps (1 per step is ideal).
    pub projection_passes: usize,
    /// One entry per Rayleigh–Ritz round: (Krylov dimension, converged Ritz pairs).
    pub rounds: Vec<(usize, usize)>,
}

impl SolveStats {
    /// Runs `f`, adding its wall-clock time to `*slot`.
    pub(crate) fn time<T>(slot: &mut Duration, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        *slot += start.elapsed();
        out
    }
}
