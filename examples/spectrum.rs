//! Computes the lowest Laplace–Beltrami eigenpairs (ANCWS) of a built-in shape and prints the
//! eigenvalues, the residual and the time.
//!
//! ```text
//! cargo run --release --example spectrum -- [icosphere|grid|MESH_FILE] [SIZE] [K]
//! ```
//! `SIZE` is the subdivision level of the icosphere (default 5: 10242 vertices), the cells
//! per side of the unit-square grid (default 100), or the midpoint subdivisions of a mesh
//! file (OFF, PLY, OBJ; default 0); `K` defaults to 50.

use std::time::Instant;

use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_spectral::{
    orthonormality_error, relative_residual, Basis, Eigensolver, ShiftInvertLanczos,
};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let shape = args.first().map_or("icosphere", String::as_str);
    let size: Option<u32> = args
        .get(1)
        .map(|s| s.parse().expect("SIZE must be a number"));
    let k: usize = args
        .get(2)
        .map_or(50, |s| s.parse().expect("K must be a number"));
    let (mesh, analytic) = match shape {
        "icosphere" => (
            bfm_shapes::icosphere(size.unwrap_or(5)),
            "unit sphere: l(l+1), multiplicity 2l+1",
        ),
        "grid" => (
            bfm_shapes::grid(size.unwrap_or(100) as usize),
            "unit square, Neumann: π²(a²+b²)",
        ),
        path => {
            let mut mesh = bfm_io::read_mesh(path).expect("readable mesh file");
            for _ in 0..size.unwrap_or(0) {
                mesh = mesh.subdivide_midpoint();
            }
            (mesh, "none")
        }
    };
    let start = Instant::now();
    let operator = AreaNormalizedCotangent::default()
        .assemble(&mesh)
        .expect("ANCWS assembly");
    let assembled = start.elapsed().as_secs_f64();
    let solver = ShiftInvertLanczos::default();
    let start = Instant::now();
    let basis = solver.solve(&operator, k).expect("eigensolver");
    let solved = start.elapsed().as_secs_f64();

    println!(
        "{shape}: {} vertices, k = {k}, σ = {:.3e} (analytic {analytic})",
        operator.n(),
        solver.sigma(&operator).expect("sigma"),
    );
    for (i, l) in basis.eigenvalues().iter().enumerate() {
        println!("λ{i:<4} {l:.6}");
    }
    println!(
        "residual ‖WΦ − MΦΛ‖/‖MΦΛ‖ = {:.2e}, ‖ΦᵀMΦ − I‖max = {:.2e}",
        relative_residual(&operator, &basis),
        orthonormality_error(&basis)
    );
    println!("assembly {assembled:.3} s, eigensolver {solved:.3} s");
}
