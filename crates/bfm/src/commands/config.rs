//! `--config FILE.toml`: options read from a TOML file, laid out as
//! [`bfm::pipeline::MatchOptions`] (one table per stage: `[basis]`, `[descriptors]`,
//! `[energy]`, `[search]`, `[refine]`, and `recovery` and `seed` at the top). Every key is
//! optional: the file changes the options of the preset it is applied to. `bfm match
//! --print-config` writes a complete file.

use std::path::Path;

use bfm::pipeline::MatchOptions;
use serde::Deserialize;

use crate::error::CliError;

/// `base` with the options of the TOML file at `path` in place of its own.
pub fn apply_config(base: &MatchOptions, path: &Path) -> Result<MatchOptions, CliError> {
    let bad = |message: String| CliError::InFile {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("reading: {e}")))?;
    apply_config_text(base, &text).map_err(bad)
}

/// `base` with the options of the TOML `text` in place of its own; the error says what is
/// wrong and where.
pub fn apply_config_text(base: &MatchOptions, text: &str) -> Result<MatchOptions, String> {
    // Read alone first, so that a misspelt key or a bad value is reported at its line.
    toml::from_str::<MatchOptions>(text).map_err(|e| e.to_string())?;
    let given: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut merged = match toml::Value::try_from(base).map_err(|e| e.to_string())? {
        toml::Value::Table(table) => table,
        _ => unreachable!("options serialize as a table"),
    };
    merge(&mut merged, given);
    MatchOptions::deserialize(toml::Value::Table(merged)).map_err(|e| e.to_string())
}

/// `options` as a complete TOML file.
pub fn config_text(options: &MatchOptions) -> String {
    toml::to_string(options).expect("options serialize as TOML")
}

/// `into` with every key of `from` in its place, tables merged key by key.
fn merge(into: &mut toml::Table, from: toml::Table) {
    for (key, value) in from {
        match (into.get_mut(&key), value) {
            (Some(toml::Value::Table(inner)), toml::Value::Table(value)) => merge(inner, value),
            (_, value) => {
                into.insert(key, value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bfm::pipeline::{Preset, RecoveryKind};

    #[test]
    fn a_file_changes_only_the_keys_it_names() {
        let paper = MatchOptions::paper();
        let o = apply_config_text(&paper, "seed = 7\n[basis]\nk = 60\n").unwrap();
        assert_eq!((o.seed, o.basis.k), (7, 60));
        assert_eq!(o.basis.k_fmap, paper.basis.k_fmap);
        assert_eq!(o.recovery, RecoveryKind::Balanced);
        assert_eq!(o.descriptors, paper.descriptors);
    }

    #[test]
    fn a_printed_config_reads_back_as_the_same_options() {
        for &preset in Preset::ALL {
            let options = preset.apply(&MatchOptions::default());
            let text = config_text(&options);
            assert_eq!(
                apply_config_text(&MatchOptions::default(), &text).unwrap(),
                options
            );
        }
    }

    #[test]
    fn bad_files_say_what_and_where() {
        let o = MatchOptions::default();
        let e = apply_config_text(&o, "[basis]\nk = 60\nk_fmap = \"thirty\"\n").unwrap_err();
        assert!(e.contains("line 3") && e.contains("k_fmap"), "{e}");
        let e = apply_config_text(&o, "[search]\nkept = 2\n").unwrap_err();
        assert!(e.contains("kept") && e.contains("sign_starts"), "{e}");
        let e = apply_config_text(&o, "recovery = \"hungarian\"\n").unwrap_err();
        assert!(e.contains("balanced, nn, exact"), "{e}");
        assert!(apply_config_text(&o, "[basis\n").is_err());
    }
}
