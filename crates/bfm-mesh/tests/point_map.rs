//! Properties of the checked constructors of `PointMap` and of its composition, on random
//! index lists.

use bfm_mesh::{PointMap, PointMapError};
use proptest::prelude::*;

/// A target size and indices around it: most in range, some at or past it.
fn indices() -> impl Strategy<Value = (usize, Vec<usize>)> {
    (0usize..12).prop_flat_map(|n| (Just(n), prop::collection::vec(0usize..n + 3, 0..20)))
}

/// A chain A → B → C of valid maps.
fn chain() -> impl Strategy<Value = (PointMap, PointMap)> {
    (1usize..10, 1usize..10, 0usize..15).prop_flat_map(|(n_b, n_c, n_a)| {
        (
            prop::collection::vec(0..n_b, n_a),
            prop::collection::vec(0..n_c, n_b),
        )
            .prop_map(move |(ab, bc)| {
                (
                    PointMap::from_indices(ab, n_b).unwrap(),
                    PointMap::from_indices(bc, n_c).unwrap(),
                )
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn constructors_accept_exactly_the_lists_in_range((n, list) in indices()) {
        let first_bad = list.iter().position(|&t| t >= n);
        let from_indices = PointMap::from_indices(list.iter().copied(), n);
        let stored: Vec<u32> = list.iter().map(|&t| u32::try_from(t).unwrap()).collect();
        let new = PointMap::new(stored.clone(), n);
        prop_assert_eq!(&from_indices, &new);
        match first_bad {
            Some(vertex) => prop_assert_eq!(
                new.unwrap_err(),
                PointMapError::TargetOutOfRange { vertex, target: list[vertex], n_target: n }
            ),
            None => {
                let map = new.unwrap();
                prop_assert_eq!((map.len(), map.n_target()), (list.len(), n));
                prop_assert_eq!(map.iter().collect::<Vec<_>>(), list.clone());
                prop_assert_eq!(map.iter().len(), list.len());
                prop_assert_eq!(map.as_slice(), &stored[..]);
                let image = (map.len() - map.many_to_one()) as f64;
                prop_assert_eq!(map.coverage(), if n == 0 { 0.0 } else { image / n as f64 });
                prop_assert_eq!(map.into_vec(), stored);
            }
        }
    }

    #[test]
    fn compose_follows_both_maps_and_checks_sizes((ab, bc) in chain()) {
        let ac = ab.compose(&bc).unwrap();
        prop_assert_eq!((ac.len(), ac.n_target()), (ab.len(), bc.n_target()));
        for v in 0..ab.len() {
            prop_assert_eq!(ac.target(v), bc.target(ab.target(v)));
        }
        prop_assert_eq!(&PointMap::identity(ab.len()).compose(&ab).unwrap(), &ab);
        prop_assert_eq!(&ab.compose(&PointMap::identity(ab.n_target())).unwrap(), &ab);
        // Associativity, with the identity of C at the end.
        let c_id = PointMap::identity(bc.n_target());
        prop_assert_eq!(
            ab.compose(&bc).unwrap().compose(&c_id).unwrap(),
            ab.compose(&bc.compose(&c_id).unwrap()).unwrap()
        );
        let wrong = PointMap::identity(ab.n_target() + 1);
        prop_assert_eq!(
            ab.compose(&wrong).unwrap_err(),
            PointMapError::SizeMismatch { n_target: ab.n_target(), n_source: ab.n_target() + 1 }
        );
    }
}
