//! Reads every benchmark mesh (TOSCA_Isometric and FAUST, `vtx_5k/*.off`) and its `.vts`
//! ground truth with `bfm-io`, and times it against a naive reader in the same run
//! (`read_to_string` + `split_whitespace` + `str::parse`, the usual quick approach).
//!
//! ```text
//! cargo run --release --example read_all -- [DATA_DIR]   # default ../shared/data
//! ```
//!
//! Files are read once untimed to warm the page cache; each timing is the best of
//! `ROUNDS` passes over all files and includes reading the file from the cache. Besides
//! wall-clock time it reports the CPU time of the thread (Linux `/proc/thread-self/schedstat`),
//! which stays meaningful on a machine shared with other jobs.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bfm_io::{read_mesh, read_vts};
use bfm_mesh::{Point3, TriMesh};

const ROUNDS: usize = 5;
const COLLECTIONS: [&str; 2] = ["TOSCA_Isometric", "FAUST"];

fn main() -> Result<(), Box<dyn Error>> {
    let data = PathBuf::from(std::env::args().nth(1).unwrap_or("../shared/data".into()));
    let meshes = mesh_paths(&data)?;
    if meshes.is_empty() {
        return Err(format!("no vtx_5k/*.off meshes under {}", data.display()).into());
    }

    // Warm-up pass, also the correctness check of both readers.
    let mut total_vertices = 0;
    let mut total_faces = 0;
    let mut total_entries = 0;
    for path in &meshes {
        let mesh = read_mesh(path)?;
        if naive_off(path)? != mesh {
            return Err(format!("naive reader disagrees on {}", path.display()).into());
        }
        let vts = read_vts(vts_path(path), Some(mesh.n_vertices()))?;
        total_vertices += mesh.n_vertices();
        total_faces += mesh.n_faces();
        total_entries += vts.len();
    }
    let cat0 = read_mesh(data.join("TOSCA_Isometric/vtx_5k/cat0.off"))?;
    println!(
        "cat0.off: {} vertices, {} faces (expected 5000, 9996)",
        cat0.n_vertices(),
        cat0.n_faces()
    );
    if (cat0.n_vertices(), cat0.n_faces()) != (5000, 9996) {
        return Err("cat0.off has unexpected counts".into());
    }
    println!(
        "{} meshes: {total_vertices} vertices, {total_faces} faces; {total_entries} .vts entries",
        meshes.len()
    );

    let n = meshes.len() as f64;
    let report = |name: &str, (wall, cpu): (Duration, Option<Duration>)| {
        let ms = |t: Duration| t.as_secs_f64() * 1e3;
        let cpu = cpu.map_or("n/a".to_string(), |c| {
            format!("{:.2} ms ({:.1} µs/mesh)", ms(c), ms(c) * 1e3 / n)
        });
        println!(
            "{name:<26} wall {:>8.2} ms ({:>7.1} µs/mesh)   cpu {cpu}",
            ms(wall),
            ms(wall) * 1e3 / n
        );
    };
    let ours = best_of(|| {
        for path in &meshes {
            read_mesh(path)?;
        }
        Ok(())
    })?;
    let naive = best_of(|| {
        for path in &meshes {
            naive_off(path)?;
        }
        Ok(())
    })?;
    let vts = best_of(|| {
        for path in &meshes {
            read_vts(vts_path(path), None)?;
        }
        Ok(())
    })?;
    report("bfm-io read_mesh (.off)", ours);
    report("naive str::parse (.off)", naive);
    report("bfm-io read_vts (.vts)", vts);
    let speedup = match (naive.1, ours.1) {
        (Some(a), Some(b)) => a.as_secs_f64() / b.as_secs_f64(),
        _ => naive.0.as_secs_f64() / ours.0.as_secs_f64(),
    };
    println!("bfm-io read_mesh is {speedup:.2}x as fast as the naive reader (CPU time)");
    Ok(())
}

/// All `vtx_5k/*.off` files of both collections, sorted.
fn mesh_paths(data: &Path) -> Result<Vec<PathBuf>, Box<dyn Error>> {
    let mut paths = Vec::new();
    for collection in COLLECTIONS {
        let dir = data.join(collection).join("vtx_5k");
        let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?
            .map(|entry| entry.map(|e| e.path()))
            .collect::<Result<_, _>>()?;
        found.retain(|p| p.extension().is_some_and(|e| e == "off"));
        found.sort();
        paths.extend(found);
    }
    Ok(paths)
}

/// `DIR/NAME.off` → `DIR/corres/NAME.vts`.
fn vts_path(mesh: &Path) -> PathBuf {
    let name = mesh.file_stem().unwrap_or_default();
    let dir = mesh.parent().unwrap_or(Path::new("."));
    dir.join("corres").join(name).with_extension("vts")
}

/// The fastest of `ROUNDS` runs of `pass`: wall-clock and (if available) CPU time.
fn best_of(
    mut pass: impl FnMut() -> Result<(), Box<dyn Error>>,
) -> Result<(Duration, Option<Duration>), Box<dyn Error>> {
    let mut wall = Duration::MAX;
    let mut cpu: Option<Duration> = None;
    for _ in 0..ROUNDS {
        let (start, start_cpu) = (Instant::now(), thread_cpu_time());
        pass()?;
        wall = wall.min(start.elapsed());
        if let (Some(a), Some(b)) = (start_cpu, thread_cpu_time()) {
            cpu = Some(cpu.map_or(b - a, |c| c.min(b - a)));
        }
    }
    Ok((wall, cpu))
}

/// CPU time of the current thread in nanoseconds from Linux schedstat, if available.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanos = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(nanos))
}

/// The naive peer: plain OFF with triangle faces, no comments, `str::parse` per token.
fn naive_off(path: &Path) -> Result<TriMesh, Box<dyn Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut tokens = text.split_whitespace();
    let mut next = || tokens.next().ok_or("truncated OFF file");
    if next()? != "OFF" {
        return Err("not an OFF file".into());
    }
    let nv: usize = next()?.parse()?;
    let nf: usize = next()?.parse()?;
    next()?;
    let mut vertices = Vec::with_capacity(nv);
    for _ in 0..nv {
        vertices.push(Point3::new(
            next()?.parse()?,
            next()?.parse()?,
            next()?.parse()?,
        ));
    }
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nf {
        if next()? != "3" {
            return Err("naive reader handles triangles only".into());
        }
        faces.push([next()?.parse()?, next()?.parse()?, next()?.parse()?]);
    }
    Ok(TriMesh::new(vertices, faces)?)
}
