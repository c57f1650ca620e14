//! Scale-space salient regions: basins of persistent HKS maxima, tracked across diffusion
//! scales and kept where they are stable.

use ndarray::Array2;

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{at_least_one, positive, DescriptorError};
use crate::functions::heat_smooth;
use crate::graph::VertexGraph;
use crate::hks::heat_kernel_signature;
use crate::keypoints::hks_time;
use crate::persistence::{superlevel_persistence, PersistencePair};

/// Parameters of region detection.
///
/// At each of `n_scales` diffusion times (log-spaced positions `positions.0 ..= positions.1`
/// of the HKS time range, see [`crate::KeypointField::Hks`]) the normalized HKS is computed
/// and its `candidates` most persistent maxima found. The *basin* of a maximum `m` of
/// persistence `p` is its connected component in the superlevel set
/// `{f > f(m) − depth · p}` (`depth ∈ (0, 1]`; at 1 it is the whole component just before
/// it merges into an older one). For an essential maximum, `p` is replaced by the largest
/// finite persistence at that scale, so that its basin is no larger than the others'.
///
/// Basins of consecutive scales are linked when their area-weighted intersection over
/// union is at least `min_overlap` and they are each other's best match; a chain of linked basins
/// is a *track*. Tracks spanning fewer than `min_scales` scales are dropped; the rest are
/// ranked by span, then by the mean persistence (relative to the field's range) of their
/// maxima. A track's region is the set of vertices that lie in at least half of its
/// basins; a vertex claimed by several regions goes to the higher-ranked one.
///
/// As a [`Descriptor`], regions produce one indicator column per region, heat-smoothed for
/// `smoothing · (4 ln 10 / λ_max)`-scaled time if `smoothing > 0` (see
/// [`region_indicators`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionParams {
    /// Number of regions returned (at most). Default 6.
    pub count: usize,
    /// Number of diffusion scales. Default 6.
    pub n_scales: usize,
    /// First and last position in the HKS time range. Default (0.2, 0.6).
    pub positions: (f64, f64),
    /// Maxima considered at each scale. Default 10.
    pub candidates: usize,
    /// Basin depth as a fraction of the persistence. Default 0.5.
    pub depth: f64,
    /// Smallest intersection over union linking two basins. Default 0.5.
    pub min_overlap: f64,
    /// Smallest number of scales a region must persist over. Default 3.
    pub min_scales: usize,
    /// Heat smoothing of the indicator columns of the descriptor, as a multiple of the
    /// smallest HKS time `4 ln 10 / λ_max`; 0 = raw indicators. Default 0.
    pub smoothing: f64,
}

impl Default for RegionParams {
    fn default() -> Self {
        Self {
            count: 6,
            n_scales: 6,
            positions: (0.2, 0.6),
            candidates: 10,
            depth: 0.5,
            min_overlap: 0.5,
            min_scales: 3,
            smoothing: 0.0,
        }
    }
}

/// One salient region.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// Its vertices, ascending.
    pub vertices: Vec<usize>,
    /// Its representative vertex: the maximum of its basin at the middle scale of its track.
    pub peak: usize,
    /// Its area divided by the shape's area.
    pub area_fraction: f64,
    /// Number of scales its track spans.
    pub scales: usize,
    /// Mean relative persistence of its maxima over the track.
    pub persistence: f64,
}

/// Regions of a shape, best first, and the region label of every vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionSet {
    /// The regions.
    pub regions: Vec<Region>,
    /// `labels[v]` = index of the region holding vertex `v`, if any.
    pub labels: Vec<Option<usize>>,
}

impl RegionSet {
    /// The `n × regions` matrix of 0/1 indicator functions.
    pub fn indicators(&self) -> Array2<f64> {
        let mut out = Array2::zeros((self.labels.len(), self.regions.len()));
        for (v, label) in self.labels.iter().enumerate() {
            if let Some(r) = label {
                out[[v, *r]] = 1.0;
            }
        }
        out
    }
}

/// A basin at one scale.
struct Basin {
    peak: usize,
    members: Vec<bool>,
    area: f64,
    persistence: f64,
}

/// Basins of the `candidates` most persistent maxima of `f`.
fn basins(
    graph: &VertexGraph,
    f: &[f64],
    weights: &[f64],
    params: &RegionParams,
) -> Result<Vec<Basin>, DescriptorError> {
    let pairs = superlevel_persistence(graph, f)?;
    let range = f.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - f.iter().copied().fold(f64::INFINITY, f64::min);
    let largest_finite = pairs
        .iter()
        .filter(|p| !p.is_essential())
        .map(PersistencePair::persistence)
        .fold(0.0, f64::max);
    Ok(pairs
        .iter()
        .take(params.candidates)
        .filter(|p| p.persistence() > 0.0)
        .map(|p| {
            let persistence = if p.is_essential() && largest_finite > 0.0 {
                largest_finite
            } else {
                p.persistence()
            };
            let level = p.birth - params.depth * persistence;
            let mut members = vec![false; f.len()];
            let mut area = 0.0;
            for v in graph.component(p.vertex, |v| f[v] > level) {
                members[v] = true;
                area += weights[v];
            }
            Basin {
                peak: p.vertex,
                members,
                area,
                persistence: persistence / range,
            }
        })
        .collect())
}

