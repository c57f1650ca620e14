//! Dataset folders, map folders and the reports, on a small generated dataset.

mod common;

use bfm_eval::{
    csv_string, discover_map_folders, json_string, plot_mr_curves, score_map_folders,
    summary_table, write_csv, write_json, Curve, Dataset, EvalError, GeodesicCache, IndexBase,
    LegendCorner, LinePlot, MapFolder, Pair, PairRecord, PairSelection, PLOT_SIZE,
};
use bfm_mesh::PointMap;
use common::{grid_shape, mirror, temp_dir, write_dataset};

const NX: usize = 6;
const N: usize = 24;

fn dataset(tag: &str) -> std::path::PathBuf {
    let dir = temp_dir(tag);
    let shapes = [
        grid_shape("g0", NX, 4, 1.0),
        grid_shape("g1", NX, 4, 1.0),
        grid_shape("g2", NX, 4, 1.0),
    ];
    let refs: Vec<_> = shapes.iter().collect();
    write_dataset(&dir, &refs, "g0\tg1\ng1\tg2\n\ng2\tg0\n");
    dir
}

fn write_map_1based(path: &std::path::Path, map: &PointMap) {
    let file = std::fs::File::create(path).unwrap();
    bfm_io::correspondence::write(file, map, bfm_io::IndexBase::One).unwrap();
}

