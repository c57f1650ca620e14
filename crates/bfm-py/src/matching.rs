//! The end-to-end matcher: `match` for one pair, `Matcher` and `PreparedShape` for many
//! pairs over shapes prepared once.

use std::sync::Arc;

use bfm_laplace::CloudNeighbors;
use bfm_pipeline::{
    match_prepared, match_shapes, parse_descriptor_list, MatchOptions, MatchResult, Preset, Silent,
};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{map_array, shape, value_error};

/// The keyword options `match` and `Matcher` take, with what they set.
pub const OPTION_NAMES: &[(&str, &str)] = &[
    (
        "config",
        "path of a TOML options file (any subset of config_text()), applied before the others",
    ),
    ("k", "eigenpairs per shape, the final ZoomOut size (int)"),
    ("k_fmap", "size of the initial functional map (int)"),
    ("laplacian", "cws, ancws, intrinsic or robust (meshes)"),
    ("cloud_neighbors", "K or \"MIN..MAX\" (point clouds)"),
    ("descriptors", "families, e.g. \"wks,detail\" or a list"),
    ("recovery", "balanced, nn or exact"),
    ("refine", "none, icp, zoomout or bijective"),
    ("orientation", "the orientation term (bool)"),
    (
        "refine_samples",
        "refinement samples per shape, 0: all vertices (int)",
    ),
    (
        "zoomout_step",
        "functions added per ZoomOut iteration (int)",
    ),
    ("landmarks", "pairs (vertex of A, vertex of B)"),
    ("seed", "random seed (int)"),
];

/// `preset` with the keyword `options` applied on top: first the TOML file of `config`,
/// then the others.
pub fn options(preset: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<MatchOptions> {
    let preset = preset.parse::<Preset>().map_err(value_error)?;
    let mut o = preset.apply(&MatchOptions::default());
    let Some(options) = options else {
        return Ok(o);
    };
    if let Some(path) = options.get_item("config")? {
        let path: std::path::PathBuf = path.extract()?;
        let text = std::fs::read_to_string(&path)
            .map_err(|e| value_error(format!("config {}: {e}", path.display())))?;
        o = o
            .with_toml(&text)
            .map_err(|e| value_error(format!("config {}: {e}", path.display())))?;
    }
    for (key, value) in options.iter() {
        let key: String = key.extract()?;
        let bad = |e: &dyn std::fmt::Display| value_error(format!("option {key}: {e}"));
        match key.as_str() {
            "config" => {}
            "k" => o.basis.k = value.extract()?,
            "k_fmap" => o.basis.k_fmap = value.extract()?,
            "laplacian" => {
                o.basis.laplacian = value.extract::<String>()?.parse().map_err(|e| bad(&e))?
            }
            "cloud_neighbors" => {
                let text = match value.extract::<usize>() {
                    Ok(k) => k.to_string(),
                    Err(_) => value.extract::<String>()?,
                };
                o.basis.cloud_neighbors = text.parse::<CloudNeighbors>().map_err(|e| bad(&e))?;
            }
            "descriptors" => {
                let list = match value.extract::<Vec<String>>() {
                    Ok(names) => names.join(","),
                    Err(_) => value.extract::<String>()?,
                };
                o.descriptors.kinds = parse_descriptor_list(&list).map_err(|e| bad(&e))?;
            }
            "recovery" => o.recovery = value.extract::<String>()?.parse().map_err(|e| bad(&e))?,
            "refine" => o.refine.kind = value.extract::<String>()?.parse().map_err(|e| bad(&e))?,
            "orientation" => o.energy.orientation = value.extract()?,
            "refine_samples" => {
                o.refine.samples = Some(value.extract::<usize>()?).filter(|&n| n > 0)
            }
            "zoomout_step" => o.refine.zoomout_step = value.extract()?,
            "landmarks" => o.descriptors.landmarks = value.extract()?,
            "seed" => o.seed = value.extract()?,
            other => {
                let names: Vec<&str> = OPTION_NAMES.iter().map(|(n, _)| *n).collect();
                return Err(value_error(format!(
                    "unknown option {other:?}: expected one of {}",
                    names.join(", ")
                )));
            }
        }
    }
    Ok(o)
}

/// The options of `preset` and the keyword `options` as a complete TOML file (what
/// `bfm match --print-config` prints; `config=` reads it back).
#[pyfunction]
#[pyo3(signature = (preset="default", **options))]
pub fn config_text(preset: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<String> {
    Ok(self::options(preset, options)?.to_toml())
}

/// What `full=True` returns: the map and what the matcher measured of it.
fn details<'py>(py: Python<'py>, result: MatchResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("orientation_agreement", result.orientation_agreement)?;
    d.set_item("coverage", result.coverage)?;
    d.set_item("collapsed", result.collapsed)?;
    d.set_item("many_to_one", result.many_to_one)?;
    d.set_item("start", format!("{:?}", result.start))?;
    let timings = PyDict::new(py);
    for (stage, seconds) in &result.timings.stages {
        timings.set_item(stage.name(), seconds)?;
    }
    d.set_item("timings", timings)?;
    d.set_item("initial_map", map_array(py, result.initial_map))?;
    d.set_item("fmap", result.fmap.into_pyarray(py))?;
    d.set_item("map", map_array(py, result.map))?;
    Ok(d)
}

/// The map, or with `full` the dictionary of [`details`].
fn answer<'py>(py: Python<'py>, result: MatchResult, full: bool) -> PyResult<Bound<'py, PyAny>> {
    if full {
        Ok(details(py, result)?.into_any())
    } else {
        let map: Bound<'py, PyArray1<i64>> = map_array(py, result.map);
        Ok(map.into_any())
    }
}

