//! Benchmark half of `bench/spectral_compare`: reads a stiffness W and a diagonal mass M
//! written by the workspace example `spectral_export`, computes the k smallest eigenpairs with
//! [`ShiftInvertLanczos`] and prints one JSON line: seconds, residuals, peak memory, and the
//! per-phase breakdown of [`bfm_spectral::SolveStats`].
//!
//! ```text
//! cargo run --release -p bfm-spectral --example spectral_solve -- DIR [k] [block] [krylov] \
//!     [--threads T] [--tolerance X]
//! cargo run --release -p bfm-spectral --example spectral_solve -- DIR --factorizations
//! ```
//! `--factorizations` instead times faer's sparse Cholesky (AMD) against nalgebra-sparse's
//! `CscCholesky` (no fill-reducing ordering) on `W − σM`.

use std::fs;
use std::path::Path;
use std::time::Instant;

use bfm_laplace::{LaplaceOperator, Mass};
use bfm_spectral::{orthonormality_error, relative_residual, ShiftInvertLanczos};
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

/// `‖Wφ − λMφ‖ / ‖λMφ‖` of every eigenpair, one line each.
fn print_per_pair_residuals(op: &LaplaceOperator, basis: &bfm_spectral::SpectralBasis) {
    use bfm_spectral::Basis;
    let Mass::Diagonal(d) = &op.mass else {
        unreachable!("the exporter writes a diagonal mass")
    };
    let phi = basis.eigenvectors();
    for (i, &lambda) in basis.eigenvalues().iter().enumerate() {
        let col = phi.column(i);
        let (mut diff, mut reference) = (0.0, 0.0);
        for (r, row) in op.stiffness.row_iter().enumerate() {
            let w: f64 = row
                .col_indices()
                .iter()
                .zip(row.values())
                .map(|(&c, &v)| v * col[c])
                .sum();
            let m = lambda * d[r] * col[r];
            diff += (w - m) * (w - m);
            reference += m * m;
        }
        println!("{i} {lambda:.9e} {:.3e}", (diff / reference).sqrt());
    }
}

/// `--name value` options after the positional arguments.
fn option<T: std::str::FromStr>(args: &[String], name: &str) -> Option<T> {
    let i = args.iter().position(|a| a == name)?;
    let value = args
        .get(i + 1)
        .unwrap_or_else(|| panic!("{name} needs a value"));
    Some(
        value
            .parse()
            .unwrap_or_else(|_| panic!("bad {name} {value}")),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = Path::new(
        args.first()
            .expect("usage: spectral_solve DIR [k] [block] [krylov] [--threads T] [--tolerance X]"),
    );
    let op = read_operator(dir);
    let mut solver = ShiftInvertLanczos::default();
    if args.get(1).map(String::as_str) == Some("--factorizations") {
        compare_factorizations(&op, solver.sigma(&op).expect("sigma"));
        return;
    }
    let positional: Vec<&String> = args.iter().take_while(|a| !a.starts_with("--")).collect();
    let k: usize = positional.get(1).map_or(100, |s| s.parse().expect("k"));
    if let Some(b) = positional.get(2) {
        solver.block_size = b.parse().expect("block size");
    }
    if let Some(m) = positional.get(3) {
        solver.krylov_dim = Some(m.parse().expect("Krylov dimension"));
    }
    if let Some(t) = option(&args, "--threads") {
        solver.threads = t;
    }
    if let Some(t) = option(&args, "--tolerance") {
        solver.tolerance = t;
    }
    if args.iter().any(|a| a == "--per-pair") {
        let (basis, _) = solver.solve_with_stats(&op, k).expect("eigensolver");
        print_per_pair_residuals(&op, &basis);
        return;
    }
    let t = Instant::now();
    let (basis, stats) = solver.solve_with_stats(&op, k).expect("eigensolver");
    let seconds = t.elapsed().as_secs_f64();
    let peak = peak_rss_mib();
    let rounds: Vec<String> = stats
        .rounds
        .iter()
        .map(|(j, c)| format!("[{j}, {c}]"))
        .collect();
    println!(
        "{{\"n\": {}, \"k\": {k}, \"block\": {}, \"threads\": {}, \"seconds\": {seconds:.4}, \
         \"residual\": {:.3e}, \"orthonormality\": {:.3e}, \"peak_rss_mib\": {peak:.1}, \
         \"lambda_1\": {:.6e}, \"lambda_k\": {:.6e}, \"factor_s\": {:.4}, \"supernodal\": {}, \
         \"factor_len\": {}, \"apply_s\": {:.4}, \"orthogonalize_s\": {:.4}, \
         \"rayleigh_ritz_s\": {:.4}, \"rotate_s\": {:.4}, \"refine_s\": {:.4}, \"block_steps\": {}, \
         \"projection_passes\": {}, \"rounds\": [{}]}}",
        op.n(),
        solver.block_size,
        solver.threads,
        relative_residual(&op, &basis),
        orthonormality_error(&basis),
        bfm_spectral::Basis::eigenvalues(&basis)[1],
        bfm_spectral::Basis::eigenvalues(&basis)[k - 1],
        stats.factor.as_secs_f64(),
        stats.supernodal,
        stats.factor_len,
        stats.apply.as_secs_f64(),
        stats.orthogonalize.as_secs_f64(),
        stats.rayleigh_ritz.as_secs_f64(),
        stats.rotate.as_secs_f64(),
        stats.refine.as_secs_f64(),
        stats.block_steps,
        stats.projection_passes,
        rounds.join(", "),
    );
}
