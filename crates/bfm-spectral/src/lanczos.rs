//! [`ShiftInvertLanczos`]: block Krylov–Schur (thick-restart block Lanczos) on the
//! shift-inverted operator `OP = (W − σM)⁻¹ M`, self-adjoint in the M-inner product.
//!
//! With the Krylov basis `V` (n × j, M-orthonormal), the Rayleigh quotient `H = VᵀM·OP·V`
//! and the next block `F`, the relation `OP V = V H + F R Eᵀ` holds, where `R` (b × b) couples
//! only the last block. The Ritz pairs `(θ, V y)` of H have residual norm `‖R y_last‖`;
//! `λ = σ + 1/θ`, so the largest θ are the wanted smallest λ. A restart keeps the best Ritz
//! vectors (`V ← V Y`, `H ← diag θ`) and continues from `F`. Orthogonalization is full (block
//! classical Gram–Schmidt with DGKS re-orthogonalization), done with dense matrix products.

use bfm_laplace::{LaplaceOperator, Mass};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};
use ndarray::Array2;

use crate::basis::SpectralBasis;
use crate::dense::DenseSolver;
use crate::error::SpectralError;
use crate::factor::ShiftedCholesky;
use crate::mass::mass_trace;
use crate::solver::{validate, Eigensolver};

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
/// factorization of `W − σM` (faer, AMD ordering).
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
    /// Convergence: a Ritz pair is accepted when `‖OP y − θ y‖_M ≤ tolerance · θ + 16 ε θ_max`
    /// (the second term is the rounding floor of OP, which binds for the largest λ).
    pub tolerance: f64,
    /// Restart budget before [`SpectralError::NoConvergence`].
    pub max_restarts: usize,
    /// Seed of the start block.
    pub seed: u64,
}

impl Default for ShiftInvertLanczos {
    fn default() -> Self {
        Self {
            shift: Shift::default(),
            block_size: 4,
            krylov_dim: None,
            tolerance: 1e-12,
            max_restarts: 500,
            seed: 0x5eed_b0f3,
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
}

impl Eigensolver for ShiftInvertLanczos {
    fn solve(&self, operator: &LaplaceOperator, k: usize) -> Result<SpectralBasis, SpectralError> {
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
        let cholesky = ShiftedCholesky::new(operator, sigma)?;
        let ritz = KrylovSchur {
            op: ShiftInvert {
                mass: &operator.mass,
                cholesky: &cholesky,
            },
            n,
            b,
            m,
            k,
            tolerance: self.tolerance,
            max_restarts: self.max_restarts,
            seed: self.seed,
        }
        .run()?;
        let eigenvalues = ritz.thetas.iter().map(|t| sigma + 1.0 / t).collect();
        SpectralBasis::new(eigenvalues, ritz.vectors, operator.mass.clone())
    }
}

/// `OP x = (W − σM)⁻¹ M x` on blocks.
struct ShiftInvert<'a> {
    mass: &'a Mass,
    cholesky: &'a ShiftedCholesky,
}

impl ShiftInvert<'_> {
    /// `dst = OP · src[:, cols]`.
    fn apply(&self, src: &Mat<f64>, cols: std::ops::Range<usize>, dst: &mut Mat<f64>) {
        for (c, s) in cols.enumerate() {
            self.mass
                .apply(src.col_as_slice(s), dst.col_as_slice_mut(c));
        }
        self.cholesky.solve_in_place(dst.as_mut());
    }
}

/// The converged Ritz pairs of OP: θ descending, vectors n × k.
struct RitzPairs {
    thetas: Vec<f64>,
    vectors: Array2<f64>,
}

struct KrylovSchur<'a> {
    op: ShiftInvert<'a>,
    n: usize,
    b: usize,
    m: usize,
    k: usize,
    tolerance: f64,
    max_restarts: usize,
    seed: u64,
}

