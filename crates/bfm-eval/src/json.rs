//! A minimal JSON value, writer and reader (enough for the reports; non-finite numbers
//! are written as `null`). The reader takes any JSON text (RFC 8259), nested at most
//! [`MAX_DEPTH`] deep; `true` and `false` are read but never written.

use std::fmt::Write;

/// Deepest nesting of arrays and objects the reader accepts.
pub(crate) const MAX_DEPTH: usize = 64;

/// A JSON value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Json {
    Null,
    Bool(bool),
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
            Json::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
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

/// Reads a JSON text; the error says what was expected and at which byte.
pub(crate) fn parse(text: &str) -> Result<Json, String> {
    let mut reader = Reader {
        bytes: text.as_bytes(),
        at: 0,
    };
    let value = reader.value(0)?;
    reader.skip_space();
    if reader.at < reader.bytes.len() {
        return Err(reader.error("the end of the text"));
    }
    Ok(value)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn error(&self, expected: &str) -> String {
        match self.bytes.get(self.at) {
            Some(&b) => format!(
                "expected {expected} at byte {}, found {:?}",
                self.at,
                char::from(b)
            ),
            None => format!("expected {expected} at byte {}, found the end", self.at),
        }
    }

    fn skip_space(&mut self) {
        while matches!(self.bytes.get(self.at), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.at += 1;
        }
    }

    fn eat(&mut self, b: u8) -> bool {
        self.skip_space();
        if self.bytes.get(self.at) == Some(&b) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn keyword(&mut self, word: &str, value: Json) -> Result<Json, String> {
        if self.bytes[self.at..].starts_with(word.as_bytes()) {
            self.at += word.len();
            Ok(value)
        } else {
            Err(self.error(word))
        }
    }

    fn value(&mut self, depth: usize) -> Result<Json, String> {
        if depth > MAX_DEPTH {
            return Err(format!(
                "nesting deeper than {MAX_DEPTH} at byte {}",
                self.at
            ));
        }
        self.skip_space();
        match self.bytes.get(self.at) {
            Some(b'n') => self.keyword("null", Json::Null),
            Some(b't') => self.keyword("true", Json::Bool(true)),
            Some(b'f') => self.keyword("false", Json::Bool(false)),
            Some(b'"') => self.string().map(Json::String),
            Some(b'[') => {
                self.at += 1;
                let mut items = Vec::new();
                if !self.eat(b']') {
                    loop {
                        items.push(self.value(depth + 1)?);
                        if self.eat(b']') {
                            break;
                        }
                        if !self.eat(b',') {
                            return Err(self.error("',' or ']'"));
                        }
                    }
                }
                Ok(Json::Array(items))
            }
            Some(b'{') => {
                self.at += 1;
                let mut fields = Vec::new();
                if !self.eat(b'}') {
                    loop {
                        self.skip_space();
                        if self.bytes.get(self.at) != Some(&b'"') {
                            return Err(self.error("a member name"));
                        }
                        let key = self.string()?;
                        if !self.eat(b':') {
                            return Err(self.error("':'"));
                        }
                        fields.push((key, self.value(depth + 1)?));
                        if self.eat(b'}') {
                            break;
                        }
                        if !self.eat(b',') {
                            return Err(self.error("',' or '}'"));
                        }
                    }
                }
                Ok(Json::Object(fields))
            }
            Some(b'-' | b'0'..=b'9') => self.number(),
            _ => Err(self.error("a value")),
        }
    }

    fn number(&mut self) -> Result<Json, String> {
        let start = self.at;
        let digits = |r: &mut Self| {
            let from = r.at;
            while matches!(r.bytes.get(r.at), Some(b'0'..=b'9')) {
                r.at += 1;
            }
            r.at > from
        };
        if self.bytes.get(self.at) == Some(&b'-') {
            self.at += 1;
        }
        let leading_zero = self.bytes.get(self.at) == Some(&b'0');
        if !digits(self)
            || (leading_zero && self.at - start > 1 + usize::from(self.bytes[start] == b'-'))
        {
            self.at = start;
            return Err(self.error("a number"));
        }
        if self.bytes.get(self.at) == Some(&b'.') {
            self.at += 1;
            if !digits(self) {
                return Err(self.error("a digit after the decimal point"));
            }
        }
        if matches!(self.bytes.get(self.at), Some(b'e' | b'E')) {
            self.at += 1;
            if matches!(self.bytes.get(self.at), Some(b'+' | b'-')) {
                self.at += 1;
            }
            if !digits(self) {
                return Err(self.error("a digit in the exponent"));
            }
        }
        // The bytes are ASCII digits, signs, '.', 'e': valid UTF-8 and a valid f64 literal.
        let text = std::str::from_utf8(&self.bytes[start..self.at]).map_err(|e| e.to_string())?;
        text.parse::<f64>()
            .map(Json::Number)
            .map_err(|e| format!("number {text:?} at byte {start}: {e}"))
    }

    fn string(&mut self) -> Result<String, String> {
        self.at += 1; // the opening quote
        let mut out = String::new();
        loop {
            let run = self.at;
            while matches!(self.bytes.get(self.at), Some(&b) if b != b'"' && b != b'\\' && b >= 0x20)
            {
                self.at += 1;
            }
            // The text is a &str and the run stops at ASCII bytes: a whole UTF-8 slice.
            out.push_str(
                std::str::from_utf8(&self.bytes[run..self.at]).map_err(|e| e.to_string())?,
            );
            match self.bytes.get(self.at) {
                Some(b'"') => {
                    self.at += 1;
                    return Ok(out);
                }
                Some(b'\\') => {
                    self.at += 1;
                    let c = match self.bytes.get(self.at) {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'b') => '\u{8}',
                        Some(b'f') => '\u{c}',
                        Some(b'n') => '\n',
                        Some(b'r') => '\r',
                        Some(b't') => '\t',
                        Some(b'u') => {
                            self.at += 1;
                            let unit = self.hex4()?;
                            let code = if (0xD800..0xDC00).contains(&unit) {
                                if !self.bytes[self.at..].starts_with(b"\\u") {
                                    return Err(self.error("the low half of a surrogate pair"));
                                }
                                self.at += 2;
                                let low = self.hex4()?;
                                if !(0xDC00..0xE000).contains(&low) {
                                    return Err(format!(
                                        "invalid low surrogate {low:04x} before byte {}",
                                        self.at
                                    ));
                                }
                                0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00)
                            } else {
                                unit
                            };
                            out.push(char::from_u32(code).ok_or_else(|| {
                                format!("invalid code point {code:04x} before byte {}", self.at)
                            })?);
                            continue;
                        }
                        _ => return Err(self.error("an escape character after the backslash")),
                    };
                    out.push(c);
                    self.at += 1;
                }
                _ => return Err(self.error("the closing quote")),
            }
        }
    }

    fn hex4(&mut self) -> Result<u32, String> {
        let digits = self
            .bytes
            .get(self.at..self.at + 4)
            .and_then(|d| std::str::from_utf8(d).ok())
            .and_then(|d| {
                u32::from_str_radix(d, 16)
                    .ok()
                    .filter(|_| d.bytes().all(|b| b.is_ascii_hexdigit()))
            });
        match digits {
            Some(v) => {
                self.at += 4;
                Ok(v)
            }
            None => Err(self.error("four hexadecimal digits")),
        }
    }
}

