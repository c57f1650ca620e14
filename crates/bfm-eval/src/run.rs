//! The pipeline run on a dataset's pairs: named methods, each shape prepared once per
//! method, each target's geodesic rows loaded once, every map scored.
//!
//! `bfm eval` and the Python package's `bfm.batch.evaluate` both run their pairs through
//! [`run_methods`], so their maps and records are the same.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use bfm_mesh::{PointMap, ShapeRef};
use bfm_pipeline::{
    check_options, match_prepared, MatchOptions, PipelineError, PreparedShape, Preset, Silent,
    Stage,
};
use bfm_shapes::VertexCloud;

use crate::cache::GeodesicCache;
use crate::dataset::{Dataset, Pair, Shape};
use crate::error::EvalError;
use crate::evaluate::load_pair_shapes;
use crate::record::PairRecord;
use crate::score::score_map;

/// The name of the method that runs the pipeline with the configured options.
pub const PIPELINE_METHOD: &str = "bfm";

/// A method to evaluate: its name in the reports and the pipeline's options.
#[derive(Debug, Clone)]
pub struct Method {
    /// Name in the reports and in the maps' folder (`maps/NAME/`).
    pub name: String,
    /// The options the pipeline runs with.
    pub options: MatchOptions,
}

impl Method {
    /// The method named `name` on top of the configured options `base`: `bfm` runs `base`
    /// itself, `bfm-PRESET` applies the [`Preset`] of that name to it (`bfm-init`,
    /// `bfm-exact`, …).
    pub fn named(name: &str, base: &MatchOptions) -> Result<Self, EvalError> {
        let preset = if name == PIPELINE_METHOD {
            Preset::Default
        } else {
            name.strip_prefix("bfm-")
                .filter(|p| *p != Preset::Default.name())
                .and_then(|p| p.parse::<Preset>().ok())
                .ok_or_else(|| EvalError::UnknownMethod {
                    name: name.to_string(),
                    expected: Self::names().join(", "),
                })?
        };
        Ok(Self {
            name: name.to_string(),
            options: preset.apply(base),
        })
    }

    /// Every method name [`Method::named`] knows: `bfm`, then `bfm-PRESET` for every
    /// preset other than the default.
    pub fn names() -> Vec<String> {
        std::iter::once(PIPELINE_METHOD.to_string())
            .chain(
                Preset::ALL
                    .iter()
                    .filter(|&&p| p != Preset::Default)
                    .map(|p| format!("bfm-{p}")),
            )
            .collect()
    }
}

/// The shapes of a run's pairs as the matcher is given them: the meshes, or with
/// `as_clouds` their vertex clouds in a shuffled order (seeded by the shape's name, so the
/// same in every run). Maps are always scored on the meshes' vertices.
pub struct PairInputs {
    shapes: HashMap<String, Shape>,
    clouds: HashMap<String, VertexCloud>,
    paths: HashMap<String, PathBuf>,
}

impl PairInputs {
    /// Loads every shape of `pairs` from `dataset` (all of them before anything is
    /// computed, so a bad file fails at once).
    pub fn load(dataset: &Dataset, pairs: &[Pair], as_clouds: bool) -> Result<Self, EvalError> {
        let shapes = load_pair_shapes(dataset, pairs)?;
        let clouds = if as_clouds {
            shapes
                .iter()
                .map(|(name, shape)| {
                    let cloud = VertexCloud::new(&shape.mesh, name_seed(name));
                    (name.clone(), cloud)
                })
                .collect()
        } else {
            HashMap::new()
        };
        let paths = shapes
            .keys()
            .map(|name| (name.clone(), dataset.mesh_path(name)))
            .collect();
        Ok(Self {
            shapes,
            clouds,
            paths,
        })
    }

    /// The shape `name` with its ground truth (a shape of the pairs given to
    /// [`PairInputs::load`]).
    pub fn shape(&self, name: &str) -> &Shape {
        &self.shapes[name]
    }

    /// The mesh file of the shape `name`.
    pub fn path(&self, name: &str) -> &std::path::Path {
        &self.paths[name]
    }

    /// What the matcher is given for the shape `name`: its cloud, or its mesh.
    pub fn input(&self, name: &str) -> ShapeRef<'_> {
        match self.clouds.get(name) {
            Some(cloud) => ShapeRef::Cloud(&cloud.cloud),
            None => ShapeRef::Mesh(&self.shapes[name].mesh),
        }
    }

    /// A map of the matcher from `a` to `b` (on the points of their clouds, or on the
    /// vertices) on the vertices of the meshes.
    pub fn vertex_map(&self, a: &str, b: &str, map: &PointMap) -> Result<PointMap, EvalError> {
        Ok(match (self.clouds.get(a), self.clouds.get(b)) {
            (Some(a), Some(b)) => a.to_vertex_map(map, b)?,
            _ => map.clone(),
        })
    }
}

