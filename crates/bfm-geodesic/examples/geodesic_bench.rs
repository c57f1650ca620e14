//! Geodesic benchmark: fast marching (both update rules), Dijkstra and the heat method on an
//! OFF mesh and its midpoint subdivisions, plus the full distance matrix of the first mesh.
//!
//! Writes the meshes and distance fields (raw little-endian) to an output directory for
//! `bench/geodesic_compare.sh`, which times potpourri3d on the same sources and compares.
//! Per-source times are the best of [`REPEATS`] passes over the sources on one thread, as
//! wall-clock and as the thread's CPU time (Linux's `schedstat`, which may count in
//! scheduler ticks: use enough sources; other processes on a loaded machine inflate the
//! wall-clock more than the CPU time); the matrix time is the best of [`REPEATS`] runs.
//!
//! ```sh
//! cargo run --release -p bfm-geodesic --example geodesic_bench -- MESH.off OUT_DIR [LEVELS] [SOURCES] [MATRIX=1|0]
//! ```

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

use bfm_geodesic::{
    distance_matrix, Dijkstra, DistanceSolver, FastMarching, FastMarchingOptions, HeatMethod,
    Source, UpdateRule, DEFAULT_MEMORY_LIMIT,
};
use bfm_mesh::{Point3, TriMesh};

/// Minimal OFF reader (triangles only), private to this example.
fn read_off(path: &Path) -> Result<TriMesh, Box<dyn Error>> {
    let text = fs::read_to_string(path)?;
    let mut tokens = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(str::split_whitespace);
    if tokens.next() != Some("OFF") {
        return Err("not an OFF file".into());
    }
    let mut next = || tokens.next().ok_or("truncated OFF file");
    let nv: usize = next()?.parse()?;
    let nf: usize = next()?.parse()?;
    next()?; // edge count
    let mut vertices = Vec::with_capacity(nv);
    for _ in 0..nv {
        let c: [f64; 3] = [next()?.parse()?, next()?.parse()?, next()?.parse()?];
        vertices.push(Point3::from(c));
    }
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nf {
        if next()? != "3" {
            return Err("only triangle faces are supported".into());
        }
        faces.push([next()?.parse()?, next()?.parse()?, next()?.parse()?]);
    }
    Ok(TriMesh::new(vertices, faces)?)
}

fn write_raw(path: &Path, bytes: impl Iterator<Item = u8>) -> Result<(), Box<dyn Error>> {
    let data: Vec<u8> = bytes.collect();
    fs::File::create(path)?.write_all(&data)?;
    Ok(())
}

/// Timed passes: per-source times and the full matrix are the best of this many.
const REPEATS: usize = 3;

