//! Benchmark half of `bench/spectral_compare`: reads a mesh (OFF, PLY, OBJ), scales it to unit area,
//! applies `levels` rounds of
//! midpoint subdivision, assembles ANCWS and writes W (CSR) and the diagonal mass M as raw
//! little-endian files that both `bfm-spectral`'s `spectral_solve` example and scipy read.
//!
//! ```text
//! cargo run --release --example spectral_export -- MESH LEVELS OUT_DIR
//! ```
//! `W.bin`: n, nnz, row_ptr[n+1], col_idx[nnz] (u64), values[nnz] (f64); `M.bin`: n (u64),
//! diag[n] (f64).

use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;

use bfm_laplace::{AreaNormalizedCotangent, Discretization, Mass};

fn write_u64s(out: &mut impl Write, values: impl IntoIterator<Item = usize>) {
    for v in values {
        out.write_all(&(v as u64).to_le_bytes()).unwrap();
    }
}

fn write_f64s(out: &mut impl Write, values: &[f64]) {
    for v in values {
        out.write_all(&v.to_le_bytes()).unwrap();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mesh, levels, out] = &args[..] else {
        panic!("usage: spectral_export MESH LEVELS OUT_DIR");
    };
    // Unit area, as pyFM's area normalization does, so σ = −0.01 sits where pyFM uses it.
    let mut mesh = bfm_io::read_mesh(mesh)
        .expect("readable mesh")
        .area_normalized();
    for _ in 0..levels.parse::<usize>().expect("levels") {
        mesh = mesh.subdivide_midpoint();
    }
    let op = AreaNormalizedCotangent::default()
        .assemble(&mesh)
        .expect("ANCWS");
    let Mass::Diagonal(mass) = &op.mass else {
        unreachable!("ANCWS has a lumped mass")
    };
    let dir = Path::new(out);
    fs::create_dir_all(dir).unwrap();
    let w = &op.stiffness;
    let mut file = BufWriter::new(fs::File::create(dir.join("W.bin")).unwrap());
    write_u64s(&mut file, [w.nrows(), w.nnz()]);
    write_u64s(&mut file, w.row_offsets().iter().copied());
    write_u64s(&mut file, w.col_indices().iter().copied());
    write_f64s(&mut file, w.values());
    file.flush().unwrap();
    let mut file = BufWriter::new(fs::File::create(dir.join("M.bin")).unwrap());
    write_u64s(&mut file, [mass.len()]);
    write_f64s(&mut file, mass);
    file.flush().unwrap();
    println!(
        "{{\"n\": {}, \"nnz\": {}, \"area\": {:.6}}}",
        w.nrows(),
        w.nnz(),
        mass.iter().sum::<f64>()
    );
}