/// Matches A to B fully automatically; the map gives, for each vertex of A, a vertex of B.
#[pyfunction]
#[pyo3(name = "match", signature = (vertices_a, faces_a, vertices_b, faces_b, preset="default", full=false, **options))]
pub fn match_pair<'py>(
    py: Python<'py>,
    vertices_a: &Bound<'py, PyAny>,
    faces_a: Option<&Bound<'py, PyAny>>,
    vertices_b: &Bound<'py, PyAny>,
    faces_b: Option<&Bound<'py, PyAny>>,
    preset: &str,
    full: bool,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let options = self::options(preset, options)?;
    let a = shape(vertices_a, faces_a)?;
    let b = shape(vertices_b, faces_b)?;
    let result = py
        .detach(|| match_shapes(&a, &b, &options, &mut Silent))
        .map_err(value_error)?;
    answer(py, result, full)
}

/// A shape prepared by a [`Matcher`] (conditioned mesh, spectrum, geodesic solver,
/// samples), to be matched against many others.
#[pyclass(frozen, module = "bfm")]
pub struct PreparedShape {
    shape: Arc<bfm_pipeline::PreparedShape>,
    options: Arc<MatchOptions>,
}

#[pymethods]
impl PreparedShape {
    /// Vertices (points) of the input shape.
    #[getter]
    fn n_vertices(&self) -> usize {
        self.shape.input.n_input_vertices()
    }

    /// Eigenvalues of the prepared basis (of the conditioned, unit-area shape).
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        use bfm_spectral::Basis;
        self.shape.basis.eigenvalues().to_vec().into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "PreparedShape({} vertices, {} eigenpairs)",
            self.n_vertices(),
            self.options.basis.k
        )
    }
}

/// Matches many pairs with one set of options, each shape prepared once.
#[pyclass(frozen, module = "bfm")]
pub struct Matcher {
    options: Arc<MatchOptions>,
}

#[pymethods]
impl Matcher {
    #[new]
    #[pyo3(signature = (preset="default", **options))]
    fn new(preset: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(Self {
            options: Arc::new(self::options(preset, options)?),
        })
    }

    /// Prepares a mesh, or a point cloud when `faces` is `None` or empty.
    #[pyo3(signature = (vertices, faces=None))]
    fn prepare(
        &self,
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        faces: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PreparedShape> {
        let input = shape(vertices, faces)?;
        let options = Arc::clone(&self.options);
        let prepared = py
            .detach(|| bfm_pipeline::PreparedShape::new(&input, &options, 'A'))
            .map_err(value_error)?;
        Ok(PreparedShape {
            shape: Arc::new(prepared),
            options,
        })
    }

    /// Matches prepared A to prepared B: the map (for each vertex of A, a vertex of B), or
    /// with `full` a dictionary with the functional map, the scores and the timings.
    #[pyo3(name = "match", signature = (a, b, full=false))]
    fn match_prepared<'py>(
        &self,
        py: Python<'py>,
        a: &PreparedShape,
        b: &PreparedShape,
        full: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        for (shape, label) in [(a, 'A'), (b, 'B')] {
            if *shape.options != *self.options {
                return Err(value_error(format!(
                    "shape {label} was prepared by a matcher with other options: prepare it with this one"
                )));
            }
        }
        let (sa, sb) = (Arc::clone(&a.shape), Arc::clone(&b.shape));
        let options = Arc::clone(&self.options);
        let result = py
            .detach(|| match_prepared(&sa, &sb, &options, &mut Silent))
            .map_err(value_error)?;
        answer(py, result, full)
    }

    fn __repr__(&self) -> String {
        format!(
            "Matcher(k={}, recovery={}, refine={})",
            self.options.basis.k, self.options.recovery, self.options.refine.kind
        )
    }
}
