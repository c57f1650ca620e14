//! Functional maps induced by point maps.

use bfm_mesh::PointMap;
use bfm_spectral::Basis;
use ndarray::{s, Array2, ArrayView2, Axis};

use crate::dense::spd_solve;
use crate::error::FmapError;

/// The functional map `C` (`k_n × k_m`) induced by the point map `t: N → M`
/// (`t.target(i)` = vertex of M matched to vertex `i` of N, one entry per vertex of N).
///
/// `t` defines the pull-back `Π` (`n_N × n_M`, `Π[i, t(i)] = 1`) taking functions on M to
/// functions on N. `C` is the least-squares solution of `Φ_N C ≈ Π Φ_M` in the mass norm of
/// N: since `Φ_N` is `M_N`-orthonormal, `C = Φ_Nᵀ M_N Π Φ_M`, i.e. the spectral
/// coefficients on N of the pulled-back basis functions of M (only their first `k_m`
/// columns and first `k_n` coefficients are kept).
pub fn fmap_from_pointmap<BM: Basis + ?Sized, BN: Basis + ?Sized>(
    basis_m: &BM,
    basis_n: &BN,
    t: &PointMap,
    k_n: usize,
    k_m: usize,
) -> Result<Array2<f64>, FmapError> {
    if t.len() != basis_n.n() {
        return Err(FmapError::DimensionMismatch(format!(
            "point map has {} entries, N has {} vertices",
            t.len(),
            basis_n.n()
        )));
    }
    if k_m == 0 || k_m > basis_m.k() || k_n == 0 || k_n > basis_n.k() {
        return Err(FmapError::DimensionMismatch(format!(
            "requested a {k_n}×{k_m} map from bases of {} (N) and {} (M) functions",
            basis_n.k(),
            basis_m.k()
        )));
    }
    check_pointmap(t, basis_m.n())?;
    let phi_m = basis_m.eigenvectors();
    let pulled = phi_m.slice(s![.., ..k_m]).select(Axis(0), &rows(t));
    let c = basis_n.project(pulled.view())?;
    Ok(c.slice(s![..k_n, ..]).to_owned())
}

/// Checks that `t` maps into a shape of `n` vertices.
pub fn check_pointmap(t: &PointMap, n: usize) -> Result<(), FmapError> {
    if t.n_target() != n {
        return Err(FmapError::PointMapTarget {
            n_target: t.n_target(),
            n,
        });
    }
    Ok(())
}

/// The target vertices of `t`, as the row indices `ndarray` selects.
fn rows(t: &PointMap) -> Vec<usize> {
    t.iter().collect()
}

/// The least-squares `C` (`k_n × k_m`) of sparse correspondences, maps from the same
/// points (a benchmark's template) to M and to N: vertex `n_vertices.target(p)` of N
/// corresponds to `m_vertices.target(p)` of M, and `C` minimizes
/// `Σ_p ‖Φ_N[n_p] C − Φ_M[m_p]‖²` (unweighted: the samples carry no area). Needs at least
/// `k_n` pairs with linearly independent embeddings.
pub fn fmap_from_correspondences<BM: Basis + ?Sized, BN: Basis + ?Sized>(
    basis_m: &BM,
    basis_n: &BN,
    m_vertices: &PointMap,
    n_vertices: &PointMap,
    k_n: usize,
    k_m: usize,
) -> Result<Array2<f64>, FmapError> {
    if m_vertices.len() != n_vertices.len() {
        return Err(FmapError::DimensionMismatch(format!(
            "{} vertices of M paired with {} of N",
            m_vertices.len(),
            n_vertices.len()
        )));
    }
    crate::terms::check_k(k_m, basis_m.k(), "M")?;
    crate::terms::check_k(k_n, basis_n.k(), "N")?;
    check_pointmap(m_vertices, basis_m.n())?;
    check_pointmap(n_vertices, basis_n.n())?;
    let a = basis_n
        .eigenvectors()
        .slice_move(s![.., ..k_n])
        .select(Axis(0), &rows(n_vertices));
    let b = basis_m
        .eigenvectors()
        .slice_move(s![.., ..k_m])
        .select(Axis(0), &rows(m_vertices));
    least_squares_fmap(a.view(), b.view())
}

/// `C` minimizing `‖A C − B‖²` for embeddings `A` (`s × k_n`, rows on N) and `B`
/// (`s × k_m`, the corresponding rows on M), by the normal equations.
pub fn least_squares_fmap(
    a: ArrayView2<'_, f64>,
    b: ArrayView2<'_, f64>,
) -> Result<Array2<f64>, FmapError> {
    least_squares_fmap_with_gram(bfm_spectral::par_dot_tn(a, a).view(), a, b)
}

/// [`least_squares_fmap`] with the Gram matrix `AᵀA` (`k_n × k_n`) given: iterations that
/// fit many point maps on the same rows of N compute it once (and slice its leading block
/// as `k_n` grows).
pub fn least_squares_fmap_with_gram(
    gram: ArrayView2<'_, f64>,
    a: ArrayView2<'_, f64>,
    b: ArrayView2<'_, f64>,
) -> Result<Array2<f64>, FmapError> {
    let (s, k_n) = a.dim();
    if b.nrows() != s || gram.dim() != (k_n, k_n) {
        return Err(FmapError::DimensionMismatch(format!(
            "{s} rows on N, {} on M, Gram matrix {:?} for {k_n} columns",
            b.nrows(),
            gram.dim()
        )));
    }
    if s < k_n {
        return Err(FmapError::InvalidParameter(format!(
            "{s} correspondences cannot determine {k_n} coefficients per column"
        )));
    }
    let rhs = bfm_spectral::par_dot_tn(a, b);
    spd_solve(gram, rhs.view()).ok_or_else(|| {
        FmapError::RankDeficient(format!(
            "the {s} rows on N do not determine {k_n} coefficients"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_given_gram_matrix_gives_the_same_fit() {
        // Rows on N and M of a known linear map plus a perturbation.
        let a = Array2::from_shape_fn((12, 4), |(i, j)| ((i * 7 + j * 3) % 11) as f64 - 5.0);
        let c = Array2::from_shape_fn((4, 3), |(i, j)| (i as f64 - j as f64) * 0.5 + 1.0);
        let b = a.dot(&c) + Array2::from_shape_fn((12, 3), |(i, j)| 1e-3 * ((i + j) % 3) as f64);
        let plain = least_squares_fmap(a.view(), b.view()).unwrap();
        // The Gram matrix of more columns, sliced to the leading block, as ZoomOut does.
        let wide = ndarray::concatenate![Axis(1), a, a.slice(s![.., ..2])];
        let gram = wide.t().dot(&wide);
        let given =
            least_squares_fmap_with_gram(gram.slice(s![..4, ..4]), a.view(), b.view()).unwrap();
        assert!((&plain - &given).iter().all(|d| d.abs() < 1e-12));
        assert!((&plain - &c).iter().all(|d| d.abs() < 1e-2));
        // A Gram matrix of the wrong size is refused.
        let err = least_squares_fmap_with_gram(gram.view(), a.view(), b.view()).unwrap_err();
        assert!(matches!(err, FmapError::DimensionMismatch(_)), "{err}");
    }
}
