//! The options a front end sets by a short name: the command line's flags without their
//! dashes (`sign_starts` is `--sign-starts`) and the Python package's keywords, each with
//! its key in a configuration file.

use serde::Deserialize;

use super::config::ConfigError;
use super::MatchOptions;

/// Every option with a short name, as `(name, key)`: the name is the command line's flag
/// with `_` for `-` and the Python package's keyword, the key its dotted path in a
/// configuration file ([`MatchOptions::to_toml`]) and in the pipeline's messages.
pub const OPTION_NAMES: &[(&str, &str)] = &[
    ("k", "basis.k"),
    ("k_fmap", "basis.k_fmap"),
    ("laplacian", "basis.laplacian"),
    ("cloud_neighbors", "basis.cloud_neighbors"),
    ("descriptors", "descriptors.kinds"),
    ("landmarks", "descriptors.landmarks"),
    ("detail_k", "descriptors.detail_k"),
    ("orientation", "energy.orientation"),
    ("fmap_solver", "energy.solver"),
    ("w_descr", "energy.weights.descriptors"),
    ("w_lap", "energy.weights.laplacian"),
    ("w_dcomm", "energy.weights.commutativity"),
    ("w_orient", "energy.weights.orientation"),
    ("sign_functions", "search.sign_functions"),
    ("start_samples", "search.samples"),
    ("screen_k", "search.screen_k"),
    ("sign_starts", "search.sign_starts"),
    ("sign_starts_widened", "search.sign_starts_widened"),
    ("widen_orientation", "search.widen_orientation"),
    ("finalists", "search.finalists"),
    ("repair", "search.repair"),
    ("repair_k", "search.repair_k"),
    ("start_detail_weight", "search.detail_weight"),
    ("start_rank", "search.rule.rank"),
    ("min_overlap", "search.rule.min_overlap"),
    ("overlap_waiver", "search.rule.overlap_waiver"),
    ("widen_below", "search.rule.widen_below"),
    ("final_below", "search.rule.final_below"),
    ("confirm_overlap", "search.rule.confirm_overlap"),
    ("final_margin", "search.rule.final_margin"),
    ("recovery", "recovery"),
    ("refine", "refine.kind"),
    ("zoomout_step", "refine.zoomout_step"),
    ("refine_samples", "refine.samples"),
    ("regrow", "refine.regrow"),
    ("detail_weight", "refine.detail_weight"),
    ("extrinsic_weight", "refine.extrinsic_weight"),
    ("seed", "seed"),
];

/// The configuration key of the option named `name` ([`OPTION_NAMES`]).
pub fn option_key(name: &str) -> Option<&'static str> {
    OPTION_NAMES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, k)| *k)
}

/// The short name of the option at configuration key `key` ([`OPTION_NAMES`]).
pub fn option_name(key: &str) -> Option<&'static str> {
    OPTION_NAMES
        .iter()
        .find(|(_, k)| *k == key)
        .map(|(n, _)| *n)
}

impl MatchOptions {
    /// These options with the value at configuration key `key` (a dotted path,
    /// `"search.sign_starts"`) replaced by `value`, written as in a configuration file
    /// ([`MatchOptions::with_toml`]). An unknown key or a value of the wrong type is an
    /// error naming the key.
    ///
    /// ```
    /// use bfm_pipeline::MatchOptions;
    ///
    /// let o = MatchOptions::default().with_value("search.rule.rank", "energy".into())?;
    /// assert_eq!(o.search.rule.rank, bfm_pipeline::CandidateRank::Energy);
    /// assert!(MatchOptions::default().with_value("basis.k", "many".into()).is_err());
    /// # Ok::<(), bfm_pipeline::ConfigError>(())
    /// ```
    pub fn with_value(&self, key: &str, value: toml::Value) -> Result<MatchOptions, ConfigError> {
        let mut given = toml::Table::new();
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let table = parts.iter().fold(&mut given, |table, part| {
            match table
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            {
                toml::Value::Table(inner) => inner,
                _ => unreachable!("inserted as a table"),
            }
        });
        table.insert(last.to_string(), value);
        let error = |e: &dyn std::fmt::Display| ConfigError(format!("`{key}`: {e}"));
        // Read alone first, so that the error is about this key.
        MatchOptions::deserialize(toml::Value::Table(given.clone())).map_err(|e| error(&e))?;
        self.with_table(given).map_err(|e| error(&e))
    }

    /// These options with the value of the option named `name` ([`OPTION_NAMES`])
    /// replaced by `value` ([`MatchOptions::with_value`]); an unknown name is an error
    /// that lists the known ones.
    pub fn with_named(&self, name: &str, value: toml::Value) -> Result<MatchOptions, ConfigError> {
        let Some(key) = option_key(name) else {
            let names: Vec<&str> = OPTION_NAMES.iter().map(|(n, _)| *n).collect();
            return Err(ConfigError(format!(
                "unknown option {name:?}: expected one of {}",
                names.join(", ")
            )));
        };
        self.with_value(key, value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_sets_its_key_and_names_are_unique() {
        let defaults: toml::Table = toml::from_str(&MatchOptions::default().to_toml()).unwrap();
        for (i, (name, key)) in OPTION_NAMES.iter().enumerate() {
            assert!(OPTION_NAMES[..i].iter().all(|(n, k)| n != name && k != key));
            // The default's own value, set by name, gives the default back.
            let value = key
                .split('.')
                .try_fold(&toml::Value::Table(defaults.clone()), |v, part| v.get(part))
                .unwrap_or_else(|| panic!("{key} is no key of the configuration"))
                .clone();
            let set = MatchOptions::default().with_named(name, value).unwrap();
            assert_eq!(set, MatchOptions::default(), "{name}");
            assert_eq!(option_name(key), Some(*name));
        }
    }

    #[test]
    fn values_are_read_as_in_a_configuration_file() {
        let o = MatchOptions::default();
        let set = |name: &str, value: toml::Value| o.with_named(name, value).unwrap();
        assert_eq!(set("k", 60.into()).basis.k, 60);
        assert_eq!(set("refine_samples", 0.into()).refine.samples, None);
        assert_eq!(set("regrow", "off".into()).refine.regrow, None);
        assert_eq!(
            set("cloud_neighbors", 12.into())
                .basis
                .cloud_neighbors
                .max(),
            12
        );
        let pairs = toml::Value::Array(vec![toml::Value::Array(vec![1.into(), 2.into()])]);
        assert_eq!(set("landmarks", pairs).descriptors.landmarks.len(), 1);
        let wrong = o.with_named("k", "many".into()).unwrap_err().to_string();
        assert!(wrong.starts_with("`basis.k`: "), "{wrong}");
        let unknown = o.with_named("kk", 1.into()).unwrap_err().to_string();
        assert!(
            unknown.contains("unknown option \"kk\": expected one of k, k_fmap"),
            "{unknown}"
        );
        assert!(o.with_value("basis.kk", 1.into()).is_err());
    }
}
