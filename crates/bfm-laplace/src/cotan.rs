//! Cotangents of one triangle from its edge lengths, and the degeneracy rule (defined in
//! `bfm_mesh`, which also repairs meshes by it).

use bfm_mesh::triangle_area;
pub use bfm_mesh::{is_degenerate_triangle, DEGENERATE_AREA_RATIO};

/// [`is_degenerate_triangle`] given the triangle's area.
fn is_degenerate_with_area(l: [f64; 3], area: f64) -> bool {
    let longest = l[0].max(l[1]).max(l[2]);
    area <= DEGENERATE_AREA_RATIO * longest * longest
}

/// Cotangents of the three corner angles of the triangle with side lengths `l` (`l[i]`
/// opposite corner `i`): `cot θᵢ = (ℓⱼ² + ℓₖ² − ℓᵢ²) / (4A)`. `None` for a degenerate
/// triangle, so the result is always finite.
pub fn corner_cotangents(l: [f64; 3]) -> Option<[f64; 3]> {
    let area = triangle_area(l);
    if is_degenerate_with_area(l, area) {
        return None;
    }
    let four_area = 4.0 * area;
    let sq = l.map(|x| x * x);
    Some(std::array::from_fn(|i| {
        (sq[(i + 1) % 3] + sq[(i + 2) % 3] - sq[i]) / four_area
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_isosceles() {
        let c = corner_cotangents([2f64.sqrt(), 1.0, 1.0]).unwrap();
        assert!(c[0].abs() < 1e-15);
        assert!((c[1] - 1.0).abs() < 1e-14 && (c[2] - 1.0).abs() < 1e-14);
    }

    #[test]
    fn equilateral_cotangents_sum_to_sqrt3() {
        let c = corner_cotangents([0.7; 3]).unwrap();
        assert!((c.iter().sum::<f64>() - 3f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn degenerate_triangles_have_no_cotangents() {
        // Collinear, triangle inequality violated, zero side, a 1e-9 sliver.
        for l in [[2.0, 1.0, 1.0], [3.0, 1.0, 1.0], [0.0, 1.0, 1.0], [0.0; 3]] {
            assert!(corner_cotangents(l).is_none(), "{l:?}");
        }
        let h: f64 = 1e-9; // isoceles cap of height h over a unit base
        let s = (0.25 + h * h).sqrt();
        assert!(corner_cotangents([1.0, s, s]).is_none());
    }

    #[test]
    fn thin_but_valid_sliver_is_kept_and_finite() {
        let h: f64 = 1e-3;
        let s = (0.25 + h * h).sqrt();
        let c = corner_cotangents([1.0, s, s]).unwrap();
        assert!(c.iter().all(|x| x.is_finite()));
        // cot of the obtuse apex ≈ −1/(4h)·(1 − 4h²), base angles ≈ 1/(2h).
        let apex = (4.0 * h * h - 1.0) / (4.0 * h);
        assert!((c[0] - apex).abs() < 1e-7 * apex.abs());
        assert!((c[1] - 0.5 / h).abs() < 1e-6);
    }
}
