//! The end-to-end matcher: `match` for one pair, `Matcher` and `PreparedShape` for many
//! pairs over shapes prepared once.

use std::sync::Arc;

use bfm_pipeline::{
    match_prepared, match_shapes, MatchOptions, MatchResult, Preset, Silent, OPTION_NAMES,
};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};

use crate::arrays::{map_array, shape, value_error};

/// The keyword options `match` and `Matcher` take, with the configuration key each sets:
/// `config` (a TOML file of any options, applied first) and every option with a short
/// name ([`bfm_pipeline::OPTION_NAMES`]: `bfm match`'s flags with `_` for `-`).
pub fn option_names() -> Vec<(&'static str, &'static str)> {
    std::iter::once((
        "config",
        "a TOML file of any options, applied before the others",
    ))
    .chain(OPTION_NAMES.iter().copied())
    .collect()
}

/// `preset` with the keyword `options` applied on top: first the TOML file of `config`,
/// then the others, each by its short name ([`bfm_pipeline::OPTION_NAMES`]) and read as
/// its value in a configuration file.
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
        if key != "config" {
            let value =
                toml_value(&value).map_err(|e| value_error(format!("option {key}: {e}")))?;
            o = o
                .with_named(&key, value)
                .map_err(|e| value_error(format!("option {key}: {e}")))?;
        }
    }
    Ok(o)
}

/// A Python value as the TOML value it is written as in a configuration file: a bool, an
/// int, a float, a str, or a list or tuple of them.
fn toml_value(value: &Bound<'_, PyAny>) -> Result<toml::Value, String> {
    // A Python bool is an int too: test it first.
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(i) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    if let Ok(text) = value.extract::<String>() {
        return Ok(toml::Value::String(text));
    }
    if value.cast::<PyList>().is_ok() || value.cast::<PyTuple>().is_ok() {
        let items = value
            .try_iter()
            .map_err(|e| e.to_string())?
            .map(|item| toml_value(&item.map_err(|e| e.to_string())?))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(toml::Value::Array(items));
    }
    Err(format!(
        "a {} is not an option value (bool, int, float, str or a list of them)",
        value
            .get_type()
            .name()
            .map_or_else(|_| "value".into(), |n| n.to_string())
    ))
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
    d.set_item("initial_map", map_array(py, &result.initial_map))?;
    d.set_item("fmap", result.fmap.into_pyarray(py))?;
    d.set_item("map", map_array(py, &result.map))?;
    Ok(d)
}

/// The map, or with `full` the dictionary of [`details`].
fn answer<'py>(py: Python<'py>, result: MatchResult, full: bool) -> PyResult<Bound<'py, PyAny>> {
    if full {
        Ok(details(py, result)?.into_any())
    } else {
        let map: Bound<'py, PyArray1<i64>> = map_array(py, &result.map);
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
