//! Dense symmetric positive definite solves (the `k × k` row systems of the closed form,
//! the `k² × k²` system of the direct solver), by faer's Cholesky: no LAPACK call, so they may
//! run from several threads at once (OpenBLAS 0.3.21's threaded factorizations crash when
//! called concurrently).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};
use ndarray::{Array2, ArrayView2};

/// Solves `S X = R` for a symmetric positive definite `S` (`k × k`, its lower triangle is
/// read) and `R` (`k × r`) by Cholesky. `None` when `S` is not numerically positive
/// definite (a squared pivot at or below `1e-12 ·` the largest diagonal entry) or the
/// solution is not finite.
pub(crate) fn spd_solve(
    system: ArrayView2<'_, f64>,
    rhs: ArrayView2<'_, f64>,
) -> Option<Array2<f64>> {
    let k = system.nrows();
    debug_assert_eq!(system.ncols(), k);
    debug_assert_eq!(rhs.nrows(), k);
    // Sequential: even the 900 × 900 direct system takes milliseconds, and rayon's
    // barriers inside the factorization stall when the cores are shared.
    let par = Par::Seq;
    let largest = (0..k).fold(0.0f64, |m, j| m.max(system[[j, j]]));
    let mut l = Mat::from_fn(k, k, |i, j| system[[i, j]]);
    let mut memory = MemBuffer::new(cholesky_in_place_scratch::<f64>(k, par, Default::default()));
    cholesky_in_place(
        l.as_mut(),
        Default::default(),
        par,
        MemStack::new(&mut memory),
        Default::default(),
    )
    .ok()?;
    if (0..k).any(|j| l[(j, j)].powi(2) <= 1e-12 * largest) {
        return None;
    }
    let mut x = Mat::from_fn(k, rhs.ncols(), |i, j| rhs[[i, j]]);
    solve_lower_triangular_in_place(l.as_ref(), x.as_mut(), par);
    solve_upper_triangular_in_place(l.transpose(), x.as_mut(), par);
    let x = Array2::from_shape_fn((k, rhs.ncols()), |(i, j)| x[(i, j)]);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn solves_and_refuses_singular_systems() {
        let s = array![[4.0, 1.0], [1.0, 3.0]];
        let r = array![[1.0, 0.0], [2.0, 1.0]];
        let x = spd_solve(s.view(), r.view()).unwrap();
        let back = s.dot(&x);
        assert!((back - &r).iter().all(|v| v.abs() < 1e-12));
        let singular = array![[1.0, 1.0], [1.0, 1.0]];
        assert!(spd_solve(singular.view(), r.view()).is_none());
        let indefinite = array![[1.0, 2.0], [2.0, 1.0]];
        assert!(spd_solve(indefinite.view(), r.view()).is_none());
    }
}
