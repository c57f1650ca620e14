//! Midpoint subdivision of a mesh file, for the scale benchmark (`bench/scale.sh`): every
//! triangle split into four, `TIMES` times. The surface is unchanged and the original
//! vertices keep their indices (the new ones come after them), so a ground truth on the
//! original vertices stays valid.
//!
//! ```text
//! cargo run --release --example subdivide -- IN.off OUT.off TIMES
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output, times] = args.as_slice() else {
        eprintln!("usage: subdivide IN OUT TIMES (mesh files: .off, .ply or .obj)");
        return ExitCode::FAILURE;
    };
    let Ok(times) = times.parse::<u32>() else {
        eprintln!("subdivide: TIMES must be a count, not {times:?}");
        return ExitCode::FAILURE;
    };
    let mut mesh = match bfm_io::read_mesh(input) {
        Ok(mesh) => mesh,
        Err(e) => {
            eprintln!("subdivide: {e}");
            return ExitCode::FAILURE;
        }
    };
    for _ in 0..times {
        mesh = mesh.subdivide_midpoint();
    }
    if let Err(e) = bfm_io::write_mesh(output, &mesh) {
        eprintln!("subdivide: {e}");
        return ExitCode::FAILURE;
    }
    println!("{output}: {} vertices", mesh.n_vertices());
    ExitCode::SUCCESS
}
