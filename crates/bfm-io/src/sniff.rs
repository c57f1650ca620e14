//! Recognising what a file holds from its first bytes, so that a file with the wrong
//! extension (an OFF mesh named `.obj`, a `.npz` archive named `.npy`) gets a message
//! saying what it looks like instead of a puzzling parse error.

use crate::text::{strip_bom, Cursor};

/// What a file looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Off,
    Ply,
    Obj,
    Npy,
    Zip,
    Stl,
    Binary,
}

impl Kind {
    /// The kind as the object of "it looks like ...".
    fn phrase(self) -> &'static str {
        match self {
            Kind::Off => "an OFF mesh",
            Kind::Ply => "a PLY mesh",
            Kind::Obj => "an OBJ mesh",
            Kind::Npy => "a NumPy .npy file",
            Kind::Zip => "a ZIP archive (such as a NumPy .npz file)",
            Kind::Stl => "an STL mesh (not supported)",
            Kind::Binary => "binary data, not text",
        }
    }
}

/// How many leading lines are looked at for OBJ statements.
const OBJ_LINES: usize = 50;

/// What `bytes` look like, if recognisable.
pub(crate) fn kind(bytes: &[u8]) -> Option<Kind> {
    if bytes.starts_with(b"\x93NUMPY") {
        return Some(Kind::Npy);
    }
    if bytes.starts_with(b"PK\x03\x04") {
        return Some(Kind::Zip);
    }
    let mut cursor = Cursor::new(bytes, Some(b'#'));
    if cursor.next_line() {
        match cursor.token().unwrap_or_default() {
            b"ply" => return Some(Kind::Ply),
            b"solid" => return Some(Kind::Stl),
            t if is_off_keyword(t) => return Some(Kind::Off),
            _ => {}
        }
    }
    let text = strip_bom(bytes);
    let head = &text[..text.len().min(1024)];
    let binary = head
        .iter()
        .filter(|&&b| b == 0 || (b < 0x20 && !b"\t\n\r\x0b\x0c".contains(&b)))
        .count();
    if binary > 0 && binary * 20 >= head.len() {
        return Some(Kind::Binary);
    }
    let mut cursor = Cursor::new(bytes, Some(b'#'));
    for _ in 0..OBJ_LINES {
        if !cursor.next_line() {
            break;
        }
        if matches!(cursor.token(), Some(b"v" | b"f" | b"vn" | b"vt")) {
            return Some(Kind::Obj);
        }
    }
    None
}

/// Whether `token` is an OFF keyword such as `OFF`, `COFF`, `NOFF` or `4OFF`.
pub(crate) fn is_off_keyword(token: &[u8]) -> bool {
    token
        .strip_suffix(b"OFF")
        .is_some_and(|prefix| prefix.iter().all(|b| b"STCN4n".contains(b)))
}

/// `"; it looks like an OFF mesh"` if `bytes` look like something other than `own`
/// (the format being read, if it is one of [`Kind`]), else `""`: to append to an error
/// message.
pub(crate) fn hint(bytes: &[u8], own: Option<Kind>) -> String {
    match kind(bytes) {
        Some(k) if Some(k) != own => format!("; it looks like {}", k.phrase()),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recognises_formats() {
        let cases: [(&[u8], Option<Kind>); 10] = [
            (b"OFF\n3 1 0\n", Some(Kind::Off)),
            (b"\xEF\xBB\xBF# c\r\nCOFF\r\n", Some(Kind::Off)),
            (b"ply\r\nformat ascii 1.0\r\n", Some(Kind::Ply)),
            (b"# made by hand\no x\nv 0 0 0\n", Some(Kind::Obj)),
            (b"\x93NUMPY\x01\x00", Some(Kind::Npy)),
            (b"PK\x03\x04rest", Some(Kind::Zip)),
            (b"solid cube\n facet normal", Some(Kind::Stl)),
            (b"\x00\x01\x02\x03\x04abc", Some(Kind::Binary)),
            (b"1\n2\n3\n", None),
            (b"", None),
        ];
        for (bytes, expected) in cases {
            assert_eq!(kind(bytes), expected, "{}", String::from_utf8_lossy(bytes));
        }
        assert_eq!(
            hint(b"OFF\n", Some(Kind::Obj)),
            "; it looks like an OFF mesh"
        );
        assert_eq!(hint(b"OFF\n", None), "; it looks like an OFF mesh");
        assert_eq!(hint(b"OFF\n", Some(Kind::Off)), "");
    }
}
