//! Benchmark half of `bench/spectral_compare`: reads a stiffness W and a diagonal mass M
//! written by the workspace example `spectral_export`, computes the k smallest eigenpairs with
//! [`ShiftInvertLanczos`] and prints one JSON line: seconds, residuals, peak memory.
//!
//! ```text
//! cargo run --release -p bfm-spectral --example spectral_solve -- DIR [k] [block] [krylov]
//! cargo run --release -p bfm-spectral --example spectral_solve -- DIR --factorizations
//! ```
//! `--factorizations` instead times faer's sparse Cholesky (AMD) against nalgebra-sparse's
//! `CscCholesky` (no fill-reducing ordering) on `W − σM`.

use std::fs;
use std::path::Path;
use std::time::Instant;

use bfm_laplace::{LaplaceOperator, Mass};
use bfm_spectral::{orthonormality_error, relative_residual, Eigensolver, ShiftInvertLanczos};
use nalgebra_sparse::{CscMatrix, CsrMatrix};

fn read_u64s(bytes: &[u8]) -> Vec<usize> {
    bytes
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap()) as usize)
        .collect()
}

fn read_f64s(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// `W.bin`: n, nnz, row_ptr[n+1], col_idx[nnz] (u64), values[nnz] (f64); `M.bin`: n, diag[n].
fn read_operator(dir: &Path) -> LaplaceOperator {
    let w = fs::read(dir.join("W.bin")).expect("W.bin");
    let head = read_u64s(&w[..16]);
    let (n, nnz) = (head[0], head[1]);
    let ptr_end = 16 + 8 * (n + 1);
    let idx_end = ptr_end + 8 * nnz;
    let row_ptr = read_u64s(&w[16..ptr_end]);
    let col_idx = read_u64s(&w[ptr_end..idx_end]);
    let values = read_f64s(&w[idx_end..]);
    let stiffness = CsrMatrix::try_from_csr_data(n, n, row_ptr, col_idx, values).expect("CSR");
    let m = fs::read(dir.join("M.bin")).expect("M.bin");
    let mass = read_f64s(&m[8..]);
    LaplaceOperator {
        stiffness,
        mass: Mass::Diagonal(mass),
    }
}

/// Peak resident memory of this process in MiB (Linux `VmHWM`).
fn peak_rss_mib() -> f64 {
    let status = fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn compare_factorizations(op: &LaplaceOperator, sigma: f64) {
    let Mass::Diagonal(d) = &op.mass else {
        unreachable!("the exporter writes a diagonal mass")
    };
    let n = op.n();
    let mut triplets = Vec::new();
    for (i, j, &v) in op.stiffness.triplet_iter() {
        triplets.push(faer::sparse::Triplet::new(i, j, v));
    }
    for (i, &di) in d.iter().enumerate() {
        triplets.push(faer::sparse::Triplet::new(i, i, -sigma * di));
    }
    let t = Instant::now();
    let a = faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .expect("triplets");
    let llt = a.sp_cholesky(faer::Side::Lower).expect("faer LLT");
    let faer_s = t.elapsed().as_secs_f64();
    let mut rhs = faer::Mat::<f64>::from_fn(n, 1, |i, _| (i % 7) as f64);
    let t = Instant::now();
    faer::linalg::solvers::Solve::solve_in_place(&llt, rhs.as_mut());
    let faer_solve = t.elapsed().as_secs_f64();

    let coo = {
        let mut coo = nalgebra_sparse::CooMatrix::new(n, n);
        for tr in &triplets {
            coo.push(tr.row, tr.col, tr.val);
        }
        coo
    };
    let csc = CscMatrix::from(&coo);
    let t = Instant::now();
    let chol = nalgebra_sparse::factorization::CscCholesky::factor(&csc).expect("nalgebra LLT");
    let nalgebra_s = t.elapsed().as_secs_f64();
    let nnz_l = chol.l().nnz();
    let rhs_na = nalgebra::DMatrix::<f64>::from_fn(n, 1, |i, _| (i % 7) as f64);
    let t = Instant::now();
    let _ = chol.solve(&rhs_na);
    let nalgebra_solve = t.elapsed().as_secs_f64();
    println!(
        "{{\"n\": {n}, \"faer_factor_s\": {faer_s:.4}, \"faer_solve_s\": {faer_solve:.5}, \
         \"nalgebra_factor_s\": {nalgebra_s:.4}, \"nalgebra_solve_s\": {nalgebra_solve:.5}, \
         \"nalgebra_nnz_l\": {nnz_l}}}"
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = Path::new(
        args.first()
            .expect("usage: spectral_solve DIR [k] [block] [krylov]"),
    );
    let op = read_operator(dir);
    let mut solver = ShiftInvertLanczos::default();
    if args.get(1).map(String::as_str) == Some("--factorizations") {
        compare_factorizations(&op, solver.sigma(&op).expect("sigma"));
        return;
    }
    let k: usize = args.get(1).map_or(100, |s| s.parse().expect("k"));
    if let Some(b) = args.get(2) {
        solver.block_size = b.parse().expect("block size");
    }
    if let Some(m) = args.get(3) {
        solver.krylov_dim = Some(m.parse().expect("Krylov dimension"));
    }
    let t = Instant::now();
    let basis = solver.solve(&op, k).expect("eigensolver");
    let seconds = t.elapsed().as_secs_f64();
    let peak = peak_rss_mib();
    println!(
        "{{\"n\": {}, \"k\": {k}, \"block\": {}, \"seconds\": {seconds:.4}, \"residual\": {:.3e}, \
         \"orthonormality\": {:.3e}, \"peak_rss_mib\": {peak:.1}, \"lambda_1\": {:.6e}, \
         \"lambda_k\": {:.6e}}}",
        op.n(),
        solver.block_size,
        relative_residual(&op, &basis),
        orthonormality_error(&basis),
        bfm_spectral::Basis::eigenvalues(&basis)[1],
        bfm_spectral::Basis::eigenvalues(&basis)[k - 1],
    );
}
