//! A single-pass cursor over a line-oriented text file in memory.
//!
//! The cursor stands on one line at a time ([`Cursor::next_line`] skips blank and
//! comment-only lines) and hands out the line's whitespace-separated tokens; numbers
//! are parsed in place, so typical files are scanned once, byte by byte, without UTF-8
//! validation or allocation.
//!
//! Every text format reads through this cursor, so they all share its conventions: a
//! leading UTF-8 byte-order mark is skipped, and lines may end in `\n` (Unix), `\r\n`
//! (Windows) or a lone `\r` (classic Mac OS), even mixed within one file.

use crate::error::{show_token, IoError, IoErrorKind};
use crate::number::{fast_f64_prefix, parse_f64, u64_prefix};

/// Position in a text, one line at a time.
#[derive(Clone)]
pub(crate) struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// 1-based number of the current line; 0 before the first.
    line: usize,
    /// Byte that starts a comment running to the end of the line.
    comment: Option<u8>,
}

/// The UTF-8 encoding of U+FEFF, which some editors put at the start of text files.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// `text` without a leading UTF-8 byte-order mark.
pub(crate) fn strip_bom(text: &[u8]) -> &[u8] {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// Space, tab, vertical tab, form feed: whitespace within a line.
fn is_inline_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\x0b' | b'\x0c')
}

/// Line feed or carriage return: the start of a line break.
fn is_line_break(b: u8) -> bool {
    matches!(b, b'\n' | b'\r')
}

/// The length of the line break at the start of `bytes`: 2 for `\r\n`, 1 for a lone
/// `\n` or `\r`, 0 if `bytes` does not start with one.
fn line_break_len(bytes: &[u8]) -> usize {
    match bytes {
        [b'\r', b'\n', ..] => 2,
        [b, ..] if is_line_break(*b) => 1,
        _ => 0,
    }
}

impl<'a> Cursor<'a> {
    /// A cursor before the first line of `text` (after its byte-order mark, if any).
    pub(crate) fn new(text: &'a [u8], comment: Option<u8>) -> Self {
        Self {
            bytes: strip_bom(text),
            pos: 0,
            line: 0,
            comment,
        }
    }

    /// The 1-based current line (after the end: the last line).
    pub(crate) fn line(&self) -> usize {
        self.line.max(1)
    }

    /// Moves to the next line with a token; `false` at the end of the text.
    pub(crate) fn next_line(&mut self) -> bool {
        if self.line > 0 {
            self.skip_past_newline();
        }
        while self.pos < self.bytes.len() {
            self.line += 1;
            self.skip_inline_space();
            match self.bytes.get(self.pos) {
                None => return false,
                Some(&b) if is_line_break(b) => self.pos += line_break_len(&self.bytes[self.pos..]),
                Some(&b) if Some(b) == self.comment => self.skip_past_newline(),
                Some(_) => return true,
            }
        }
        false
    }

    fn skip_past_newline(&mut self) {
        self.pos = self.next_line_start();
    }

    /// Where the line after the current position starts (the end of the text if none).
    fn next_line_start(&self) -> usize {
        let rest = &self.bytes[self.pos..];
        match rest.iter().position(|&b| is_line_break(b)) {
            Some(i) => self.pos + i + line_break_len(&rest[i..]),
            None => self.bytes.len(),
        }
    }

