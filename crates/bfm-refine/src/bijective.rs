//! Bijective ZoomOut: ZoomOut in both directions at once, each direction's
//! nearest-neighbour step also asked to invert the other direction's map.
//!
//! This is the bijectivity term of Ren, Melzi, Wonka & Ovsjanikov, "Discrete Optimization
//! for Shape Matching" (SGP 2021), with their coupling term: a map `T: N → M` should be
//! the point map of `C` (`k_N × k_M`, coefficients on M to coefficients on N) *and* the
//! inverse of the reverse map `T': M → N` with its functional map `D` (`k_M × k_N`). For a
//! vertex `i` of N, `Π_{MN} Φ_N ≈ Φ_M D` says `Φ_N[T'(w)] ≈ Φ_M[w] D`, so `T` inverting
//! `T'` asks `Φ_N[i] ≈ Φ_M[T(i)] D`; ZoomOut's own step asks `Φ_N[i] ≈ Φ_M[T(i)] Cᵀ`. Each
//! step minimizes the mean of both squared distances (plus optional feature columns),
//! which is plain ZoomOut when `D = Cᵀ` is the exact inverse, and penalizes a vertex of M
//! that many vertices of N map to: its images under `D` cannot all agree.

use bfm_assign::{nearest_rows, AssignError, Search};
use bfm_fmap::Basis;
use bfm_mesh::PointMap;
use ndarray::{concatenate, ArrayView2, Axis};

use crate::domain::{check_growth, Domain};
use crate::error::RefineError;
use crate::subsample::Subsample;
use crate::Refined;

/// Bijective ZoomOut: from `C` (`k_N × k_M`), both directions are grown `step` functions at
/// a time to `k_final`, each direction's point map matching `[Φ_N, Φ_N]` against
/// `[Φ_M Cᵀ, Φ_M D]` (both halves weighted ½ in the squared distance), with the reverse map
/// `D` starting from `Cᵀ` (the inverse of an orthonormal map).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BijectiveZoomOut {
    /// Final size of both maps (at most the size of both bases).
    pub k_final: usize,
    /// Functions added per iteration (≥ 1).
    pub step: usize,
    /// Iterate on these vertices only (the final point maps are on all vertices).
    pub subsample: Option<Subsample>,
}

/// Per-vertex feature columns compared beside the embeddings in both directions (the same
/// `f` quantities on both shapes, scaled by the caller; rows are all vertices of each
/// shape).
#[derive(Debug, Clone, Copy)]
pub struct Features<'a> {
    /// Features of M (`n_M × f`).
    pub m: ArrayView2<'a, f64>,
    /// Features of N (`n_N × f`).
    pub n: ArrayView2<'a, f64>,
}

/// Both directions of a [`BijectiveZoomOut`].
#[derive(Debug, Clone, PartialEq)]
pub struct BijectiveRefined {
    /// The map N → M: `c` is `k_final × k_final` (coefficients on M to N), `t` N's images.
    pub forward: Refined,
    /// The map M → N: `c` coefficients on N to M, `t` M's images.
    pub backward: Refined,
}

