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

    /// A small deterministic generator (xorshift64*), for the seeded fuzz run.
    struct Rng(u64);

    impl Rng {
        fn below(&mut self, n: usize) -> usize {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 33) as usize % n.max(1)
        }
    }

    /// Whatever the file says, reading it never panics; what it accepts prints back to the
    /// same options, and the pipeline's own check takes it without panicking either.
    fn check(text: &str) {
        let base = MatchOptions::default();
        let Ok(options) = apply_config_text(&base, text) else {
            return;
        };
        let printed = config_text(&options);
        let again = apply_config_text(&base, &printed).expect("a printed file reads back");
        // NaN is no value of its own: compare the printed forms.
        assert_eq!(config_text(&again), printed, "{text:?}");
        let sphere = bfm::shapes::icosphere(3);
        let _ = bfm::pipeline::check_options(&sphere, &sphere, &options);
    }

    #[test]
    fn seeded_fuzz_of_configuration_files() {
        let seed = config_text(&MatchOptions::paper());
        let lines: Vec<&str> = seed.lines().collect();
        let tokens = [
            "0",
            "-1",
            "1e999",
            "nan",
            "inf",
            "-0.0",
            "\"x\"",
            "\"\"",
            "[]",
            "{}",
            "true",
            "[1, 2]",
            "[[1, 2]]",
            "\"8..3\"",
            "\"off\"",
            "18446744073709551616",
            "=",
            "[",
            "\"hks,,wks\"",
            "\"WKS\"",
        ];
        // Every truncation at a character boundary.
        for (i, _) in seed.char_indices() {
            check(&seed[..i]);
        }
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..3000 {
            let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            for _ in 0..1 + rng.below(3) {
                let i = rng.below(edited.len());
                match rng.below(4) {
                    // A value replaced by a token.
                    0 => {
                        if let Some((key, _)) = edited[i].split_once(" = ") {
                            edited[i] = format!("{key} = {}", tokens[rng.below(tokens.len())]);
                        }
                    }
                    // A line deleted or duplicated.
                    1 => {
                        edited.remove(i);
                    }
                    2 => {
                        let line = edited[i].clone();
                        edited.insert(i, line);
                    }
                    // A byte of the line changed.
                    _ => {
                        let mut bytes = edited[i].clone().into_bytes();
                        if !bytes.is_empty() {
                            let j = rng.below(bytes.len());
                            bytes[j] = b" =[]\".,0aZ\n#"[rng.below(12)];
                        }
                        edited[i] = String::from_utf8_lossy(&bytes).into_owned();
                    }
                }
                if edited.is_empty() {
                    break;
                }
            }
            check(&edited.join("\n"));
        }
    }
}
