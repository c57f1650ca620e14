//! A minimal JSON value and writer (enough for the reports; non-finite numbers become
//! `null`).

use std::fmt::Write;

/// A JSON value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Json {
    Null,
    Number(f64),
    String(String),
    Array(Vec<Json>),
    Object(Vec<(String, Json)>),
}

impl Json {
    /// An object from `(key, value)` pairs.
    pub(crate) fn object<K: Into<String>>(fields: impl IntoIterator<Item = (K, Json)>) -> Self {
        Json::Object(fields.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    /// An array of numbers.
    pub(crate) fn numbers(values: &[f64]) -> Self {
        Json::Array(values.iter().map(|&x| Json::Number(x)).collect())
    }

    /// A number, or `null` when absent.
    pub(crate) fn maybe(value: Option<f64>) -> Self {
        value.map_or(Json::Null, Json::Number)
    }

    /// Pretty-printed text: objects one member a line, arrays of scalars on one line.
    pub(crate) fn to_pretty(&self) -> String {
        let mut out = String::new();
        self.write(&mut out, 0);
        out.push('\n');
        out
    }

    fn is_scalar(&self) -> bool {
        !matches!(self, Json::Array(_) | Json::Object(_))
    }

    fn write(&self, out: &mut String, indent: usize) {
        match self {
            Json::Null => out.push_str("null"),
            Json::Number(x) if x.is_finite() => {
                let _ = write!(out, "{x}");
            }
            Json::Number(_) => out.push_str("null"),
            Json::String(s) => write_string(out, s),
            Json::Array(items) if items.iter().all(Json::is_scalar) => {
                out.push('[');
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    item.write(out, indent);
                }
                out.push(']');
            }
            Json::Array(items) => {
                write_block(out, indent, '[', ']', items.iter().map(|v| (None, v)));
            }
            Json::Object(fields) => {
                write_block(
                    out,
                    indent,
                    '{',
                    '}',
                    fields.iter().map(|(k, v)| (Some(k.as_str()), v)),
                );
            }
        }
    }
}

fn write_block<'a>(
    out: &mut String,
    indent: usize,
    open: char,
    close: char,
    items: impl ExactSizeIterator<Item = (Option<&'a str>, &'a Json)>,
) {
    if items.len() == 0 {
        out.push(open);
        out.push(close);
        return;
    }
    out.push(open);
    let n = items.len();
    for (i, (key, value)) in items.enumerate() {
        out.push('\n');
        push_indent(out, indent + 1);
        if let Some(k) = key {
            write_string(out, k);
            out.push_str(": ");
        }
        value.write(out, indent + 1);
        if i + 1 < n {
            out.push(',');
        }
    }
    out.push('\n');
    push_indent(out, indent);
    out.push(close);
}

fn push_indent(out: &mut String, level: usize) {
    for _ in 0..level {
        out.push_str("  ");
    }
}

fn write_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_valid_pretty_json() {
        let v = Json::object([
            ("name", Json::String("a\"b\\c\n\u{1}".into())),
            ("xs", Json::numbers(&[0.5, f64::INFINITY, 2.0])),
            ("none", Json::maybe(None)),
            ("empty", Json::Array(vec![])),
            (
                "nested",
                Json::Array(vec![Json::object([("k", Json::Number(1.0))])]),
            ),
        ]);
        let text = v.to_pretty();
        let expected = "{\n  \"name\": \"a\\\"b\\\\c\\n\\u0001\",\n  \"xs\": [0.5, null, 2],\n  \"none\": null,\n  \"empty\": [],\n  \"nested\": [\n    {\n      \"k\": 1\n    }\n  ]\n}\n";
        assert_eq!(text, expected);
    }
}