    fn skip_inline_space(&mut self) {
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|&b| is_inline_space(b))
        {
            self.pos += 1;
        }
    }

    /// Whether `b` ends a token.
    fn is_delimiter(&self, b: Option<&u8>) -> bool {
        match b {
            None => true,
            Some(&b) => is_line_break(b) || is_inline_space(b) || Some(b) == self.comment,
        }
    }

    /// The next token of the current line, if any.
    pub(crate) fn token(&mut self) -> Option<&'a [u8]> {
        self.skip_inline_space();
        let start = self.pos;
        while !self.is_delimiter(self.bytes.get(self.pos)) {
            self.pos += 1;
        }
        (self.pos > start).then(|| &self.bytes[start..self.pos])
    }

    /// The rest of the current line, from the cursor to the line break (or comment).
    pub(crate) fn rest_of_line(&self) -> &'a [u8] {
        let rest = &self.bytes[self.pos..];
        let end = rest
            .iter()
            .position(|&b| is_line_break(b) || Some(b) == self.comment)
            .unwrap_or(rest.len());
        &rest[..end]
    }

    /// The bytes after the current line's line break.
    ///
    /// A `\r\n` counts as one break, unless the text's first line ends in a lone `\r`:
    /// then only the `\r` does, so that binary data following a header written with
    /// classic Mac OS line breaks may start with a `\n` byte.
    pub(crate) fn after_line(&self) -> &'a [u8] {
        let start = self.next_line_start();
        let lone_cr_text = {
            let first_break = self.bytes.iter().position(|&b| is_line_break(b));
            first_break
                .is_some_and(|i| line_break_len(&self.bytes[i..]) == 1 && self.bytes[i] == b'\r')
        };
        let crlf = start >= 2 && &self.bytes[start - 2..start] == b"\r\n";
        if lone_cr_text && crlf {
            &self.bytes[start - 1..]
        } else {
            &self.bytes[start..]
        }
    }

    /// The next token, or an error naming what was `expected`.
    pub(crate) fn expect(&mut self, expected: &str) -> Result<&'a [u8], IoError> {
        self.token().ok_or_else(|| {
            self.error(IoErrorKind::Malformed(format!(
                "line ends early: expected {expected}"
            )))
        })
    }

    /// The next token as a float (parsed in place when possible).
    pub(crate) fn f64(&mut self, what: &'static str) -> Result<f64, IoError> {
        self.skip_inline_space();
        if let Some((value, len)) = fast_f64_prefix(&self.bytes[self.pos..]) {
            if self.is_delimiter(self.bytes.get(self.pos + len)) {
                self.pos += len;
                return Ok(value);
            }
        }
        let token = self.expect(what)?;
        parse_f64(token).ok_or_else(|| self.bad(what, token))
    }

    /// The next token as an unsigned integer (parsed in place).
    pub(crate) fn u64(&mut self, what: &'static str) -> Result<u64, IoError> {
        self.skip_inline_space();
        if let Some((value, len)) = u64_prefix(&self.bytes[self.pos..]) {
            if self.is_delimiter(self.bytes.get(self.pos + len)) {
                self.pos += len;
                return Ok(value);
            }
        }
        let token = self.expect(what)?;
        Err(self.bad(what, token))
    }

    /// An error at the current line.
    pub(crate) fn error(&self, kind: impl Into<IoErrorKind>) -> IoError {
        IoError::at_line(self.line(), kind)
    }

    /// A "bad number" error for `token` at the current line.
    pub(crate) fn bad(&self, expected: &'static str, token: &[u8]) -> IoError {
        self.error(IoErrorKind::BadNumber {
            expected,
            token: show_token(token),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &[u8]) -> Vec<(usize, Vec<&[u8]>)> {
        let mut cursor = Cursor::new(text, Some(b'#'));
        let mut out = Vec::new();
        while cursor.next_line() {
            let tokens = std::iter::from_fn(|| cursor.token()).collect();
            out.push((cursor.line(), tokens));
        }
        out
    }

    #[test]
    fn skips_blank_and_comment_lines() {
        let text = b"# head\n\n a b#c\r\n\t\n1 2\n  ";
        assert_eq!(
            lines(text),
            vec![(3, vec![&b"a"[..], b"b"]), (5, vec![&b"1"[..], b"2"])]
        );
        assert_eq!(lines(b"x"), vec![(1, vec![&b"x"[..]])]);
        assert!(lines(b"").is_empty());
    }

    #[test]
    fn next_line_skips_unread_tokens() {
        let mut c = Cursor::new(b"1 2 3\n4\n", None);
        assert!(c.next_line());
        assert_eq!(c.u64("n").unwrap(), 1);
        assert!(c.next_line());
        assert_eq!((c.line(), c.u64("n").unwrap()), (2, 4));
        assert!(!c.next_line());
        assert_eq!(c.line(), 2);
    }

    #[test]
    fn typed_tokens_report_line() {
        let mut c = Cursor::new(b"\n\n1 x 2.5e1 7z", None);
        assert!(c.next_line());
        assert_eq!(c.u64("a count").unwrap(), 1);
        let e = c.f64("a coordinate").unwrap_err();
        assert_eq!(e.to_string(), "<input>:3: expected a coordinate, found `x`");
        assert_eq!(c.f64("a coordinate").unwrap(), 25.0);
        let e = c.u64("a count").unwrap_err();
        assert_eq!(e.to_string(), "<input>:3: expected a count, found `7z`");
        let e = c.f64("a coordinate").unwrap_err();
        assert_eq!(e.line, Some(3));
    }

    #[test]
    fn accepts_bom_and_every_line_ending() {
        let expected = vec![(1, vec![&b"a"[..], b"b"]), (3, vec![&b"c"[..]])];
        for text in [
            &b"a b\n\nc\n"[..],
            b"a b\r\n\r\nc\r\n",
            b"a b\r\rc\r",
            b"a b\r\n\rc",
            b"\xEF\xBB\xBFa b\n\nc",
            b"\xEF\xBB\xBFa b\r\rc",
        ] {
            assert_eq!(lines(text), expected, "{:?}", String::from_utf8_lossy(text));
        }
        // Only a leading mark is skipped.
        assert_eq!(
            lines(b"a\n\xEF\xBB\xBFb"),
            vec![(1, vec![&b"a"[..]]), (2, vec![&b"\xEF\xBB\xBFb"[..]])]
        );
        assert_eq!(
            lines(b"a#x\rb"),
            vec![(1, vec![&b"a"[..]]), (2, vec![&b"b"[..]])]
        );
    }

    #[test]
    fn after_line_takes_one_line_break() {
        let after = |text: &'static [u8]| {
            let mut c = Cursor::new(text, None);
            assert!(c.next_line() && c.next_line());
            c.after_line()
        };
        assert_eq!(after(b"h\nend\n\nX"), b"\nX");
        assert_eq!(after(b"h\r\nend\r\n\nX"), b"\nX");
        assert_eq!(after(b"h\rend\r\nX"), b"\nX");
        assert_eq!(after(b"h\rend\rX"), b"X");
        assert_eq!(after(b"\xEF\xBB\xBFh\nend"), b"");
    }

    #[test]
    fn line_slices() {
        let mut c = Cursor::new(b"head 1\nrest of it\nbody", None);
        assert!(c.next_line());
        assert_eq!(c.token(), Some(&b"head"[..]));
        assert_eq!(c.after_line(), b"rest of it\nbody");
    }

    #[test]
    fn rest_of_line_stops_at_the_break() {
        let mut c = Cursor::new(b"head 1\rrest of it\nbody", None);
        assert!(c.next_line());
        assert_eq!(c.token(), Some(&b"head"[..]));
        assert_eq!(c.rest_of_line(), b" 1");
        assert!(c.next_line());
        assert_eq!(c.rest_of_line(), b"rest of it");
        let mut c = Cursor::new(b"  a b # c\r\nd", Some(b'#'));
        assert!(c.next_line());
        assert_eq!(c.rest_of_line(), b"a b ");
        assert!(c.next_line());
        assert_eq!(c.rest_of_line(), b"d");
    }
}