#[test]
fn dataset_lists_pairs_and_loads_shapes() {
    let dir = dataset("dataset");
    let ds = Dataset::open(&dir).unwrap();
    assert_eq!(ds.pairs().len(), 3);
    assert_eq!(ds.pairs()[1], Pair::new("g1", "g2"));
    let s = ds.load_shape("g1").unwrap();
    assert_eq!(s.vts, PointMap::identity(N));
    assert_eq!(s.sym_vts, Some(mirror(NX, N)));
    let sel: PairSelection = "every:2".parse().unwrap();
    assert_eq!(
        sel.apply(ds.pairs()),
        vec![Pair::new("g0", "g1"), Pair::new("g2", "g0")]
    );

    // No symmetric file: no symmetric truth.
    std::fs::remove_file(ds.sym_vts_path("g2")).unwrap();
    assert!(ds.load_shape("g2").unwrap().sym_vts.is_none());

    let err = ds.load_shape("nope").unwrap_err();
    assert!(matches!(err, EvalError::UnknownShape { .. }));
    assert!(err.to_string().contains("nope.off"), "{err}");
    assert!(matches!(
        ds.load_shape("../x").unwrap_err(),
        EvalError::UnknownShape { .. }
    ));

    // Ground truth out of range: the .vts file and line are named.
    std::fs::write(ds.vts_path("g1"), "1\n25\n").unwrap();
    let err = ds.load_shape("g1").unwrap_err().to_string();
    assert!(
        err.contains("g1.vts:2") && err.contains("24 vertices"),
        "{err}"
    );
    // Symmetric truth of another length.
    bfm_io::write_vts(ds.vts_path("g1"), &PointMap::identity(3)).unwrap();
    let err = ds.load_shape("g1").unwrap_err().to_string();
    assert!(
        err.contains("g1.sym.vts") && err.contains("24 points"),
        "{err}"
    );

    // Malformed pair lists.
    std::fs::write(dir.join("test_pairs.txt"), "g0\tg1\ng1 g2 g0\n").unwrap();
    let err = Dataset::open(&dir).unwrap_err();
    assert!(
        matches!(err, EvalError::BadPairLine { line: 2, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("test_pairs.txt:2"), "{err}");
    std::fs::write(dir.join("test_pairs.txt"), "\n\n").unwrap();
    assert!(matches!(
        Dataset::open(&dir).unwrap_err(),
        EvalError::NoPairs { .. }
    ));
    std::fs::remove_file(dir.join("test_pairs.txt")).unwrap();
    let err = Dataset::open(&dir).unwrap_err().to_string();
    assert!(err.contains("test_pairs.txt"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn map_folders_are_scored_and_reported() {
    let dir = dataset("maps");
    let ds = Dataset::open(&dir).unwrap();
    let maps = dir.join("maps");
    for (method, map) in [
        ("exact", PointMap::identity(N)),
        ("mirrored", mirror(NX, N)),
    ] {
        let folder = maps.join(method);
        std::fs::create_dir_all(&folder).unwrap();
        for p in ds.pairs() {
            write_map_1based(&folder.join(p.map_file_name()), &map);
        }
    }
    std::fs::create_dir_all(maps.join("empty")).unwrap();
    let folders = discover_map_folders(&maps).unwrap();
    let names: Vec<&str> = folders.iter().map(|f| f.method.as_str()).collect();
    assert_eq!(names, ["exact", "mirrored"]);
    // A folder of map files is one method named after it.
    let single = discover_map_folders(maps.join("exact")).unwrap();
    assert_eq!(single, vec![MapFolder::new("exact", maps.join("exact"))]);
    assert!(matches!(
        discover_map_folders(maps.join("empty")).unwrap_err(),
        EvalError::NoMaps { .. }
    ));

    let cache_dir = dir.join("cache");
    let mut cache = GeodesicCache::new(&cache_dir).unwrap();
    let mut seen = 0;
    let records = score_map_folders(
        &ds,
        ds.pairs(),
        &folders,
        IndexBase::One,
        &mut cache,
        |_| seen += 1,
    )
    .unwrap();
    assert_eq!((records.len(), seen), (6, 6));
    // Ordered by folder, then pair list; each target's rows computed once.
    assert_eq!(records[0].method, "exact");
    assert_eq!(records[2].pair, Pair::new("g2", "g0"));
    assert_eq!(cache.events().len(), 3);
    for r in &records[..3] {
        assert_eq!(r.score.direct.mean, 0.0);
    }
    // Mirrored on a 6-wide grid of area 15: |5 - 2x| / sqrt(15), mean 3 / sqrt(15).
    for r in &records[3..] {
        assert!((r.score.direct.mean - 3.0 / 15f64.sqrt()).abs() < 1e-6);
        assert_eq!(r.score.symmetric.as_ref().unwrap().mean, 0.0);
    }

    // Reading the 1-based files as 0-based shifts every entry: the last is out of range.
    let err = score_map_folders(
        &ds,
        ds.pairs(),
        &folders,
        IndexBase::Zero,
        &mut cache,
        |_| (),
    )
    .unwrap_err();
    // Pairs are visited grouped by target: g2 → g0 comes first.
    let msg = err.to_string();
    assert!(
        msg.contains("exact/g2_g0.map:24: entry 23 is vertex 24 (0-based)"),
        "{msg}"
    );

    reports_are_written(&dir, records);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_map_files_name_the_file() {
    let dir = dataset("malformed");
    let ds = Dataset::open(&dir).unwrap();
    let folder = MapFolder::new("m", dir.join("m"));
    std::fs::create_dir_all(&folder.dir).unwrap();
    let pair = Pair::new("g0", "g1");
    let mut cache = GeodesicCache::new(dir.join("cache")).unwrap();
    let run = |cache: &mut GeodesicCache| {
        score_map_folders(
            &ds,
            std::slice::from_ref(&pair),
            std::slice::from_ref(&folder),
            IndexBase::One,
            cache,
            |_| (),
        )
        .unwrap_err()
    };

    let err = run(&mut cache);
    assert!(matches!(err, EvalError::MissingMap { .. }), "{err}");
    assert!(err.to_string().contains("g0_g1.map"), "{err}");
    // Found missing before any geodesic distance was computed.
    assert!(cache.events().is_empty(), "{:?}", cache.events());

    let path = folder.path(&pair);
    for (text, expected) in [
        (
            "1\n2\nx\n",
            "g0_g1.map:3: expected a vertex number, found `x`",
        ),
        (
            "1\n0\n",
            "g0_g1.map:2: entry 1 is vertex 0, but the file is 1-based",
        ),
        (
            "1\n25\n",
            "g0_g1.map:2: entry 1 is vertex 25 (1-based), but the target has 24 vertices",
        ),
        ("", "the correspondence file has no entries"),
        ("1 2\n", "one vertex number per line"),
    ] {
        std::fs::write(&path, text).unwrap();
        let err = run(&mut cache).to_string();
        assert!(err.contains(expected), "{text:?}: {err}");
    }
    write_map_1based(&path, &PointMap::identity(23));
    let err = run(&mut cache);
    assert!(
        matches!(
            err,
            EvalError::MapLength {
                found: 23,
                expected: 24,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("g0_g1.map"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn reports_are_written(dir: &std::path::Path, mut records: Vec<PairRecord>) {
    records[0].seconds = vec![("spectrum".into(), 1.5), ("solve".into(), 0.5)];
    records[1].seconds = vec![("spectrum".into(), 2.0)];
    let csv = csv_string(&records);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7);
    assert_eq!(
        lines[0],
        "method,pair_a,pair_b,direct,symmetric,mr_0,mr_0.025,mr_0.05,mr_0.1,mr_0.25,seconds_spectrum,seconds_solve"
    );
    assert_eq!(lines[1], "exact,g0,g1,0,0,1,1,1,1,1,1.5,0.5");
    assert_eq!(lines[2], "exact,g1,g2,0,0,1,1,1,1,1,2,");
    assert!(lines[4].starts_with("mirrored,g0,g1,0.77"), "{}", lines[4]);

    let json = json_string(&records);
    assert!(json.contains("\"mr_radii\": [0, 0.025, 0.05, 0.1, 0.25]"));
    assert_eq!(json.matches("\"method\": \"exact\"").count(), 4); // 3 records + summary
    assert_eq!(json.matches("\"curve\": [").count(), 6 * 2 + 2);
    assert!(json.contains("\"spectrum\": 1.5"));

    let table = summary_table(&records);
    let rows: Vec<&str> = table.lines().collect();
    assert_eq!(rows.len(), 3);
    assert!(rows[0].starts_with("method") && rows[0].contains("MR@0.025"));
    assert!(rows[1].starts_with("exact") && rows[1].contains("0.0000"));
    // Seconds only where every pair of the method has them.
    assert!(
        rows[1].trim_end().ends_with("-        -") || rows[1].trim_end().ends_with("- -"),
        "{}",
        rows[1]
    );

    write_csv(dir.join("r.csv"), &records).unwrap();
    write_json(dir.join("r.json"), &records).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("r.csv")).unwrap(), csv);
    let png = dir.join("mr.png");
    plot_mr_curves(&png, "grid: matching rate", &records).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), PLOT_SIZE);
    assert!(matches!(
        plot_mr_curves(&png, "t", &[]).unwrap_err(),
        EvalError::Empty(_)
    ));
    let err = write_csv(dir.join("no/such/dir/r.csv"), &records).unwrap_err();
    assert!(err.to_string().contains("r.csv"), "{err}");
}

#[test]
fn line_plot_writes_a_png_and_refuses_bad_ranges() {
    let dir = temp_dir("line_plot");
    let mut plot = LinePlot {
        title: "AVE against k".into(),
        x_desc: "k".into(),
        y_desc: "AVE".into(),
        x_range: (0.0, 300.0),
        y_range: (0.0, 0.1),
        curves: vec![Curve {
            label: "nn".into(),
            points: vec![(10.0, 0.08), (100.0, 0.03), (300.0, 0.02)],
        }],
        legend: LegendCorner::UpperRight,
    };
    let png = dir.join("lines.png");
    plot.write_png(&png).unwrap();
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    plot.y_range = (0.1, 0.1);
    let err = plot.write_png(&png).unwrap_err();
    assert!(err.to_string().contains("lines.png"), "{err}");
    plot.curves.clear();
    assert!(matches!(
        plot.write_png(&png).unwrap_err(),
        EvalError::Empty(_)
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
