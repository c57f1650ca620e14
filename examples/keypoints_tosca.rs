//! Persistence-based keypoints matched automatically on TOSCA pairs, scored against the
//! ground truth.
//!
//! ```text
//! cargo run --release --example keypoints_tosca [-- DATA_DIR [N_PAIRS]]
//! ```
//!
//! `DATA_DIR` defaults to `../shared/data` (holding `TOSCA_Isometric/`), `N_PAIRS` to 20.
//! Pairs are taken round-robin over the classes of `TOSCA_Isometric/test_pairs.txt` (the
//! next unused line of each class in file order, class after class) so that every class is
//! represented; the first 20 lines alone would all be cats.
//!
//! For each pair: ANCWS basis with 60 eigenpairs, 6 keypoints per shape (default
//! [`KeypointParams`]), automatic matching ([`match_keypoints`], default weights). A
//! matched pair `(a, b)` is scored against the ground truth as follows: among the template
//! points `i`, those whose vertex `A.vts[i]` is geodesically closest to `a` (all ties) give
//! the candidate images `B.vts[i]`; the error is the smallest geodesic distance on B from
//! `b` to a candidate, divided by `√area(B)`. A match is correct if the error is at most
//! 0.05. The same is reported with the symmetric ground truth (`.sym.vts`) accepted as well
//! (the smaller of the two errors), since intrinsic matching cannot tell left from right.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

use bfm_descriptors::{
    detect_keypoints, match_keypoints, KeypointParams, MatchParams, ShapeContext,
};
use bfm_geodesic::{DistanceSolver, FastMarching, Source};
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_mesh::{PointMap, TriMesh};
use bfm_spectral::{Eigensolver, ShiftInvertLanczos, SpectralBasis};

/// Correct-match threshold on the error relative to √area.
const THRESHOLD: f64 = 0.05;

struct Shape {
    mesh: TriMesh,
    basis: SpectralBasis,
    fmm: FastMarching,
    vts: PointMap,
    sym: PointMap,
}

fn load(dir: &Path, name: &str) -> Result<Shape, Box<dyn Error>> {
    let mesh = bfm_io::read_mesh(dir.join(format!("{name}.off")))?;
    let n = Some(mesh.n_vertices());
    let vts = bfm_io::read_vts(dir.join(format!("corres/{name}.vts")), n)?;
    let sym = bfm_io::read_vts(dir.join(format!("corres/{name}.sym.vts")), n)?;
    let op = AreaNormalizedCotangent::default().assemble(&mesh)?;
    let basis = ShiftInvertLanczos::default().solve(&op, 60)?;
    let fmm = FastMarching::from_mesh(&mesh)?;
    Ok(Shape {
        mesh,
        basis,
        fmm,
        vts,
        sym,
    })
}

/// Round-robin selection over classes (name without trailing digits).
fn select_pairs(text: &str, count: usize) -> Vec<(String, String)> {
    let mut classes: Vec<(String, Vec<(String, String)>)> = Vec::new();
    for line in text.lines() {
        let mut fields = line.split_whitespace();
        let (Some(a), Some(b)) = (fields.next(), fields.next()) else {
            continue;
        };
        let class = a.trim_end_matches(|c: char| c.is_ascii_digit()).to_string();
        match classes.iter_mut().find(|c| c.0 == class) {
            Some(c) => c.1.push((a.into(), b.into())),
            None => classes.push((class, vec![(a.into(), b.into())])),
        }
    }
    let mut out = Vec::new();
    for round in 0.. {
        let before = out.len();
        for (_, pairs) in &classes {
            if out.len() < count {
                if let Some(p) = pairs.get(round) {
                    out.push(p.clone());
                }
            }
        }
        if out.len() == count || out.len() == before {
            break;
        }
    }
    out
}

/// Error of the match `(a, b)` against one ground truth (template → vertex lists).
fn error(b: &Shape, da: &[f64], db: &[f64], truth_a: &PointMap, truth_b: &PointMap) -> f64 {
    let (truth_a, truth_b) = (truth_a.as_slice(), truth_b.as_slice());
    let nearest = truth_a
        .iter()
        .map(|&v| da[v as usize])
        .fold(f64::INFINITY, f64::min);
    let best = truth_a
        .iter()
        .zip(truth_b)
        .filter(|(&va, _)| da[va as usize] <= nearest + 1e-12)
        .map(|(_, &vb)| db[vb as usize])
        .fold(f64::INFINITY, f64::min);
    best / b.mesh.total_area().sqrt()
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let data = PathBuf::from(args.get(1).map_or("../shared/data", String::as_str));
    let count: usize = args.get(2).map_or(Ok(20), |s| s.parse())?;
    let root = data.join("TOSCA_Isometric");
    let pairs = select_pairs(
        &std::fs::read_to_string(root.join("test_pairs.txt"))?,
        count,
    );
    let dir = root.join("vtx_5k");
    let params = KeypointParams::default();
    let match_params = MatchParams::default();
    println!("pair | keypoints A/B | matched | correct (direct) | correct (direct or symmetric) | seconds");
    let (mut matched, mut direct, mut either) = (0, 0, 0);
    let start = Instant::now();
    for (name_a, name_b) in &pairs {
        let t = Instant::now();
        let (a, b) = (load(&dir, name_a)?, load(&dir, name_b)?);
        let ca = ShapeContext::new(&a.mesh, &a.basis)?.with_geodesic(&a.fmm)?;
        let cb = ShapeContext::new(&b.mesh, &b.basis)?.with_geodesic(&b.fmm)?;
        let (ka, kb) = (
            detect_keypoints(&ca, &params)?,
            detect_keypoints(&cb, &params)?,
        );
        let matching = match_keypoints(&ca, &ka, &cb, &kb, &match_params)?;
        let (mut ok_direct, mut ok_either) = (0, 0);
        for (va, vb) in matching.vertex_pairs(&ka.vertices(), &kb.vertices()) {
            let da = a.fmm.distances(&[Source::vertex(va)])?;
            let db = b.fmm.distances(&[Source::vertex(vb)])?;
            let e_direct = error(&b, &da, &db, &a.vts, &b.vts);
            let e_sym = error(&b, &da, &db, &a.vts, &b.sym);
            ok_direct += usize::from(e_direct <= THRESHOLD);
            ok_either += usize::from(e_direct.min(e_sym) <= THRESHOLD);
        }
        println!(
            "{name_a}-{name_b} | {}/{} | {} | {ok_direct} | {ok_either} | {:.1}",
            ka.len(),
            kb.len(),
            matching.pairs.len(),
            t.elapsed().as_secs_f64()
        );
        matched += matching.pairs.len();
        direct += ok_direct;
        either += ok_either;
    }
    println!(
        "total over {} pairs: {matched} matched keypoints, {direct} within {THRESHOLD}·√area of the ground truth ({:.1}%), {either} accepting the symmetric ground truth ({:.1}%); {:.1} s",
        pairs.len(),
        100.0 * direct as f64 / matched.max(1) as f64,
        100.0 * either as f64 / matched.max(1) as f64,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
