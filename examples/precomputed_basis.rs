//! Eigenpairs computed elsewhere, read from `.npy` files, as the basis of the end-to-end
//! matcher.
//!
//! ```sh
//! cargo run --release --example precomputed_basis [-- VERTICES]
//! ```
//!
//! Any tool (scipy's `eigsh`, a learned basis, another discretization) can supply the
//! basis of a mesh as three arrays over its vertices: the eigenvalues (`k`), the
//! eigenvectors (`n × k`, one row per vertex, orthonormal for the mass) and the lumped
//! mass (`n`). Here they are computed by bfm itself on both meshes of the built-in figure
//! pair, as they are given (not scaled to unit area), written as `.npy`, read back and
//! handed to `Matcher::prepare_with_basis`, which carries them to the unit-area meshes
//! the pipeline matches. The example prints the error of that map against the built-in
//! ground truth beside the default (the pipeline's own basis) and how many vertices
//! of A the two maps send to the same vertex of B: the same eigenproblem, solved on the
//! input instead of the unit-area mesh, should give nearly the same map.

use std::path::{Path, PathBuf};

use bfm_io::{read_npy, write_npy, DenseMatrix, NpyDtype};
use bfm_laplace::{AreaNormalizedCotangent, Discretization, Mass};
use bfm_mesh::{TriMesh, VertexAreaKind};
use bfm_pipeline::{MatchOptions, Matcher, Silent};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};

#[path = "common/figure.rs"]
mod figure;

type Error = Box<dyn std::error::Error>;

/// "Another tool": the eigenpairs of the input mesh, written as three `.npy` files.
fn export_basis(mesh: &TriMesh, k: usize, dir: &Path, name: &str) -> Result<(), Error> {
    let operator = AreaNormalizedCotangent {
        areas: VertexAreaKind::MixedVoronoi,
    }
    .assemble(mesh)?;
    let basis = ShiftInvertLanczos::default().solve(&operator, k)?;
    let (n, k) = basis.eigenvectors().dim();
    let column = |values: Vec<f64>| DenseMatrix::from_row_major(values.len(), 1, values);
    let vectors = basis.eigenvectors().iter().copied().collect();
    write_npy(
        dir.join(format!("{name}_evals.npy")),
        &column(basis.eigenvalues().to_vec())?,
        NpyDtype::F64,
    )?;
    write_npy(
        dir.join(format!("{name}_evecs.npy")),
        &DenseMatrix::from_row_major(n, k, vectors)?,
        NpyDtype::F64,
    )?;
    write_npy(
        dir.join(format!("{name}_mass.npy")),
        &column(basis.mass().vertex_weights())?,
        NpyDtype::F64,
    )?;
    Ok(())
}

/// The basis of the three files `export_basis` wrote.
fn import_basis(dir: &Path, name: &str) -> Result<SpectralBasis, Error> {
    let read = |part: &str| read_npy(dir.join(format!("{name}_{part}.npy")));
    let (evals, evecs, mass) = (read("evals")?, read("evecs")?, read("mass")?);
    let eigenvectors = bfm_spectral::ndarray::Array2::from_shape_vec(
        (evecs.rows(), evecs.cols()),
        evecs.into_data(),
    )?;
    Ok(SpectralBasis::new(
        evals.into_data(),
        eigenvectors,
        Mass::Diagonal(mass.into_data()),
    )?)
}

fn main() -> Result<(), Error> {
    let options = MatchOptions::default();
    let (pair, scorer) = figure::scored_figure_pair(&format!(", k = {}", options.basis.k))?;
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let dir: PathBuf =
        std::env::temp_dir().join(format!("bfm-precomputed-basis-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    for (mesh, name) in [(a, "a"), (b, "b")] {
        export_basis(mesh, options.basis.k, &dir, name)?;
    }
    let matcher = Matcher::from(options);
    let pa = matcher.prepare_with_basis(a, &import_basis(&dir, "a")?, 'A')?;
    let pb = matcher.prepare_with_basis(b, &import_basis(&dir, "b")?, 'B')?;
    std::fs::remove_dir_all(&dir)?;
    let imported = matcher.match_prepared(&pa, &pb, &mut Silent)?;
    let default = matcher.match_shapes(a, b, &mut Silent)?;

    for (name, result) in [
        ("the pipeline's own basis", &default),
        ("basis read from .npy", &imported),
    ] {
        println!(
            "{name:<26} final {:.4}",
            scorer.mean_error(&result.map, name)?
        );
    }
    let same = default
        .map
        .iter()
        .zip(imported.map.iter())
        .filter(|(x, y)| x == y)
        .count();
    println!("same image: {same} of {} vertices of A", a.n_vertices());
    Ok(())
}
