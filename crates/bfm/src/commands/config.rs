//! `--config FILE.toml`: options read from a TOML file, laid out as
//! [`bfm::pipeline::MatchOptions`] (one table per stage: `[basis]`, `[descriptors]`,
//! `[energy]`, `[search]`, `[refine]`, and `recovery` and `seed` at the top). Every key is
//! optional: the file changes the options of the preset it is applied to. `bfm match
//! --print-config` writes a complete file ([`MatchOptions::to_toml`]).

use std::path::Path;

use bfm::pipeline::MatchOptions;

use crate::error::CliError;

/// `base` with the options of the TOML file at `path` in place of its own
/// ([`MatchOptions::with_toml`]); errors name the file.
pub fn apply_config(base: &MatchOptions, path: &Path) -> Result<MatchOptions, CliError> {
    let bad = |message: String| CliError::InFile {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("reading: {e}")))?;
    base.with_toml(&text).map_err(|e| bad(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use bfm::pipeline::{Preset, RecoveryKind};

    /// `base` with the TOML `text` applied, the error as text.
    fn with_toml(base: &MatchOptions, text: &str) -> Result<MatchOptions, String> {
        base.with_toml(text).map_err(|e| e.to_string())
    }

    #[test]
    fn a_file_changes_only_the_keys_it_names() {
        let paper = MatchOptions::paper();
        let o = with_toml(&paper, "seed = 7\n[basis]\nk = 60\n").unwrap();
        assert_eq!((o.seed, o.basis.k), (7, 60));
        assert_eq!(o.basis.k_fmap, paper.basis.k_fmap);
        assert_eq!(o.recovery, RecoveryKind::Balanced);
        assert_eq!(o.descriptors, paper.descriptors);
    }

    #[test]
    fn a_printed_config_reads_back_as_the_same_options() {
        for &preset in Preset::ALL {
            let options = preset.apply(&MatchOptions::default());
            let text = options.to_toml();
            assert_eq!(with_toml(&MatchOptions::default(), &text).unwrap(), options);
        }
    }

    #[test]
    fn bad_files_say_what_and_where() {
        let o = MatchOptions::default();
        let e = with_toml(&o, "[basis]\nk = 60\nk_fmap = \"thirty\"\n").unwrap_err();
        assert!(e.contains("line 3") && e.contains("k_fmap"), "{e}");
        let e = with_toml(&o, "[search]\nkept = 2\n").unwrap_err();
        assert!(e.contains("kept") && e.contains("sign_starts"), "{e}");
        let e = with_toml(&o, "recovery = \"hungarian\"\n").unwrap_err();
        assert!(e.contains("balanced, nn, exact"), "{e}");
        assert!(with_toml(&o, "[basis\n").is_err());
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
        let Ok(options) = with_toml(&base, text) else {
            return;
        };
        let printed = options.to_toml();
        let again = with_toml(&base, &printed).expect("a printed file reads back");
        // NaN is no value of its own: compare the printed forms.
        assert_eq!(again.to_toml(), printed, "{text:?}");
        let sphere = bfm::shapes::icosphere(3);
        let _ = bfm::pipeline::check_options(&sphere, &sphere, &options);
    }

    #[test]
    fn seeded_fuzz_of_configuration_files() {
        let seed = MatchOptions::paper().to_toml();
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
