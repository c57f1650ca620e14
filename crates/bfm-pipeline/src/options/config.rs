//! Options as a TOML configuration file: complete when written, any subset of the keys
//! when read (the keys it names replace those of the options it is applied to).

use serde::Deserialize;

use super::MatchOptions;

/// A configuration that cannot be read as options: the TOML parser's message, with the
/// line and the key where it can tell.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ConfigError(pub String);

impl MatchOptions {
    /// These options as a complete TOML configuration, one table per stage (what
    /// `bfm match --print-config` prints; [`MatchOptions::with_toml`] reads it back).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("options serialize as TOML")
    }

    /// These options with the keys of the TOML configuration `text` in place of their own,
    /// tables merged key by key: a file that names `[basis] k = 60` changes only that.
    /// A misspelt key, a value of the wrong type or an unknown name is an error naming the
    /// line and the key.
    ///
    /// ```
    /// use bfm_pipeline::MatchOptions;
    ///
    /// let o = MatchOptions::paper().with_toml("seed = 7\n[basis]\nk = 60\n")?;
    /// assert_eq!((o.seed, o.basis.k, o.recovery), (7, 60, MatchOptions::paper().recovery));
    /// assert!(MatchOptions::default().with_toml("[basis]\nkk = 1").is_err());
    /// # Ok::<(), bfm_pipeline::ConfigError>(())
    /// ```
    pub fn with_toml(&self, text: &str) -> Result<MatchOptions, ConfigError> {
        let error = |e: &dyn std::fmt::Display| ConfigError(e.to_string());
        // Read alone first, so that a misspelt key or a bad value is reported at its line.
        toml::from_str::<MatchOptions>(text).map_err(|e| error(&e))?;
        let given: toml::Table = toml::from_str(text).map_err(|e| error(&e))?;
        self.with_table(given)
    }

    /// These options with the keys of `given` in place of their own, tables merged key by
    /// key.
    pub(super) fn with_table(&self, given: toml::Table) -> Result<MatchOptions, ConfigError> {
        let error = |e: &dyn std::fmt::Display| ConfigError(e.to_string());
        let mut merged = match toml::Value::try_from(self).map_err(|e| error(&e))? {
            toml::Value::Table(table) => table,
            _ => unreachable!("options serialize as a table"),
        };
        merge(&mut merged, given);
        MatchOptions::deserialize(toml::Value::Table(merged)).map_err(|e| error(&e))
    }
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
