//! Corresponding functions on two shapes, column by column: the input of the
//! functional-map solver.

use ndarray::{concatenate, Array2, Axis};

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::DescriptorError;
use crate::functions::distance_functions;
use crate::matching::Matching;
use crate::regions::{region_indicators, RegionSet};

/// Functions on shape A (`n_A × d`) and B (`n_B × d`) whose columns correspond, with a name
/// per column.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintSet {
    /// Columns on A.
    pub a: Array2<f64>,
    /// Columns on B.
    pub b: Array2<f64>,
    /// One name per column (`hks[3]`, `landmark[12→40]`, `region[0→2]`, ...).
    pub names: Vec<String>,
}

impl ConstraintSet {
    /// An empty set for shapes with `n_a` and `n_b` vertices.
    pub fn new(n_a: usize, n_b: usize) -> Self {
        Self {
            a: Array2::zeros((n_a, 0)),
            b: Array2::zeros((n_b, 0)),
            names: Vec::new(),
        }
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are no columns.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Appends corresponding columns with their names.
    pub fn push(
        &mut self,
        a: Array2<f64>,
        b: Array2<f64>,
        names: Vec<String>,
    ) -> Result<(), DescriptorError> {
        if a.nrows() != self.a.nrows()
            || b.nrows() != self.b.nrows()
            || a.ncols() != b.ncols()
            || names.len() != a.ncols()
        {
            return Err(DescriptorError::DimensionMismatch(format!(
                "columns {:?} on A and {:?} on B with {} names do not fit a set of {} × _ and {} × _",
                a.dim(),
                b.dim(),
                names.len(),
                self.a.nrows(),
                self.b.nrows()
            )));
        }
        crate::error::check_finite(a.iter().chain(b.iter()), "constraint functions")?;
        self.a = concatenate(Axis(1), &[self.a.view(), a.view()]).expect("rows checked");
        self.b = concatenate(Axis(1), &[self.b.view(), b.view()]).expect("rows checked");
        self.names.extend(names);
        Ok(())
    }

    /// Appends a descriptor computed on both shapes (columns `name[c]`).
    pub fn add_descriptor(
        &mut self,
        descriptor: &dyn Descriptor,
        a: &ShapeContext<'_>,
        b: &ShapeContext<'_>,
    ) -> Result<(), DescriptorError> {
        let (fa, fb) = (descriptor.compute(a)?, descriptor.compute(b)?);
        let names = (0..fa.ncols())
            .map(|c| format!("{}[{c}]", descriptor.name()))
            .collect();
        self.push(fa, fb, names)
    }

    /// Appends the geodesic distance functions `exp(−d²/(2σ²))`, `σ = sigma·√area`, of
    /// corresponding vertices `(vertex of A, vertex of B)` (columns `landmark[i→j]`).
    pub fn add_landmarks(
        &mut self,
        a: &ShapeContext<'_>,
        b: &ShapeContext<'_>,
        pairs: &[(usize, usize)],
        sigma: f64,
    ) -> Result<(), DescriptorError> {
        let (va, vb): (Vec<usize>, Vec<usize>) = pairs.iter().copied().unzip();
        for (context, vertices, shape) in [(a, &va, 'A'), (b, &vb, 'B')] {
            if let Some(&v) = vertices.iter().find(|&&v| v >= context.n_vertices()) {
                return Err(DescriptorError::DimensionMismatch(format!(
                    "landmark vertex {v} does not exist on shape {shape} ({} vertices)",
                    context.n_vertices()
                )));
            }
        }
        let names = pairs
            .iter()
            .map(|(i, j)| format!("landmark[{i}→{j}]"))
            .collect();
        self.push(
            distance_functions(a, &va, sigma)?,
            distance_functions(b, &vb, sigma)?,
            names,
        )
    }

    /// Appends the indicator functions of matched regions, heat-smoothed as in
    /// [`region_indicators`] (columns `region[i→j]`).
    pub fn add_regions(
        &mut self,
        a: (&ShapeContext<'_>, &RegionSet),
        b: (&ShapeContext<'_>, &RegionSet),
        matching: &Matching,
        smoothing: f64,
    ) -> Result<(), DescriptorError> {
        let (ia, ib) = (
            region_indicators(a.0, a.1, smoothing)?,
            region_indicators(b.0, b.1, smoothing)?,
        );
        let (ra, rb): (Vec<usize>, Vec<usize>) = matching.pairs.iter().map(|p| (p.a, p.b)).unzip();
        if ra.iter().any(|&r| r >= ia.ncols()) || rb.iter().any(|&r| r >= ib.ncols()) {
            return Err(DescriptorError::DimensionMismatch(
                "the matching refers to regions that the region sets do not have".into(),
            ));
        }
        let names = ra
            .iter()
            .zip(&rb)
            .map(|(i, j)| format!("region[{i}→{j}]"))
            .collect();
        self.push(ia.select(Axis(1), &ra), ib.select(Axis(1), &rb), names)
    }
}
