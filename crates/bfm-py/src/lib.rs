//! Python bindings of bfm: the extension module `bfm._bfm`, which the Python package `bfm`
//! (in `python/bfm/`) wraps with scipy sparse matrices, defaults and docstrings.
//!
//! Build and install it with `pip install ./crates/bfm-py` (maturin), then:
//!
//! ```python
//! import bfm
//! va, fa = bfm.read_mesh("cat0.off")
//! vb, fb = bfm.read_mesh("cat1.off")
//! t = bfm.match(va, fa, vb, fb)        # t[i]: the vertex of B matched to vertex i of A
//! ```
//!
//! Every function releases the GIL while it computes, so Python threads run pairs in
//! parallel; OpenBLAS is kept on one thread (its threaded LAPACK must not be entered from
//! several threads at once). Bad input raises `ValueError` with bfm's message.

mod arrays;
mod batch;
mod matching;
mod shapes;
mod stages;

use pyo3::prelude::*;

/// The compiled half of the `bfm` package.
#[pymodule]
fn _bfm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // Python callers run bfm from several threads: OpenBLAS stays single-threaded.
    bfm_openblas::set_num_threads(1);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(stages::read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(stages::write_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(stages::laplacian, m)?)?;
    m.add_function(wrap_pyfunction!(stages::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(stages::geodesic, m)?)?;
    m.add_function(wrap_pyfunction!(stages::hks, m)?)?;
    m.add_function(wrap_pyfunction!(stages::wks, m)?)?;
    m.add_function(wrap_pyfunction!(stages::keypoints, m)?)?;
    m.add_function(wrap_pyfunction!(stages::fmap, m)?)?;
    m.add_function(wrap_pyfunction!(stages::point_map, m)?)?;
    m.add_function(wrap_pyfunction!(stages::zoomout, m)?)?;
    m.add_function(wrap_pyfunction!(matching::match_pair, m)?)?;
    m.add_function(wrap_pyfunction!(matching::config_text, m)?)?;
    m.add_function(wrap_pyfunction!(shapes::pose_pair, m)?)?;
    m.add_function(wrap_pyfunction!(shapes::icosphere, m)?)?;
    m.add_function(wrap_pyfunction!(shapes::grid, m)?)?;
    m.add_function(wrap_pyfunction!(batch::dataset_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(batch::evaluate_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(batch::report, m)?)?;
    m.add_class::<matching::Matcher>()?;
    m.add_class::<matching::PreparedShape>()?;
    m.add("OPTIONS", matching::option_names())?;
    let presets: Vec<&str> = bfm_pipeline::Preset::ALL.iter().map(|p| p.name()).collect();
    m.add("PRESETS", presets)?;
    m.add("METHODS", bfm_eval::Method::names())?;
    Ok(())
}