impl BijectiveZoomOut {
    /// Refines `c` (`k_N × k_M`) and its reverse to `k_final × k_final`, with the final
    /// point maps on all vertices; `features` (when given) are matched beside the
    /// embeddings in every step.
    pub fn refine<BM, BN>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        c: ArrayView2<'_, f64>,
        features: Option<Features<'_>>,
    ) -> Result<BijectiveRefined, RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
    {
        check_growth(
            basis_m,
            basis_n,
            c,
            self.k_final,
            self.step,
            "bijective ZoomOut",
        )?;
        if let Some(f) = features {
            if f.m.nrows() != basis_m.n()
                || f.n.nrows() != basis_n.n()
                || f.m.ncols() != f.n.ncols()
            {
                return Err(RefineError::DimensionMismatch(format!(
                    "features {}×{} and {}×{} for shapes of {} (M) and {} (N) vertices",
                    f.m.nrows(),
                    f.m.ncols(),
                    f.n.nrows(),
                    f.n.ncols(),
                    basis_m.n(),
                    basis_n.n()
                )));
            }
            if f.m.iter().chain(f.n.iter()).any(|v| !v.is_finite()) {
                return Err(RefineError::InvalidParameter(
                    "features have non-finite entries".into(),
                ));
            }
        }
        let reversed = self.subsample.as_ref().map(|s| Subsample {
            m: s.n.clone(),
            n: s.m.clone(),
        });
        let forward = Domain::new(basis_m, basis_n, self.subsample.as_ref())?;
        let backward = Domain::new(basis_n, basis_m, reversed.as_ref())?;
        // The features on the samples (the given rows themselves without a subsample).
        let everywhere = features.map(|f| (f.m, f.n));
        let sampled = match (features, self.subsample.as_ref()) {
            (Some(f), Some(s)) => Some((f.m.select(Axis(0), &s.m), f.n.select(Axis(0), &s.n))),
            _ => None,
        };
        let on_samples = match &sampled {
            Some((m, n)) => Some((m.view(), n.view())),
            None => everywhere,
        };
        let mut c = c.to_owned();
        let mut d = c.t().to_owned();
        let mut iterations = 0;
        while c.nrows() < self.k_final || c.ncols() < self.k_final {
            let t = step(&forward, c.view(), d.view(), on_samples)?;
            let t_back = step(&backward, d.view(), c.view(), swapped(on_samples))?;
            let k_n = (c.nrows() + self.step).min(self.k_final);
            let k_m = (c.ncols() + self.step).min(self.k_final);
            c = forward.fmap(&t, k_n, k_m)?;
            d = backward.fmap(&t_back, k_m, k_n)?;
            iterations += 1;
        }
        let (full_forward, full_backward) = (
            Domain::new(basis_m, basis_n, None)?,
            Domain::new(basis_n, basis_m, None)?,
        );
        let t = step(&full_forward, c.view(), d.view(), everywhere)?;
        let t_back = step(&full_backward, d.view(), c.view(), swapped(everywhere))?;
        Ok(BijectiveRefined {
            forward: Refined { c, t, iterations },
            backward: Refined {
                c: d,
                t: t_back,
                iterations,
            },
        })
    }
}

/// Features of M and N as features of N and M (for the reverse direction).
fn swapped<T>(features: Option<(T, T)>) -> Option<(T, T)> {
    features.map(|(m, n)| (n, m))
}

/// One direction's point map N → M on `domain`: each row of `[Φ_N, Φ_N, F_N] / …` to the
/// nearest row of `[Φ_M Cᵀ, Φ_M D, F_M]`, the two embedding halves weighted `1/√2`;
/// `features` are `(F_M, F_N)` on the domain's rows.
fn step<BM: Basis + ?Sized, BN: Basis + ?Sized>(
    domain: &Domain<'_, BM, BN>,
    c: ArrayView2<'_, f64>,
    d: ArrayView2<'_, f64>,
    features: Option<(ArrayView2<'_, f64>, ArrayView2<'_, f64>)>,
) -> Result<PointMap, RefineError> {
    let (phi_m, phi_n) = domain.embeddings(c.ncols(), c.nrows());
    let half = std::f64::consts::FRAC_1_SQRT_2;
    let coupled = phi_m.dot(&c.t()) * half;
    let inverted = phi_m.dot(&d) * half;
    let query = phi_n.to_owned() * half;
    let mut targets = vec![coupled.view(), inverted.view()];
    let mut queries = vec![query.view(), query.view()];
    if let Some((fm, fn_)) = features {
        targets.push(fm);
        queries.push(fn_);
    }
    let joined = |blocks: &[ArrayView2<'_, f64>]| {
        concatenate(Axis(1), blocks).map_err(|e| RefineError::DimensionMismatch(e.to_string()))
    };
    let (targets, queries) = (joined(&targets)?, joined(&queries)?);
    let t = nearest_rows(targets.view(), queries.view(), Search::Auto);
    Ok(PointMap::from_indices(t, phi_m.nrows()).map_err(AssignError::from)?)
}
