//! The orientation score of the pipeline's maps and the fallback that uses it.

use bfm_pipeline::{
    match_prepared, orientation_agreement, MatchOptions, OrientationFallback, PipelineError,
    PreparedShape, Silent,
};

fn small() -> MatchOptions {
    MatchOptions {
        k_basis: 40,
        k_fmap: 15,
        ..MatchOptions::default()
    }
}

/// `options` with a fallback to orientation weight 1 below `threshold`, no margin.
fn with_fallback(options: &MatchOptions, threshold: f64) -> MatchOptions {
    MatchOptions {
        orientation_fallback: Some(OrientationFallback {
            threshold,
            weights: vec![1.0],
            margin: 0.0,
        }),
        ..options.clone()
    }
}

#[test]
fn results_carry_the_agreement_of_their_map_and_the_fallback_keeps_the_best() {
    let pair = bfm_shapes::pose_pair(1000, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small();
    let (pa, pb) = PreparedShape::pair(a, b, &options).unwrap();
    let plain = match_prepared(&pa, &pb, &options, &mut Silent).unwrap();
    assert_eq!(
        plain.orientation_agreement,
        orientation_agreement(a, b, &plain.map)
    );
    assert_eq!(plain.orientation_weight, options.weights.orientation);
    // A correct map of the pose pair keeps the orientation almost everywhere.
    assert!(
        plain.orientation_agreement > 0.8,
        "{}",
        plain.orientation_agreement
    );

    // Threshold 0: never triggered, the same result.
    let never = with_fallback(&options, 0.0);
    let same = match_prepared(&pa, &pb, &never, &mut Silent).unwrap();
    assert_eq!(same.map, plain.map);

    // Always triggered: the candidate solves with weight 1 and the better-oriented map wins.
    let always = with_fallback(&options, 1.0);
    let heavy = MatchOptions {
        weights: bfm_pipeline::EnergyWeights {
            orientation: 1.0,
            ..options.weights
        },
        ..options.clone()
    };
    let candidate = match_prepared(&pa, &pb, &heavy, &mut Silent).unwrap();
    let chosen = match_prepared(&pa, &pb, &always, &mut Silent).unwrap();
    let best = plain
        .orientation_agreement
        .max(candidate.orientation_agreement);
    assert_eq!(chosen.orientation_agreement, best);
    let expected = if candidate.orientation_agreement > plain.orientation_agreement {
        (&candidate.map, 1.0)
    } else {
        (&plain.map, options.weights.orientation)
    };
    assert_eq!((&chosen.map, chosen.orientation_weight), expected);
    assert_eq!(
        chosen.orientation_agreement,
        orientation_agreement(a, b, &chosen.map)
    );
}

#[test]
fn bad_fallback_options_are_rejected() {
    let pair = bfm_shapes::pose_pair(1000, 3).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small();
    let (pa, pb) = PreparedShape::pair(a, b, &options).unwrap();
    for fallback in [
        OrientationFallback {
            threshold: 1.5,
            weights: vec![1.0],
            margin: 0.0,
        },
        OrientationFallback {
            threshold: 0.9,
            weights: vec![f64::NAN],
            margin: 0.0,
        },
        OrientationFallback {
            threshold: 0.9,
            weights: vec![-1.0],
            margin: 0.0,
        },
        OrientationFallback {
            margin: -0.1,
            ..OrientationFallback::default()
        },
    ] {
        let bad = MatchOptions {
            orientation_fallback: Some(fallback),
            ..options.clone()
        };
        let err = match_prepared(&pa, &pb, &bad, &mut Silent).unwrap_err();
        assert!(matches!(err, PipelineError::InvalidOption(_)), "{err}");
        assert!(err.to_string().contains("orientation fallback"), "{err}");
    }
}
