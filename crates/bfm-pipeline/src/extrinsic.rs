//! The last stage: the chosen, refined map aligned extrinsically
//! ([`bfm_refine::ExtrinsicAlignment`]).

use bfm_refine::{ExtrinsicAlignment, Refined};

use crate::error::PipelineError;
use crate::options::MatchOptions;
use crate::shape::PreparedShape;

/// [`ExtrinsicAlignment`] of `map` (A → B) with weight `options.extrinsic_weight` on the
/// first `k_basis` functions: the point map A → B (`t`) and its `k_basis × k_basis`
/// functional map (`c`); `None` when the weight is 0.
///
/// The positions are those of the prepared meshes, which the input conditioning has
/// centred and scaled to unit area, so the weight means the same at every scale.
pub fn extrinsic_alignment(
    a: &PreparedShape,
    b: &PreparedShape,
    map: &[usize],
    options: &MatchOptions,
) -> Result<Option<Refined>, PipelineError> {
    if options.extrinsic_weight <= 0.0 {
        return Ok(None);
    }
    let positions = |shape: &PreparedShape| -> Vec<[f64; 3]> {
        shape
            .mesh()
            .vertices()
            .iter()
            .map(|p| [p.x, p.y, p.z])
            .collect()
    };
    let defaults = ExtrinsicAlignment::default();
    let align = ExtrinsicAlignment {
        k: options.k_basis,
        k_deform: defaults.k_deform.min(options.k_basis),
        weight: options.extrinsic_weight,
        ..defaults
    };
    let refined = align.refine(&b.basis, &a.basis, &positions(b), &positions(a), map)?;
    Ok(Some(refined))
}
