//! How the options that are not plain numbers are written in configuration files: as the
//! text of their command-line flags (a choice by its name, a descriptor list
//! comma-separated (or an array of names), a neighbour range `MIN..MAX`, an optional size as 0 for "none", the
//! regrowth as a count or `off`), so that a configuration file and a command line read
//! alike.

use std::fmt::Display;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serializer};

/// A value parsed from its text with `FromStr` (numbers are accepted as their text).
pub(crate) fn deserialize<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: FromStr,
    T::Err: Display,
{
    let text = Text::deserialize(d)?.0;
    text.parse().map_err(serde::de::Error::custom)
}

/// A value written as its `Display` text.
pub(crate) fn serialize<S: Serializer, T: Display>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(value)
}

/// A string, or an integer taken as its decimal text.
struct Text(String);

impl<'de> Deserialize<'de> for Text {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Text;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a name or a number")
            }
            fn visit_str<E>(self, v: &str) -> Result<Text, E> {
                Ok(Text(v.to_string()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Text, E> {
                Ok(Text(v.to_string()))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Text, E> {
                Ok(Text(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A descriptor list, written comma-separated (`"wks,detail"`).
pub(crate) mod descriptors {
    use bfm_descriptors::DescriptorKind;
    use serde::{Deserialize, Deserializer, Serializer};

    use crate::options::choice::{descriptor_list, parse_descriptor_list};

    pub(crate) fn serialize<S: Serializer>(
        kinds: &[DescriptorKind],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.serialize_str(&descriptor_list(kinds))
    }

    /// The list comma-separated in one string, or an array of names.
    #[derive(Deserialize)]
    #[serde(
        untagged,
        expecting = "descriptor names: \"wks,detail\" or [\"wks\", \"detail\"]"
    )]
    enum List {
        Text(String),
        Names(Vec<String>),
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<DescriptorKind>, D::Error> {
        let text = match List::deserialize(d)? {
            List::Text(text) => text,
            List::Names(names) => names.join(","),
        };
        parse_descriptor_list(&text).map_err(serde::de::Error::custom)
    }
}

/// An optional size written as 0 for `None` (as its flag: `--refine-samples 0`, all
/// vertices; `--screen-k 0`, the basis size).
pub(crate) mod zero_is_none {
    use serde::{Deserialize, Deserializer, Serializer};

    pub(crate) fn serialize<S: Serializer>(n: &Option<usize>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(n.unwrap_or(0) as u64)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
        Ok(Some(usize::deserialize(d)?).filter(|&n| n > 0))
    }
}

/// An optional count written as the count or `"off"` (as `--regrow`).
pub(crate) mod count_or_off {
    use serde::{Deserializer, Serializer};

    use super::Text;
    use serde::Deserialize;

    pub(crate) fn serialize<S: Serializer>(n: &Option<usize>, s: S) -> Result<S::Ok, S::Error> {
        match n {
            Some(n) => s.serialize_u64(*n as u64),
            None => s.serialize_str("off"),
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
        crate::options::parse_count_or_off(&Text::deserialize(d)?.0)
            .map_err(serde::de::Error::custom)
    }
}
