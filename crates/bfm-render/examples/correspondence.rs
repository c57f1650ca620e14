//! Renders a benchmark pair side by side, shape A colored through the ground truth from
//! shape B's position colors, and prints how long rendering took.
//!
//! ```sh
//! cargo run --release -p bfm-render --example correspondence -- \
//!     [DATA_DIR] [A] [B] [OUT.png] [side|principal]
//! ```
//!
//! Defaults: `../shared/data/TOSCA_Isometric/vtx_5k`, `cat0`, `cat1`,
//! `render_check.png`. `DATA_DIR` holds `A.off`, `B.off` and `corres/A.vts`,
//! `corres/B.vts` (1-based, one line per template point: `A.vts[i]` ↔ `B.vts[i]`).
//! Vertices of A that no template point reaches are dark gray. The view is `side` (looking
//! along -x with z up, TOSCA's frame, one camera for both shapes) or `principal` (each
//! shape along its own smallest principal axis).

use std::error::Error;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use bfm_io::{read_mesh, read_vts};
use bfm_mesh::Vector3;
use bfm_render::{
    position_colors, render_side_by_side, transfer_colors_by_pairs, RenderOptions, ViewDirection,
    UNMATCHED,
};

/// Timed repetitions of each render.
const RUNS: usize = 5;

/// The result of `f` and its fastest wall-clock time over `runs` (at least one) calls.
fn fastest_of<T, E>(runs: usize, mut f: impl FnMut() -> Result<T, E>) -> Result<(T, Duration), E> {
    let start = Instant::now();
    let mut result = f()?;
    let mut best = start.elapsed();
    for _ in 1..runs {
        let start = Instant::now();
        result = f()?;
        best = best.min(start.elapsed());
    }
    Ok((result, best))
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "../shared/data/TOSCA_Isometric/vtx_5k".into()),
    );
    let name_a = args.next().unwrap_or_else(|| "cat0".into());
    let name_b = args.next().unwrap_or_else(|| "cat1".into());
    let out = PathBuf::from(args.next().unwrap_or_else(|| "render_check.png".into()));

    let a = read_mesh(dir.join(format!("{name_a}.off")))?;
    let b = read_mesh(dir.join(format!("{name_b}.off")))?;
    let vts_a = read_vts(
        dir.join(format!("corres/{name_a}.vts")),
        Some(a.n_vertices()),
    )?;
    let vts_b = read_vts(
        dir.join(format!("corres/{name_b}.vts")),
        Some(b.n_vertices()),
    )?;
    if vts_a.len() != vts_b.len() {
        return Err(format!(
            "{name_a}.vts has {} template points, {name_b}.vts {}",
            vts_a.len(),
            vts_b.len()
        )
        .into());
    }
    let pairs: Vec<(u32, u32)> = (vts_a.as_slice().iter().copied())
        .zip(vts_b.as_slice().iter().copied())
        .collect();

    let colors_b = position_colors(&b);
    let colors_a = transfer_colors_by_pairs(&colors_b, &pairs, a.n_vertices(), UNMATCHED)?;
    let unmatched = colors_a.iter().filter(|&&c| c == UNMATCHED).count();

    let options = match args.next().as_deref() {
        // Each shape along its own smallest principal axis, filling its tile.
        Some("principal") => RenderOptions {
            view: ViewDirection::Principal,
            same_view: false,
            ..RenderOptions::default()
        },
        // TOSCA's frame: z up, the body along y; seen from the side, one camera for both.
        None | Some("side") => RenderOptions {
            view: ViewDirection::Along {
                forward: -Vector3::x(),
                up: Vector3::z(),
            },
            ..RenderOptions::default()
        },
        Some(other) => return Err(format!("unknown view {other:?}: side or principal").into()),
    };
    let (tile_width, tile_height) = (800, 600);
    let (single, single_time) = fastest_of(RUNS, || {
        render_side_by_side(&[(&b, &colors_b)], tile_width, tile_height, &options)
    })?;
    let pair = [(&a, &colors_a[..]), (&b, &colors_b[..])];
    let (image, pair_time) = fastest_of(RUNS, || {
        render_side_by_side(&pair, tile_width, tile_height, &options)
    })?;
    image.write_png(&out)?;

    println!(
        "{name_a}: {} vertices ({unmatched} not reached by the ground truth), {name_b}: {} vertices",
        a.n_vertices(),
        b.n_vertices()
    );
    println!(
        "render {name_b} alone at {tile_width}x{tile_height} ({}x{} supersampling, best of {RUNS}): {:.1} ms, {} pixels covered",
        options.supersampling,
        options.supersampling,
        single_time.as_secs_f64() * 1e3,
        single.count_not(options.background)
    );
    println!(
        "render the pair at {}x{} (best of {RUNS}): {:.1} ms -> {}",
        image.width(),
        image.height(),
        pair_time.as_secs_f64() * 1e3,
        out.display()
    );
    Ok(())
}