/// Area-weighted intersection over union of two basins.
fn overlap(a: &Basin, b: &Basin, weights: &[f64]) -> f64 {
    let intersection: f64 = (0..weights.len())
        .filter(|&v| a.members[v] && b.members[v])
        .map(|v| weights[v])
        .sum();
    intersection / (a.area + b.area - intersection)
}

/// A chain of basins over consecutive scales: (scale, basin index) per link.
type Track = Vec<(usize, usize)>;

/// Links each basin to its best-overlapping basin at the next scale (mutual best
/// matches above `min_overlap`) and returns the chains.
fn tracks(scales: &[Vec<Basin>], weights: &[f64], min_overlap: f64) -> Vec<Track> {
    let mut tracks: Vec<Track> = Vec::new();
    // open[b] = track continuing through basin b of the current scale
    let mut open: Vec<Option<usize>> = Vec::new();
    for (s, basins) in scales.iter().enumerate() {
        let mut next_open = vec![None; basins.len()];
        if s > 0 {
            let previous = &scales[s - 1];
            let best = |from: &[Basin], to: &Basin| -> Option<(usize, f64)> {
                from.iter()
                    .enumerate()
                    .map(|(i, b)| (i, overlap(b, to, weights)))
                    .max_by(|x, y| x.1.total_cmp(&y.1))
            };
            for (j, basin) in basins.iter().enumerate() {
                let Some((i, iou)) = best(previous, basin) else {
                    continue;
                };
                let mutual = best(basins, &previous[i]).is_some_and(|(jj, _)| jj == j);
                if iou >= min_overlap && mutual {
                    if let Some(t) = open[i] {
                        tracks[t].push((s, j));
                        next_open[j] = Some(t);
                    }
                }
            }
        }
        for (j, slot) in next_open.iter_mut().enumerate() {
            if slot.is_none() {
                tracks.push(vec![(s, j)]);
                *slot = Some(tracks.len() - 1);
            }
        }
        open = next_open;
    }
    tracks
}

/// Salient regions of a shape (see [`RegionParams`]).
pub fn detect_regions(
    context: &ShapeContext<'_>,
    params: &RegionParams,
) -> Result<RegionSet, DescriptorError> {
    at_least_one("count", params.count)?;
    at_least_one("n_scales", params.n_scales)?;
    at_least_one("candidates", params.candidates)?;
    positive("depth", params.depth)?;
    if params.depth > 1.0 || !(0.0..=1.0).contains(&params.min_overlap) {
        return Err(DescriptorError::InvalidParameter {
            name: "depth / min_overlap",
            value: params.depth,
            reason: "depth must lie in (0, 1] and min_overlap in [0, 1]",
        });
    }
    let (p0, p1) = params.positions;
    let times = (0..params.n_scales)
        .map(|i| {
            let s = match params.n_scales {
                1 => p0,
                m => p0 + (p1 - p0) * i as f64 / (m - 1) as f64,
            };
            hks_time(context, s)
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let hks = heat_kernel_signature(context.basis(), &times, true)?;
    let graph = context.graph();
    let weights = context.vertex_weights();
    let total: f64 = weights.iter().sum();
    let scales = hks
        .columns()
        .into_iter()
        .map(|column| basins(&graph, &column.to_vec(), &weights, params))
        .collect::<Result<Vec<_>, _>>()?;
    let mut ranked: Vec<(Track, f64)> = tracks(&scales, &weights, params.min_overlap)
        .into_iter()
        .filter(|t| t.len() >= params.min_scales.min(params.n_scales))
        .map(|t| {
            let mean = t
                .iter()
                .map(|&(s, b)| scales[s][b].persistence)
                .sum::<f64>()
                / t.len() as f64;
            (t, mean)
        })
        .collect();
    ranked.sort_by(|a, b| b.0.len().cmp(&a.0.len()).then(b.1.total_cmp(&a.1)));
    ranked.truncate(params.count);

    let n = context.n_vertices();
    let mut labels = vec![None; n];
    let mut regions = Vec::new();
    for (track, persistence) in ranked {
        let index = regions.len();
        let mut vertices = Vec::new();
        let mut area = 0.0;
        for v in 0..n {
            let votes = track
                .iter()
                .filter(|&&(s, b)| scales[s][b].members[v])
                .count();
            if labels[v].is_none() && 2 * votes >= track.len() {
                labels[v] = Some(index);
                vertices.push(v);
                area += weights[v];
            }
        }
        if vertices.is_empty() {
            continue;
        }
        let (s, b) = track[track.len() / 2];
        regions.push(Region {
            vertices,
            peak: scales[s][b].peak,
            area_fraction: area / total,
            scales: track.len(),
            persistence,
        });
    }
    Ok(RegionSet { regions, labels })
}

/// The region indicators of a shape, heat-smoothed for time
/// `smoothing · 4 ln 10 / λ_max` when `smoothing > 0`.
pub fn region_indicators(
    context: &ShapeContext<'_>,
    regions: &RegionSet,
    smoothing: f64,
) -> Result<Array2<f64>, DescriptorError> {
    let indicators = regions.indicators();
    if smoothing == 0.0 {
        return Ok(indicators);
    }
    let t = smoothing * hks_time(context, 0.0)?;
    heat_smooth(context, &indicators, t)
}

impl Descriptor for RegionParams {
    fn name(&self) -> &'static str {
        "regions"
    }

    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        let regions = detect_regions(context, self)?;
        region_indicators(context, &regions, self.smoothing)
    }
}