/// CPU time of the calling thread in seconds (`None` where `/proc` does not report it).
fn thread_cpu_seconds() -> Option<f64> {
    let stat = fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = stat.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Per-source seconds of the best pass, wall-clock and CPU (NaN when unavailable).
#[derive(Debug, Clone, Copy)]
struct PerSource {
    wall: f64,
    cpu: f64,
}

/// Solves from each source on one thread, [`REPEATS`] times; returns the best per-source
/// times and the fields.
fn time_solves<S: DistanceSolver>(
    solver: &S,
    sources: &[usize],
) -> Result<(PerSource, Vec<f64>), Box<dyn Error>> {
    let n = solver.n_vertices();
    let mut workspace = solver.workspace();
    let mut all = vec![0.0; sources.len() * n];
    let mut best = PerSource {
        wall: f64::INFINITY,
        cpu: f64::INFINITY,
    };
    for _ in 0..REPEATS {
        let (start, cpu0) = (Instant::now(), thread_cpu_seconds());
        for (row, &v) in all.chunks_mut(n).zip(sources) {
            solver.solve_into(&mut workspace, &[Source::vertex(v)], row)?;
        }
        let k = sources.len() as f64;
        best.wall = best.wall.min(start.elapsed().as_secs_f64() / k);
        let cpu = match (cpu0, thread_cpu_seconds()) {
            (Some(a), Some(b)) => (b - a) / k,
            _ => f64::NAN,
        };
        best.cpu = best.cpu.min(cpu);
    }
    Ok((best, all))
}

/// `name_per_source=… name_cpu_per_source=…` for the summary line.
fn per_source_fields(name: &str, t: PerSource) -> String {
    format!(
        " {name}_per_source={:.6} {name}_cpu_per_source={:.6}",
        t.wall, t.cpu
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        return Err(
            "usage: geodesic_bench MESH.off OUT_DIR [LEVELS=1] [SOURCES=100] [MATRIX=1|0]".into(),
        );
    }
    let out = Path::new(&args[2]);
    let levels: usize = args.get(3).map_or(Ok(1), |s| s.parse())?;
    let n_sources: usize = args.get(4).map_or(Ok(100), |s| s.parse())?;
    let with_matrix = args.get(5).map_or(true, |s| s != "0");
    fs::create_dir_all(out)?;
    let mut mesh = read_off(Path::new(&args[1]))?;
    let threads = rayon::current_num_threads();
    let mut summary = String::new();
    for level in 0..=levels {
        if level > 0 {
            mesh = mesh.subdivide_midpoint();
        }
        let n = mesh.n_vertices();
        let sources: Vec<usize> = (0..n_sources.min(n))
            .map(|i| i * n / n_sources.min(n))
            .collect();
        let tag = format!("level{level}");
        write_raw(
            &out.join(format!("{tag}_V.bin")),
            mesh.vertices()
                .iter()
                .flat_map(|p| [p.x, p.y, p.z])
                .flat_map(f64::to_le_bytes),
        )?;
        write_raw(
            &out.join(format!("{tag}_F.bin")),
            mesh.faces().iter().flatten().flat_map(|i| i.to_le_bytes()),
        )?;
        write_raw(
            &out.join(format!("{tag}_sources.bin")),
            sources.iter().flat_map(|&v| (v as u32).to_le_bytes()),
        )?;
        let intrinsic = mesh.intrinsic();
        let mut line = format!(
            "{tag} n={n} faces={} sources={}",
            mesh.n_faces(),
            sources.len()
        );
        for (name, rule) in [
            ("fmm", UpdateRule::PointSource),
            ("fmm_planar", UpdateRule::PlanarFront),
        ] {
            let t0 = Instant::now();
            let options = FastMarchingOptions {
                update: rule,
                ..Default::default()
            };
            let fmm = FastMarching::with_options(&intrinsic, options)?;
            let build = t0.elapsed().as_secs_f64();
            let (per_source, d) = time_solves(&fmm, &sources)?;
            write_raw(
                &out.join(format!("{tag}_{name}.bin")),
                d.into_iter().flat_map(f64::to_le_bytes),
            )?;
            let stats = fmm.unfold_stats();
            line += &format!(
                " {name}_build={build:.6}{} obtuse={} unfolded={}",
                per_source_fields(name, per_source),
                stats.obtuse,
                stats.unfolded
            );
            if rule == UpdateRule::PointSource && level == 0 && with_matrix {
                let mut secs = f64::INFINITY;
                let mut all = None;
                for _ in 0..REPEATS {
                    let t0 = Instant::now();
                    all = Some(distance_matrix(&fmm, DEFAULT_MEMORY_LIMIT)?);
                    secs = secs.min(t0.elapsed().as_secs_f64());
                }
                let all = all.ok_or("no matrix run")?;
                let asym = (0..n)
                    .step_by(7)
                    .flat_map(|i| (0..i).step_by(5).map(move |j| (i, j)))
                    .map(|(i, j)| {
                        let (a, b) = (all.get(i, j) as f64, all.get(j, i) as f64);
                        (a - b).abs() / a.max(b)
                    })
                    .fold(0.0, f64::max);
                line += &format!(
                    " matrix={secs:.4} matrix_threads={threads} matrix_asymmetry={asym:.3e}"
                );
            }
        }
        let t0 = Instant::now();
        let dijkstra = Dijkstra::new(&intrinsic)?;
        let build = t0.elapsed().as_secs_f64();
        let (per_source, _) = time_solves(&dijkstra, &sources)?;
        line += &format!(
            " dijkstra_build={build:.6}{}",
            per_source_fields("dijkstra", per_source)
        );
        let t0 = Instant::now();
        let heat = HeatMethod::new(&intrinsic)?;
        let build = t0.elapsed().as_secs_f64();
        let (per_source, d) = time_solves(&heat, &sources)?;
        write_raw(
            &out.join(format!("{tag}_heat.bin")),
            d.into_iter().flat_map(f64::to_le_bytes),
        )?;
        line += &format!(
            " heat_build={build:.6}{}",
            per_source_fields("heat", per_source)
        );
        println!("{line}");
        summary += &line;
        summary.push('\n');
    }
    fs::write(out.join("rust_summary.txt"), summary)?;
    Ok(())
}