/// A seed of the shuffled order of the shape `name` (FNV-1a of the name).
fn name_seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Runs every method on every pair and scores the maps on the meshes' vertices. Before
/// anything is computed, the options of every method are checked on every pair.
///
/// Each shape is prepared ([`PreparedShape`]: conditioning, Laplacian, eigenpairs, samples)
/// once per method and dropped after its last pair, and the pairs are visited grouped by
/// target, so each target's geodesic rows are read or computed once; the maps are those of
/// [`bfm_pipeline::match_shapes`] on each pair. A record's `spectra` seconds are the
/// preparation of the shapes that the pair was the first to use (0 when both were ready).
///
/// `on_pair` is called with each record and its map (on the meshes' vertices) as soon as
/// it is scored; the records are returned ordered by method, then by position in `pairs`.
pub fn run_methods(
    inputs: &PairInputs,
    pairs: &[Pair],
    methods: &[Method],
    cache: &mut GeodesicCache,
    mut on_pair: impl FnMut(&PairRecord, &PointMap) -> Result<(), EvalError>,
) -> Result<Vec<PairRecord>, EvalError> {
    let failed = |pair: &Pair, source: PipelineError| EvalError::Pipeline {
        a: inputs.path(&pair.a).to_path_buf(),
        b: inputs.path(&pair.b).to_path_buf(),
        source,
    };
    for method in methods {
        for pair in pairs {
            check_options(
                inputs.input(&pair.a),
                inputs.input(&pair.b),
                &method.options,
            )
            .map_err(|e| failed(pair, e))?;
        }
    }
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by(|&i, &j| pairs[i].b.cmp(&pairs[j].b).then(i.cmp(&j)));
    let mut slots: Vec<Option<PairRecord>> = vec![None; pairs.len() * methods.len()];
    for (m, method) in methods.iter().enumerate() {
        let mut prepared = PreparedShapes::new(pairs, &method.options);
        for &i in &order {
            let pair = &pairs[i];
            let started = Instant::now();
            let (a, b) = prepared.pair(inputs, pair).map_err(|e| failed(pair, e))?;
            let spectra = started.elapsed().as_secs_f64();
            let result = match_prepared(&a, &b, &method.options, &mut Silent)
                .map_err(|e| failed(pair, e))?;
            prepared.release(pair);
            let map = inputs.vertex_map(&pair.a, &pair.b, &result.map)?;
            let target = inputs.shape(&pair.b);
            let rows = cache.rows(target)?;
            let name = format!("{} of {}", pair.map_file_name(), method.name);
            let seconds = std::iter::once((Stage::Spectra, spectra))
                .chain(result.timings.stages)
                .map(|(stage, s)| (stage.name().to_string(), s))
                .collect();
            let record = PairRecord {
                method: method.name.clone(),
                pair: pair.clone(),
                score: score_map(inputs.shape(&pair.a), target, rows, &map, &name)?,
                seconds,
            };
            on_pair(&record, &map)?;
            slots[m * pairs.len() + i] = Some(record);
        }
    }
    Ok(slots.into_iter().flatten().collect())
}

/// The prepared shapes of one method's run, each kept until the last pair that uses it.
struct PreparedShapes<'o> {
    options: &'o MatchOptions,
    ready: HashMap<String, Arc<PreparedShape>>,
    /// Pairs still to run per shape.
    uses: HashMap<String, usize>,
}

impl<'o> PreparedShapes<'o> {
    fn new(pairs: &[Pair], options: &'o MatchOptions) -> Self {
        let mut uses = HashMap::new();
        for name in pairs.iter().flat_map(|p| [&p.a, &p.b]) {
            *uses.entry(name.clone()).or_insert(0) += 1;
        }
        Self {
            options,
            ready: HashMap::new(),
            uses,
        }
    }

    /// Both shapes of `pair`, the missing ones prepared (in parallel when both are).
    fn pair(
        &mut self,
        inputs: &PairInputs,
        pair: &Pair,
    ) -> Result<(Arc<PreparedShape>, Arc<PreparedShape>), PipelineError> {
        let prepare = |name: &str, label: char| {
            PreparedShape::new(inputs.input(name), self.options, label).map(Arc::new)
        };
        let (a, b) = match (self.ready.get(&pair.a), self.ready.get(&pair.b)) {
            (Some(a), Some(b)) => (a.clone(), b.clone()),
            (Some(a), None) => (a.clone(), prepare(&pair.b, 'B')?),
            (None, Some(b)) => (prepare(&pair.a, 'A')?, b.clone()),
            (None, None) => {
                let (a, b) = rayon::join(|| prepare(&pair.a, 'A'), || prepare(&pair.b, 'B'));
                (a?, b?)
            }
        };
        self.ready.insert(pair.a.clone(), a.clone());
        self.ready.insert(pair.b.clone(), b.clone());
        Ok((a, b))
    }

    /// One pair of each of `pair`'s shapes is done: a shape without pairs left is dropped.
    fn release(&mut self, pair: &Pair) {
        for name in [&pair.a, &pair.b] {
            let left = self.uses.get_mut(name).expect("a shape of the run's pairs");
            *left -= 1;
            if *left == 0 {
                self.ready.remove(name);
            }
        }
    }
}
