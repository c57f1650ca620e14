//! The geodesic cache: memory, disk round trip, stale files recomputed.

mod common;

use bfm_eval::{CacheSource, GeodesicCache, GeodesicRows, Shape};
use common::{grid, grid_shape, temp_dir};

fn last_source(cache: &GeodesicCache) -> CacheSource {
    cache.events().last().unwrap().source.clone()
}

#[test]
fn rows_come_from_memory_then_disk() {
    let dir = temp_dir("cache-round-trip");
    let shape = grid_shape("b", 7, 5, 0.5);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let computed = cache.rows(&shape).unwrap().clone();
    assert_eq!(last_source(&cache), CacheSource::Computed);
    assert!(cache.path_for("b").is_file());
    assert_eq!(computed.sources().len(), 35);
    assert!((computed.distance(0, 6).unwrap() - 3.0).abs() < 1e-6);

    assert_eq!(cache.rows(&shape).unwrap(), &computed);
    assert_eq!(last_source(&cache), CacheSource::Memory);

    // A new cache object (a new process) reads the file: bit-identical rows.
    let mut again = GeodesicCache::new(&dir).unwrap();
    assert_eq!(again.rows(&shape).unwrap(), &computed);
    assert_eq!(last_source(&again), CacheSource::Disk);
    let from_file = GeodesicRows::read(&again.path_for("b"), "b")
        .unwrap()
        .unwrap();
    assert_eq!(from_file, computed);

    // Another shape evicts the first from memory; asking for it again reads the file.
    let other = grid_shape("c", 4, 4, 1.0);
    again.rows(&other).unwrap();
    again.rows(&shape).unwrap();
    assert_eq!(last_source(&again), CacheSource::Disk);
    let events = again.events();
    assert_eq!(events.len(), 3);
    assert_eq!(events[1].rows, 16);
    assert!(events.iter().all(|e| e.seconds >= 0.0));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn assert_recomputed(cache: &mut GeodesicCache, shape: &Shape, reason: &str) {
    let mut fresh = GeodesicCache::new(cache.dir()).unwrap();
    let rows = fresh.rows(shape).unwrap().clone();
    match last_source(&fresh) {
        CacheSource::Recomputed(why) => assert!(why.contains(reason), "{why}"),
        other => panic!("expected a recomputation ({reason}), got {other}"),
    }
    assert_eq!(
        rows,
        GeodesicRows::compute(&shape.name, &shape.mesh, &shape.ground_truth_vertices()).unwrap()
    );
    // The file now holds the new rows.
    fresh.rows(&grid_shape("unrelated", 3, 3, 1.0)).unwrap();
    fresh.rows(shape).unwrap();
    assert_eq!(last_source(&fresh), CacheSource::Disk);
    *cache = fresh;
}

#[test]
fn stale_or_corrupt_files_are_recomputed() {
    let dir = temp_dir("cache-stale");
    let shape = grid_shape("s", 6, 4, 1.0);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    cache.rows(&shape).unwrap();

    // Same name, one vertex moved: the mesh checksum differs.
    let mut moved = shape.mesh.vertices().to_vec();
    moved[7].z = 0.25;
    let bent = Shape::new(
        "s",
        shape.mesh.with_vertices(moved).unwrap(),
        shape.vts.clone(),
        shape.sym_vts.clone(),
    )
    .unwrap();
    assert_recomputed(&mut cache, &bent, "different mesh");

    // Same name, another vertex count.
    let bigger = grid_shape("s", 7, 4, 1.0);
    assert_recomputed(&mut cache, &bigger, "vertices");

    // Same mesh, other ground truth: other source vertices.
    let n = bigger.mesh.n_vertices();
    let fewer = Shape::new("s", bigger.mesh.clone(), common::map([0, 3, 9], n), None).unwrap();
    assert_recomputed(&mut cache, &fewer, "ground-truth vertices");

    // A truncated file, and a file that is not a rows file at all.
    let path = cache.path_for("s");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() - 3]).unwrap();
    assert_recomputed(&mut cache, &fewer, "bytes");
    std::fs::write(&path, b"hello").unwrap();
    assert_recomputed(&mut cache, &fewer, "not a geodesic rows file");

    // Bytes overwritten inside the distances (a huge value in place of a distance): the
    // checksum no longer matches.
    let mut bytes = std::fs::read(&path).unwrap();
    let at = bytes.len() - 4 * 5;
    bytes[at..at + 4].copy_from_slice(&6.7e33f32.to_le_bytes());
    std::fs::write(&path, &bytes).unwrap();
    assert_recomputed(&mut cache, &fewer, "checksum");

    // A file of the first format version (no checksum).
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[..8].copy_from_slice(b"BFMGEOD1");
    std::fs::write(&path, &bytes).unwrap();
    assert_recomputed(&mut cache, &fewer, "earlier version");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn memory_copy_is_not_reused_for_a_changed_mesh() {
    let dir = temp_dir("cache-memory");
    let shape = grid_shape("m", 5, 5, 1.0);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    cache.rows(&shape).unwrap();
    let other_mesh = Shape::new("m", grid(5, 5, 2.0), shape.vts.clone(), None).unwrap();
    let rows = cache.rows(&other_mesh).unwrap();
    assert!((rows.distance(0, 4).unwrap() - 8.0).abs() < 1e-6);
    assert!(matches!(last_source(&cache), CacheSource::Recomputed(_)));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_listener_hears_every_request_with_its_reason() {
    use std::sync::{Arc, Mutex};
    let dir = temp_dir("cache-listener");
    let shape = grid_shape("l", 4, 3, 1.0);
    GeodesicCache::new(&dir).unwrap().rows(&shape).unwrap();
    std::fs::write(dir.join("l.geodesic.bin"), b"BFMGEOD1 and more").unwrap();
    let heard = Arc::new(Mutex::new(Vec::new()));
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let sink = Arc::clone(&heard);
    cache.on_event(move |e| sink.lock().unwrap().push(e.source.clone()));
    cache.rows(&shape).unwrap();
    cache.rows(&shape).unwrap();
    let heard = heard.lock().unwrap();
    assert_eq!(heard.len(), 2);
    assert!(matches!(&heard[0], CacheSource::Recomputed(why) if why.contains("earlier version")));
    assert_eq!(heard[1], CacheSource::Memory);
    std::fs::remove_dir_all(&dir).unwrap();
}
