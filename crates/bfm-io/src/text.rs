//! A single-pass cursor over a line-oriented text file in memory.
//!
//! The cursor stands on one line at a time ([`Cursor::next_line`] skips blank and
//! comment-only lines) and hands out the line's whitespace-separated tokens; numbers
//! are parsed in place, so typical files are scanned once, byte by byte, without UTF-8
//! validation or allocation.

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

/// Space, tab, carriage return, vertical tab, form feed: whitespace within a line.
fn is_inline_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c')
}

impl<'a> Cursor<'a> {
    /// A cursor before the first line of `text`.
    pub(crate) fn new(text: &'a [u8], comment: Option<u8>) -> Self {
        Self {
            bytes: text,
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
                Some(b'\n') => self.pos += 1,
                Some(&b) if Some(b) == self.comment => self.skip_past_newline(),
                Some(_) => return true,
            }
        }
        false
    }

    fn skip_past_newline(&mut self) {
        let rest = &self.bytes[self.pos..];
        self.pos += rest
            .iter()
            .position(|&b| b == b'\n')
            .map_or(rest.len(), |i| i + 1);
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
            Some(&b) => b == b'\n' || is_inline_space(b) || Some(b) == self.comment,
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

    /// The rest of the current line (up to the line break or comment), consumed.
    pub(crate) fn rest_of_line(&mut self) -> &'a [u8] {
        let start = self.pos;
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|&b| b != b'\n' && Some(b) != self.comment)
        {
            self.pos += 1;
        }
        &self.bytes[start..self.pos]
    }

    /// The bytes after the current line's line break.
    pub(crate) fn after_line(&self) -> &'a [u8] {
        let rest = &self.bytes[self.pos..];
        rest.iter()
            .position(|&b| b == b'\n')
            .map_or(&[][..], |i| &rest[i + 1..])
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
    fn line_slices() {
        let mut c = Cursor::new(b"head 1\nrest of it\nbody", None);
        assert!(c.next_line());
        assert_eq!(c.token(), Some(&b"head"[..]));
        assert_eq!(c.after_line(), b"rest of it\nbody");
        assert!(c.next_line());
        assert_eq!(c.rest_of_line(), b"rest of it");
    }
}
