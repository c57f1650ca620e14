//! Per-component normalization of distance fields (components from bfm-mesh).

use bfm_mesh::Components;

/// Shifts `values` on each component of `components` with `reached[c]` so that its minimum
/// is zero; sets the other components to infinity.
pub(crate) fn shift_to_zero(components: &Components, values: &mut [f64], reached: &[bool]) {
    let mut min = vec![f64::INFINITY; components.count()];
    for (v, &x) in values.iter().enumerate() {
        let c = components.label(v);
        min[c] = min[c].min(x);
    }
    for (v, x) in values.iter_mut().enumerate() {
        let c = components.label(v);
        *x = if reached[c] {
            *x - min[c]
        } else {
            f64::INFINITY
        };
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use bfm_mesh::IntrinsicMesh;

    #[test]
    fn two_triangles_and_an_isolated_vertex() {
        let m = IntrinsicMesh::new(7, vec![[0, 1, 2], [4, 5, 6]], vec![[1.0; 3]; 2]).unwrap();
        let c = m.components();
        assert_eq!(c.count(), 3);
        assert_eq!(c.label(0), c.label(2));
        assert_ne!(c.label(0), c.label(4));
        assert_ne!(c.label(3), c.label(4));
        let mut x = vec![3.0, 2.0, 5.0, 1.0, 7.0, 8.0, 9.0];
        let mut reached = vec![false; 3];
        reached[c.label(0)] = true;
        shift_to_zero(&c, &mut x, &reached);
        assert_eq!(&x[..3], &[1.0, 0.0, 3.0]);
        assert!(x[3..].iter().all(|v| v.is_infinite()));
    }
}
