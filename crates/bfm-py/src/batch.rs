//! Evaluation over a dataset's pairs, the compiled half of `bfm.batch`: the pairs of a
//! selection, the pipeline's run on some of them (what one Dask task computes), and the
//! reports of the gathered records.

use std::collections::HashMap;
use std::path::PathBuf;

use bfm_eval::{
    json_string, plot_mr_curves, records_from_json, run_methods, summary_table, write_csv,
    write_json, Dataset, EvalError, GeodesicCache, Method, Pair, PairInputs, PairRecord,
    PairSelection,
};
use bfm_mesh::PointMap;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{map_array, point_map, value_error};

/// A Python exception for an evaluation error: `FileNotFoundError` for a missing file,
/// `ValueError` for the rest.
fn eval_error(error: EvalError) -> PyErr {
    let missing = match &error {
        EvalError::File { source, .. } => source.kind() == std::io::ErrorKind::NotFound,
        EvalError::UnknownShape { .. } => true,
        _ => false,
    };
    if missing {
        PyFileNotFoundError::new_err(error.to_string())
    } else {
        value_error(error)
    }
}

fn open(dataset: &str) -> PyResult<Dataset> {
    Dataset::open(dataset).map_err(eval_error)
}

/// The pairs of `dataset` that `selection` selects (`all`, `every:N`, `first:N`,
/// `tuning:FILE`, `validation:FILE`, `A+B`), in the pair list's order.
#[pyfunction]
#[pyo3(signature = (dataset, selection="all"))]
pub fn dataset_pairs(dataset: &str, selection: &str) -> PyResult<Vec<(String, String)>> {
    let dataset = open(dataset)?;
    let selection: PairSelection = selection.parse().map_err(eval_error)?;
    let pairs = selection.select(dataset.pairs());
    if pairs.is_empty() {
        return Err(value_error(format!(
            "{selection} selects no pair of {}",
            dataset.root().display()
        )));
    }
    Ok(pairs.into_iter().map(|p| (p.a, p.b)).collect())
}

/// Runs the named `methods` (`bfm`, `bfm-init`, …: those of `bfm eval --methods`, on the
/// options `preset` and `**options` give) on `pairs` of `dataset` and scores the maps with
/// the geodesic rows of `cache` (default: the folder of `bfm eval`). Returns the records as
/// the text of a `pairs.json` and the maps (int64, on the meshes' vertices) in the records'
/// order: by method, then by position in `pairs`.
#[pyfunction]
#[pyo3(signature = (dataset, pairs, methods, cache=None, as_clouds=false, preset="default", **options))]
pub fn evaluate_pairs<'py>(
    py: Python<'py>,
    dataset: &str,
    pairs: Vec<(String, String)>,
    methods: Vec<String>,
    cache: Option<PathBuf>,
    as_clouds: bool,
    preset: &str,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<(String, Vec<Bound<'py, PyArray1<i64>>>)> {
    let base = crate::matching::options(preset, options)?;
    let methods: Vec<Method> = methods
        .iter()
        .map(|name| Method::named(name, &base))
        .collect::<Result<_, _>>()
        .map_err(eval_error)?;
    if methods.is_empty() {
        return Err(value_error("methods: no method named"));
    }
    let pairs: Vec<Pair> = pairs.into_iter().map(|(a, b)| Pair::new(a, b)).collect();
    if pairs.is_empty() {
        return Err(value_error("pairs: no pair given"));
    }
    let dataset = open(dataset)?;
    let (records, mut maps) = py
        .detach(|| {
            let inputs = PairInputs::load(&dataset, &pairs, as_clouds)?;
            let dir = cache.unwrap_or_else(|| GeodesicCache::default_dir(&dataset.name()));
            let mut cache = GeodesicCache::new(dir)?;
            let mut maps = HashMap::new();
            let records = run_methods(&inputs, &pairs, &methods, &mut cache, |record, map| {
                let key = (record.method.clone(), record.pair.clone());
                maps.insert(key, map.clone());
                Ok(())
            })?;
            Ok::<_, EvalError>((records, maps))
        })
        .map_err(eval_error)?;
    let arrays = records
        .iter()
        .map(|r| {
            let map = maps
                .remove(&(r.method.clone(), r.pair.clone()))
                .expect("a map per record");
            map_array(py, &map)
        })
        .collect();
    Ok((json_string(&records), arrays))
}

/// The summary table of the records in `records_json` (a `pairs.json` text); with `out`,
/// also writes `out/pairs.csv`, `out/pairs.json`, `out/mr.png` (titled `title`) and each
/// record's map (`maps`, in the records' order) as `out/maps/METHOD/A_B.map`, the files of
/// `bfm eval`.
#[pyfunction]
#[pyo3(signature = (records_json, maps=None, out=None, title="evaluation"))]
pub fn report<'py>(
    py: Python<'py>,
    records_json: &str,
    maps: Option<Vec<PyReadonlyArray1<'py, i64>>>,
    out: Option<PathBuf>,
    title: &str,
) -> PyResult<String> {
    let records: Vec<PairRecord> =
        records_from_json(records_json).map_err(|e| value_error(format!("records: {e}")))?;
    if let Some(out) = out {
        let maps = maps
            .unwrap_or_default()
            .iter()
            .enumerate()
            .map(|(i, m)| point_map(&m.as_array().to_vec(), None, &format!("maps[{i}]")))
            .collect::<PyResult<Vec<PointMap>>>()?;
        if maps.len() != records.len() {
            return Err(value_error(format!(
                "maps: {} maps for {} records",
                maps.len(),
                records.len()
            )));
        }
        py.detach(|| write_reports(&records, &maps, &out, title))
            .map_err(eval_error)?;
    }
    Ok(summary_table(&records))
}

fn write_reports(
    records: &[PairRecord],
    maps: &[PointMap],
    out: &std::path::Path,
    title: &str,
) -> Result<(), EvalError> {
    let created = |dir: &std::path::Path| {
        std::fs::create_dir_all(dir).map_err(|source| EvalError::File {
            path: dir.to_path_buf(),
            source,
        })
    };
    for (record, map) in records.iter().zip(maps) {
        let dir = out.join("maps").join(&record.method);
        created(&dir)?;
        bfm_io::write_map(dir.join(record.pair.map_file_name()), map)?;
    }
    write_csv(out.join("pairs.csv"), records)?;
    write_json(out.join("pairs.json"), records)?;
    plot_mr_curves(out.join("mr.png"), title, records)
}