impl KrylovSchur<'_> {
    fn run(&self) -> Result<RitzPairs, SpectralError> {
        let (n, b, m, k) = (self.n, self.b, self.m, self.k);
        let mass = self.op.mass;
        let par = faer::get_global_parallelism();
        let mut rng = SplitMix64(self.seed);
        // Columns 0..j: the basis; columns j..j+b: the next block F.
        let mut v = Mat::<f64>::zeros(n, m + b);
        // Upper triangle holds the Rayleigh quotient (the lower one is not read).
        let mut h = Mat::<f64>::zeros(m, m);
        let mut z = Mat::<f64>::zeros(n, b);
        let mut mz = Mat::<f64>::zeros(n, b);
        let mut coupling = Mat::<f64>::zeros(b, b);

        for c in 0..b {
            z.col_as_slice_mut(c)
                .iter_mut()
                .for_each(|x| *x = rng.next_signed());
        }
        let start_norms = m_norms(mass, &z, &mut mz);
        orthonormalize_block(mass, &mut v, 0, &z, &start_norms, &mut rng, par);

        let mut j = 0;
        let mut restarts = 0;
        loop {
            while j + b <= m {
                self.op.apply(&v, j..j + b, &mut z);
                let before = m_norms(mass, &z, &mut mz);
                let coeffs = project_out(mass, v.as_ref().subcols(0, j + b), &mut z, &mut mz, par);
                h.as_mut()
                    .submatrix_mut(0, j, j + b, b)
                    .copy_from(coeffs.as_ref());
                coupling = orthonormalize_block(mass, &mut v, j + b, &z, &before, &mut rng, par);
                j += b;
            }
            let eig = h
                .as_ref()
                .submatrix(0, 0, j, j)
                .self_adjoint_eigen(Side::Upper)
                .map_err(|e| SpectralError::Dense(format!("projected eigenproblem: {e:?}")))?;
            // descending θ: column j-1-i of U
            let thetas: Vec<f64> = eig.S().column_vector().iter().rev().copied().collect();
            let y = Mat::<f64>::from_fn(j, j, |r, c| eig.U()[(r, j - 1 - c)]);
            let residual = |i: usize| {
                (0..b)
                    .map(|r| {
                        (0..b)
                            .map(|c| coupling[(r, c)] * y[(j - b + c, i)])
                            .sum::<f64>()
                            .powi(2)
                    })
                    .sum::<f64>()
                    .sqrt()
            };
            // Relative to θ, with a floor at the rounding level of OP (‖OP‖ = θ_max): small θ
            // (large λ) cannot be resolved below it.
            let floor = 16.0 * f64::EPSILON * thetas[0];
            let converged = (0..j)
                .take_while(|&i| {
                    thetas[i] > 0.0 && residual(i) <= self.tolerance * thetas[i] + floor
                })
                .count();
            if converged >= k {
                rotate_in_place(&mut v, j, y.as_ref().subcols(0, k), par);
                let vectors = Array2::from_shape_fn((n, k), |(r, c)| v[(r, c)]);
                return Ok(RitzPairs {
                    thetas: thetas[..k].to_vec(),
                    vectors,
                });
            }
            if restarts == self.max_restarts || thetas.iter().any(|t| !t.is_finite()) {
                return Err(SpectralError::NoConvergence {
                    converged,
                    wanted: k,
                    restarts,
                });
            }
            restarts += 1;
            let p = (converged + (j - converged) / 2).max(k).min(m - b);
            rotate_in_place(&mut v, j, y.as_ref().subcols(0, p), par);
            for c in 0..b {
                let next = v.col_as_slice(j + c).to_vec();
                v.col_as_slice_mut(p + c).copy_from_slice(&next);
            }
            h = Mat::zeros(m, m);
            for (i, &t) in thetas[..p].iter().enumerate() {
                h[(i, i)] = t;
            }
            j = p;
        }
    }
}

