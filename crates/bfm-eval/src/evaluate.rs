//! Scoring folders of external maps on a dataset's pairs.

use std::collections::HashMap;

use bfm_io::IndexBase;

use crate::cache::GeodesicCache;
use crate::dataset::{Dataset, Pair, Shape};
use crate::error::EvalError;
use crate::maps::MapFolder;
use crate::record::PairRecord;
use crate::score::score_map;

/// Loads every shape named by `pairs` once.
pub fn load_pair_shapes(
    dataset: &Dataset,
    pairs: &[Pair],
) -> Result<HashMap<String, Shape>, EvalError> {
    let mut shapes = HashMap::new();
    for name in pairs.iter().flat_map(|p| [&p.a, &p.b]) {
        if !shapes.contains_key(name) {
            shapes.insert(name.clone(), dataset.load_shape(name)?);
        }
    }
    Ok(shapes)
}

/// Scores the map of every pair in every folder (files counted from `base`), visiting
/// pairs grouped by target so that each target's geodesic rows are loaded once. Returns
/// the records ordered by folder, then by position in `pairs`; `progress` is called after
/// each record. Before anything is loaded or computed, every map file must exist
/// ([`EvalError::MissingMap`] for the first one that does not, see [`check_map_files`]).
pub fn score_map_folders(
    dataset: &Dataset,
    pairs: &[Pair],
    folders: &[MapFolder],
    base: IndexBase,
    cache: &mut GeodesicCache,
    mut progress: impl FnMut(&PairRecord),
) -> Result<Vec<PairRecord>, EvalError> {
    check_map_files(pairs, folders)?;
    let shapes = load_pair_shapes(dataset, pairs)?;
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by(|&i, &j| pairs[i].b.cmp(&pairs[j].b).then(i.cmp(&j)));
    let mut slots: Vec<Option<PairRecord>> = vec![None; pairs.len() * folders.len()];
    for &i in &order {
        let pair = &pairs[i];
        let (source, target) = (&shapes[&pair.a], &shapes[&pair.b]);
        let rows = cache.rows(target)?;
        for (f, folder) in folders.iter().enumerate() {
            let map = folder.read(pair, base, target.mesh.n_vertices())?;
            let name = folder.path(pair).display().to_string();
            let record = PairRecord {
                method: folder.method.clone(),
                pair: pair.clone(),
                score: score_map(source, target, rows, &map, &name)?,
                seconds: Vec::new(),
            };
            progress(&record);
            slots[f * pairs.len() + i] = Some(record);
        }
    }
    Ok(slots.into_iter().flatten().collect())
}

/// Fails with [`EvalError::MissingMap`] for the first pair (in folder order, then pair
/// order) whose map file is not in its folder.
pub fn check_map_files(pairs: &[Pair], folders: &[MapFolder]) -> Result<(), EvalError> {
    for folder in folders {
        for pair in pairs {
            let path = folder.path(pair);
            if !path.is_file() {
                return Err(EvalError::MissingMap {
                    pair_a: pair.a.clone(),
                    pair_b: pair.b.clone(),
                    path,
                });
            }
        }
    }
    Ok(())
}
