//! The exact assignment on point-map problems of several sizes: the certified sparse solver
//! of `bfm_assign::ExactAssignment`, timed, with the problems written for a dense peer
//! (`bench/assignment_compare.sh` runs scipy's `linear_sum_assignment` on the same files).
//!
//! ```text
//! cargo run --release --example assignment_bench -- [--sizes 1000,5000,20000] [--k 30]
//!     [--noise 0,0.3] [--candidates 16] [--seed 1] [--out DIR]
//! ```
//!
//! For each size: the built-in figure pair at that many vertices (`bfm_shapes::pose_pair`),
//! the first `k` eigenfunctions of both (area-normalized cotangent Laplacian), the functional
//! map fitted to the built-in ground truth, optionally perturbed (`C + σ G`, `G` uniform in
//! `[−1, 1]`, `σ` from `--noise`: an imperfect map, whose nearest-neighbour map is far from
//! a bijection). The problem assigns the rows of `Φ_A` (queries) to the rows of `Φ_B Cᵀ`
//! by squared distance (or the other way round when B has fewer vertices). With `--out`, each problem is written as `NAME.rows.npy`,
//! `NAME.cols.npy` and the solver's map `NAME.map` (0-based column of each row), and one
//! line per problem goes to `DIR/problems.csv`: `name,rows,cols,k,noise,seconds,cost,rounds,edges`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use bfm_assign::{nearest_rows, ExactAssignment, PointMap, Search};
use bfm_fmap::fmap_from_correspondences;
use bfm_fmap::ndarray::{Array2, ArrayView2};
use bfm_io::{DenseMatrix, NpyDtype};
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};
use clap::Parser;

/// Command-line arguments.
#[derive(Parser)]
struct Args {
    /// Target vertex counts of the figure pair.
    #[arg(long, value_delimiter = ',', default_value = "1000,5000,20000")]
    sizes: Vec<usize>,
    /// Basis size (columns of the embeddings).
    #[arg(long, default_value_t = 30)]
    k: usize,
    /// Perturbations σ of the fitted functional map.
    #[arg(long, value_delimiter = ',', default_value = "0,0.3")]
    noise: Vec<f64>,
    /// Candidate columns per row at the start.
    #[arg(long, default_value_t = bfm_assign::DEFAULT_CANDIDATES)]
    candidates: usize,
    /// Seed of the figure pair and of the perturbation.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder for the problems, the maps and problems.csv.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn basis(mesh: &bfm_io::TriMesh, k: usize) -> SpectralBasis {
    let op = AreaNormalizedCotangent::default()
        .assemble(mesh)
        .expect("operator");
    ShiftInvertLanczos::default().solve(&op, k).expect("basis")
}

/// `σ G` with `G` uniform in `[−1, 1]` (a 64-bit LCG).
fn perturbation(k: usize, sigma: f64, seed: u64) -> Array2<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    Array2::from_shape_simple_fn((k, k), || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        sigma * ((state >> 11) as f64 / (1u64 << 52) as f64 - 1.0)
    })
}

fn squared_cost(rows: ArrayView2<'_, f64>, cols: ArrayView2<'_, f64>, map: &[usize]) -> f64 {
    map.iter()
        .enumerate()
        .map(|(i, &j)| {
            rows.row(i)
                .iter()
                .zip(cols.row(j))
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        })
        .sum()
}

fn write_npy(path: PathBuf, a: ArrayView2<'_, f64>) {
    let matrix = DenseMatrix::from_row_major(a.nrows(), a.ncols(), a.iter().copied().collect())
        .expect("matrix");
    let file = std::io::BufWriter::new(std::fs::File::create(&path).expect("create"));
    bfm_io::npy::write(file, &matrix, NpyDtype::F64).expect("write");
}

fn main() {
    let args = Args::parse();
    if let Some(out) = &args.out {
        std::fs::create_dir_all(out).expect("output folder");
    }
    let solver = ExactAssignment {
        candidates: args.candidates,
        ..ExactAssignment::default()
    };
    let mut csv = String::from("name,rows,cols,k,noise,seconds,cost,rounds,edges\n");
    println!(
        "{:>7} {:>7} {:>4} {:>5} {:>9} {:>14} {:>14} {:>7} {:>6} {:>9}",
        "rows", "cols", "k", "noise", "seconds", "cost", "nn cost", "unique", "rounds", "edges"
    );
    for &size in &args.sizes {
        let pair = bfm_shapes::pose_pair(size, args.seed).expect("figure pair");
        let (mesh_a, mesh_b) = (pair.a.mesh(), pair.b.mesh());
        let (basis_a, basis_b) = (basis(mesh_a, args.k), basis(mesh_b, args.k));
        let a_vertices = PointMap::identity(mesh_a.n_vertices());
        // N = A, M = B: C maps coefficients on B to coefficients on A.
        let fitted = fmap_from_correspondences(
            &basis_b,
            &basis_a,
            &pair.a_to_b,
            &a_vertices,
            args.k,
            args.k,
        )
        .expect("least squares");
        for &sigma in &args.noise {
            let c = &fitted + &perturbation(args.k, sigma, args.seed);
            let (mut rows, mut cols) = (
                basis_a.eigenvectors().to_owned(),
                basis_b.eigenvectors().dot(&c.t()),
            );
            // The rows are the smaller side.
            if rows.nrows() > cols.nrows() {
                std::mem::swap(&mut rows, &mut cols);
            }
            let start = Instant::now();
            let a = solver.solve(rows.view(), cols.view()).expect("assignment");
            let seconds = start.elapsed().as_secs_f64();
            let nn = nearest_rows(cols.view(), rows.view(), Search::Auto);
            let mut unique = nn.clone();
            unique.sort_unstable();
            unique.dedup();
            println!(
                "{:>7} {:>7} {:>4} {:>5} {:>9.3} {:>14.9e} {:>14.9e} {:>6.1}% {:>6} {:>9}",
                rows.nrows(),
                cols.nrows(),
                args.k,
                sigma,
                seconds,
                a.cost,
                squared_cost(rows.view(), cols.view(), &nn),
                100.0 * unique.len() as f64 / rows.nrows() as f64,
                a.rounds,
                a.edges
            );
            let name = format!("figure{size}_k{}_noise{sigma}", args.k);
            writeln!(
                csv,
                "{name},{},{},{},{sigma},{seconds:.4},{:.12e},{},{}",
                rows.nrows(),
                cols.nrows(),
                args.k,
                a.cost,
                a.rounds,
                a.edges
            )
            .expect("string");
            if let Some(out) = &args.out {
                write_npy(out.join(format!("{name}.rows.npy")), rows.view());
                write_npy(out.join(format!("{name}.cols.npy")), cols.view());
                let map: String = a.col_of_row.iter().map(|j| format!("{j}\n")).collect();
                std::fs::write(out.join(format!("{name}.map")), map).expect("map");
            }
        }
    }
    if let Some(out) = &args.out {
        std::fs::write(out.join("problems.csv"), csv).expect("problems.csv");
    }
}