/// M-norms of the columns of `z`; leaves `M z` in `mz`.
fn m_norms(mass: &Mass, z: &Mat<f64>, mz: &mut Mat<f64>) -> Vec<f64> {
    (0..z.ncols())
        .map(|c| {
            mass.apply(z.col_as_slice(c), mz.col_as_slice_mut(c));
            dot(z.col_as_slice(c), mz.col_as_slice(c)).max(0.0).sqrt()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Removes from the columns of `z` their M-projection onto the M-orthonormal `basis`
/// (classical Gram–Schmidt, repeated while a pass shrinks a column below 1/√2 of its norm,
/// at most three passes). Returns the accumulated coefficients `basisᵀ M z₀`; leaves `M z`
/// in `mz`.
fn project_out(
    mass: &Mass,
    basis: MatRef<'_, f64>,
    z: &mut Mat<f64>,
    mz: &mut Mat<f64>,
    par: Par,
) -> Mat<f64> {
    let mut total = Mat::<f64>::zeros(basis.ncols(), z.ncols());
    let mut coeffs = Mat::<f64>::zeros(basis.ncols(), z.ncols());
    let mut before = m_norms(mass, z, mz);
    for _ in 0..3 {
        matmul(
            coeffs.as_mut(),
            Accum::Replace,
            basis.transpose(),
            mz.as_ref(),
            1.0,
            par,
        );
        matmul(z.as_mut(), Accum::Add, basis, coeffs.as_ref(), -1.0, par);
        for c in 0..z.ncols() {
            for (t, x) in total
                .col_as_slice_mut(c)
                .iter_mut()
                .zip(coeffs.col_as_slice(c))
            {
                *t += x;
            }
        }
        let after = m_norms(mass, z, mz);
        let enough = after
            .iter()
            .zip(&before)
            .all(|(a, b)| *a >= std::f64::consts::FRAC_1_SQRT_2 * b);
        before = after;
        if enough {
            break;
        }
    }
    total
}

/// M-orthonormalizes the block `z` (already M-orthogonal to `v[:, ..start]`) column by column, writes it to `v[:, start..start + b]` and returns the triangular
/// factor R with `z = Q R`. A column that vanishes (below `1e-14 ·` its norm `scale` before
/// projection: the Krylov space became invariant) is replaced by a random vector orthogonal
/// to everything, with a zero column in R.
fn orthonormalize_block(
    mass: &Mass,
    v: &mut Mat<f64>,
    start: usize,
    z: &Mat<f64>,
    scale: &[f64],
    rng: &mut SplitMix64,
    par: Par,
) -> Mat<f64> {
    let b = z.ncols();
    let n = z.nrows();
    let mut r = Mat::<f64>::zeros(b, b);
    let mut one = Mat::<f64>::zeros(n, 1);
    let mut m_one = Mat::<f64>::zeros(n, 1);
    for c in 0..b {
        one.col_as_slice_mut(0).copy_from_slice(z.col_as_slice(c));
        let mut norm = intra_block_gram_schmidt(mass, v, start, c, &mut one, &mut m_one, |i, x| {
            r[(i, c)] += x
        });
        if norm <= 1e-14 * scale[c] || norm == 0.0 {
            // Deflation: continue with a fresh direction.
            loop {
                one.col_as_slice_mut(0)
                    .iter_mut()
                    .for_each(|x| *x = rng.next_signed());
                project_out(
                    mass,
                    v.as_ref().subcols(0, start),
                    &mut one,
                    &mut m_one,
                    par,
                );
                norm = intra_block_gram_schmidt(mass, v, start, c, &mut one, &mut m_one, |_, _| ());
                if norm > 0.0 {
                    break;
                }
            }
            r[(c, c)] = 0.0;
        } else {
            r[(c, c)] = norm;
        }
        let dst = v.col_as_slice_mut(start + c);
        for (d, x) in dst.iter_mut().zip(one.col_as_slice(0)) {
            *d = x / norm;
        }
    }
    r
}

/// Two passes of modified Gram–Schmidt of `x` against `v[:, start..start + c]` in the M-inner
/// product, reporting each coefficient; returns the M-norm of the result (`M x` left in `mx`).
fn intra_block_gram_schmidt(
    mass: &Mass,
    v: &Mat<f64>,
    start: usize,
    c: usize,
    x: &mut Mat<f64>,
    mx: &mut Mat<f64>,
    mut report: impl FnMut(usize, f64),
) -> f64 {
    for _ in 0..2 {
        for i in 0..c {
            mass.apply(x.col_as_slice(0), mx.col_as_slice_mut(0));
            let q = v.col_as_slice(start + i);
            let coef = dot(q, mx.col_as_slice(0));
            for (xi, qi) in x.col_as_slice_mut(0).iter_mut().zip(q) {
                *xi -= coef * qi;
            }
            report(i, coef);
        }
    }
    m_norms(mass, x, mx)[0]
}

/// `v[:, ..p] ← v[:, ..j] · y` (y is j × p, p ≤ j), in place by row blocks so only a small
/// buffer is needed.
fn rotate_in_place(v: &mut Mat<f64>, j: usize, y: MatRef<'_, f64>, par: Par) {
    const ROWS: usize = 2048;
    let (n, p) = (v.nrows(), y.ncols());
    let mut tmp = Mat::<f64>::zeros(ROWS.min(n), p);
    for r0 in (0..n).step_by(ROWS) {
        let rows = ROWS.min(n - r0);
        let mut t: MatMut<'_, f64> = tmp.as_mut().submatrix_mut(0, 0, rows, p);
        matmul(
            t.as_mut(),
            Accum::Replace,
            v.as_ref().submatrix(r0, 0, rows, j),
            y,
            1.0,
            par,
        );
        v.as_mut()
            .submatrix_mut(r0, 0, rows, p)
            .copy_from(t.as_ref());
    }
}

/// A tiny deterministic generator for start vectors (SplitMix64).
struct SplitMix64(u64);

impl SplitMix64 {
    /// Uniform in `[-1, 1)`.
    fn next_signed(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^= x >> 31;
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
