use super::*;

#[test]
fn choices_round_trip_through_their_names() {
    for &k in LaplacianKind::ALL {
        assert_eq!(k.to_string().parse::<LaplacianKind>(), Ok(k));
    }
    for &k in RecoveryKind::ALL {
        assert_eq!(k.to_string().parse::<RecoveryKind>(), Ok(k));
    }
    for &k in RefineKind::ALL {
        assert_eq!(k.to_string().parse::<RefineKind>(), Ok(k));
    }
    for &k in CandidateRank::ALL {
        assert_eq!(k.to_string().parse::<CandidateRank>(), Ok(k));
    }
    for &p in Preset::ALL {
        assert_eq!(p.to_string().parse::<Preset>(), Ok(p));
    }
    let base = MatchOptions::default();
    assert_eq!(Preset::Default.apply(&base), base);
    assert_eq!(Preset::Exact.apply(&base).recovery, RecoveryKind::Exact);
    assert_eq!(CandidateRank::default().name(), "detail-coverage");
    assert!(CandidateRank::DetailPerCoverage.uses_detail() && CandidateRank::Detail.uses_detail());
    assert!(!CandidateRank::Energy.uses_detail());
    assert_eq!("ANCWS".parse::<LaplacianKind>(), Ok(LaplacianKind::Ancws));
    let e = "hungarian".parse::<RecoveryKind>().unwrap_err();
    assert!(e.to_string().contains("balanced, nn, exact"), "{e}");
}

#[test]
fn descriptor_lists_parse_and_deduplicate() {
    assert_eq!(
        parse_descriptor_list("wks, hks,wks").unwrap(),
        vec![DescriptorKind::Wks, DescriptorKind::Hks]
    );
    assert!(parse_descriptor_list("wks,sift").is_err());
    assert!(parse_descriptor_list("").unwrap().is_empty());
}

#[test]
fn options_round_trip_through_toml() {
    for &preset in Preset::ALL {
        let mut options = MatchOptions::default();
        options.descriptors.landmarks = vec![(1, 2), (3, 4)];
        options.refine.regrow = Some(10);
        options.search.screen_k = Some(60);
        let options = preset.apply(&options);
        let text = toml::to_string(&options).unwrap();
        let back: MatchOptions = toml::from_str(&text).unwrap();
        assert_eq!(back, options, "{preset}:\n{text}");
    }
    let all_vertices: MatchOptions =
        toml::from_str("[refine]\nsamples = 0\nregrow = \"off\"").unwrap();
    assert_eq!(all_vertices.refine.samples, None);
    assert_eq!(all_vertices.refine.regrow, None);
    assert_eq!(all_vertices.basis, BasisOptions::default());
}

#[test]
fn toml_names_every_field_the_messages_name() {
    let table: toml::Table =
        toml::from_str(&toml::to_string(&MatchOptions::default()).unwrap()).unwrap();
    for path in crate::OPTION_FIELDS {
        let mut value = Some(&table);
        let mut parts = path.split('.').peekable();
        while let Some(part) = parts.next() {
            let entry = value.and_then(|t| t.get(part));
            if parts.peek().is_none() {
                assert!(
                    entry.is_some() || *path == "descriptors.landmarks",
                    "{path}"
                );
            } else {
                value = entry.and_then(|v| v.as_table());
            }
        }
    }
}

#[test]
fn unknown_keys_and_bad_names_are_refused() {
    let e = toml::from_str::<MatchOptions>("[basis]\nkk = 3").unwrap_err();
    assert!(e.to_string().contains("kk"), "{e}");
    let e = toml::from_str::<MatchOptions>("recovery = \"hungarian\"").unwrap_err();
    assert!(e.to_string().contains("balanced, nn, exact"), "{e}");
    let e = toml::from_str::<MatchOptions>("[descriptors]\nkinds = \"wks,sift\"").unwrap_err();
    assert!(e.to_string().contains("sift"), "{e}");
}