impl Json {
    /// The member `key` of an object.
    pub(crate) fn get(&self, key: &str) -> Option<&Json> {
        match self {
            Json::Object(fields) => fields.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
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

    #[test]
    fn reads_back_what_it_writes() {
        let v = Json::object([
            ("name", Json::String("a\"b\\c\n\u{1}é😀".into())),
            ("xs", Json::numbers(&[0.5, -2.25e-7, 1e300, 0.1 + 0.2, 3.0])),
            ("none", Json::Null),
            (
                "flags",
                Json::Array(vec![Json::Bool(true), Json::Bool(false)]),
            ),
            ("empty", Json::Array(vec![])),
            (
                "nested",
                Json::Array(vec![Json::object([("k", Json::Number(1.0))])]),
            ),
            ("o", Json::Object(vec![])),
        ]);
        assert_eq!(parse(&v.to_pretty()), Ok(v));
        assert_eq!(
            parse(r#"{"s": "\u00e9\ud83d\ude00\/"}"#),
            Ok(Json::object([("s", Json::String("é😀/".into()))]))
        );
    }

    #[test]
    fn malformed_text_is_an_error_with_its_position() {
        for bad in [
            "",
            "{",
            "[1,]",
            "[1 2]",
            "{\"a\" 1}",
            "{1: 2}",
            "01",
            "-",
            "1.",
            "1e",
            "\"abc",
            "\"\\x\"",
            "\"\\ud800\"",
            "\"\\u12\"",
            "nul",
            "[1] x",
            "\"a\nb\"",
            "+1",
        ] {
            let e = parse(bad).unwrap_err();
            assert!(e.contains("byte") || e.contains("number"), "{bad:?}: {e}");
        }
        let deep = "[".repeat(MAX_DEPTH + 2) + &"]".repeat(MAX_DEPTH + 2);
        assert!(parse(&deep).unwrap_err().contains("nesting"));
        assert!(parse(&("[".repeat(MAX_DEPTH) + &"]".repeat(MAX_DEPTH))).is_ok());
    }

    proptest::proptest! {
        #[test]
        fn any_text_is_read_or_refused_without_a_panic(text in "\\PC{0,64}") {
            let _ = parse(&text);
        }

        #[test]
        fn numbers_and_strings_round_trip(x in proptest::num::f64::NORMAL, s in "\\PC{0,16}") {
            let v = Json::Array(vec![Json::Number(x), Json::String(s)]);
            proptest::prop_assert_eq!(parse(&v.to_pretty()), Ok(v));
        }
    }
}
