//! Byte-level number parsing for the text formats.
//!
//! Integers are parsed directly, in place. Decimal floats take the exact fast path
//! (Clinger): a mantissa of at most 2^53 scaled by a power of ten of at most 10^22 is
//! exactly representable on both sides, so one IEEE multiplication or division rounds
//! correctly. Long fractions are read eight digits at a time (SWAR). Everything else
//! (more than 19 digits, a mantissa above 2^53, large exponents, `nan`, `inf`) falls
//! back to the standard library's correctly rounded parser, so the result always
//! equals `str::parse::<f64>` bit for bit.

/// Exact powers of ten representable as `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Largest integer up to which every integer is an exact `f64`.
const MAX_EXACT: u64 = 1 << 53;

/// Parses a decimal floating-point token; `None` if it is not a number.
pub(crate) fn parse_f64(token: &[u8]) -> Option<f64> {
    match fast_f64_prefix(token) {
        Some((value, len)) if len == token.len() => Some(value),
        _ => std::str::from_utf8(token).ok()?.parse().ok(),
    }
}

/// The exact fast path on the longest number-like prefix of `bytes`: the value and
/// the bytes used. `None` means "not handled here" (not a number, or too many digits,
/// or an exponent beyond the exact range), not necessarily "invalid".
pub(crate) fn fast_f64_prefix(bytes: &[u8]) -> Option<(f64, usize)> {
    let (negative, mut i) = match bytes.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let (mut mantissa, int_digits) = digits(bytes, &mut i, 0, false);
    let mut frac_digits = 0;
    if bytes.get(i) == Some(&b'.') {
        i += 1;
        (mantissa, frac_digits) = digits(bytes, &mut i, mantissa, true);
    }
    let n_digits = int_digits + frac_digits;
    // Up to 19 digits cannot overflow a u64.
    if n_digits == 0 || n_digits > 19 {
        return None;
    }
    let mut exponent = -(frac_digits as i64);
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        let (explicit, len) = i64_prefix(&bytes[i + 1..])?;
        exponent = exponent.checked_add(explicit)?;
        i += 1 + len;
    }
    if mantissa > MAX_EXACT || exponent.unsigned_abs() > 22 {
        return None;
    }
    let m = mantissa as f64;
    let value = if exponent >= 0 {
        m * POW10[exponent as usize]
    } else {
        m / POW10[(-exponent) as usize]
    };
    Some((if negative { -value } else { value }, i))
}

/// Accumulates the decimal digits at `bytes[*i..]` into `value` (wrapping: callers
/// bound the digit count) and returns it with the number of digits read. With `swar`,
/// runs of eight digits are converted at once (worth it for long fractions only).
#[inline]
fn digits(bytes: &[u8], i: &mut usize, mut value: u64, swar: bool) -> (u64, usize) {
    let start = *i;
    if swar {
        while let Some(eight) = bytes.get(*i..*i + 8).and_then(eight_digits) {
            value = value.wrapping_mul(100_000_000).wrapping_add(eight);
            *i += 8;
        }
    }
    while let Some(&b) = bytes.get(*i) {
        let d = b.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        value = value.wrapping_mul(10).wrapping_add(u64::from(d));
        *i += 1;
    }
    (value, *i - start)
}

/// The value of eight ASCII digits, computed in one register (SWAR); `None` if any
/// byte is not a digit.
#[inline]
fn eight_digits(chunk: &[u8]) -> Option<u64> {
    let v = u64::from_le_bytes(chunk.try_into().ok()?);
    let all_digits = ((v & 0xF0F0_F0F0_F0F0_F0F0)
        | (((v.wrapping_add(0x0606_0606_0606_0606)) & 0xF0F0_F0F0_F0F0_F0F0) >> 4))
        == 0x3333_3333_3333_3333;
    if !all_digits {
        return None;
    }
    let v = ((v & 0x0F0F_0F0F_0F0F_0F0F).wrapping_mul(2561)) >> 8;
    let v = ((v & 0x00FF_00FF_00FF_00FF).wrapping_mul(6_553_601)) >> 16;
    Some(((v & 0x0000_FFFF_0000_FFFF).wrapping_mul(42_949_672_960_001)) >> 32)
}

/// An unsigned decimal integer (optional leading `+`) at the start of `bytes`, and the
/// bytes used; `None` without digits or on overflow.
pub(crate) fn u64_prefix(bytes: &[u8]) -> Option<(u64, usize)> {
    let start = usize::from(bytes.first() == Some(&b'+'));
    let mut i = start;
    let (value, n) = digits(bytes, &mut i, 0, false);
    match n {
        0 => None,
        1..=19 => Some((value, i)),
        // Long numbers: redo with overflow checks.
        _ => bytes[start..i]
            .iter()
            .try_fold(0u64, |acc, &b| {
                acc.checked_mul(10)?.checked_add(u64::from(b - b'0'))
            })
            .map(|v| (v, i)),
    }
}

/// A signed decimal integer at the start of `bytes`, and the bytes used.
fn i64_prefix(bytes: &[u8]) -> Option<(i64, usize)> {
    match bytes.first() {
        Some(b'-') if bytes.get(1) != Some(&b'+') => {
            let (magnitude, len) = u64_prefix(&bytes[1..])?;
            Some((0i64.checked_sub_unsigned(magnitude)?, len + 1))
        }
        _ => {
            let (value, len) = u64_prefix(bytes)?;
            Some((i64::try_from(value).ok()?, len))
        }
    }
}

/// Parses an unsigned decimal integer token (optional leading `+`).
pub(crate) fn parse_u64(token: &[u8]) -> Option<u64> {
    whole(u64_prefix(token), token)
}

/// Parses a signed decimal integer token.
pub(crate) fn parse_i64(token: &[u8]) -> Option<i64> {
    whole(i64_prefix(token), token)
}

/// The value of a prefix parse that used the whole token.
fn whole<T>(prefix: Option<(T, usize)>, token: &[u8]) -> Option<T> {
    prefix
        .filter(|&(_, len)| len == token.len())
        .map(|(v, _)| v)
}

/// Writes `x` so that parsing the text gives back exactly `x` (shortest round-trip
/// digits; scientific notation for very small or large magnitudes).
pub(crate) fn write_f64<W: std::io::Write>(out: &mut W, x: f64) -> std::io::Result<()> {
    if x == 0.0 || (1e-5..1e16).contains(&x.abs()) {
        write!(out, "{x}")
    } else {
        write!(out, "{x:e}")
    }
}

/// Writes space-separated round-trip values (no line break).
pub(crate) fn write_values<W: std::io::Write>(out: &mut W, values: &[f64]) -> std::io::Result<()> {
    for (i, &x) in values.iter().enumerate() {
        if i > 0 {
            out.write_all(b" ")?;
        }
        write_f64(out, x)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn parses_common_forms() {
        let cases = [
            ("0", 0.0),
            ("-0.5", -0.5),
            ("+3.25", 3.25),
            (".5", 0.5),
            ("5.", 5.0),
            ("1e3", 1000.0),
            ("1.5E-2", 0.015),
            ("42.39490509033203", 42.39490509033203),
            ("0.12345678901234567890123", 0.123_456_789_012_345_68),
            ("1e300", 1e300),
        ];
        for (text, value) in cases {
            assert_eq!(parse_f64(text.as_bytes()), Some(value), "{text}");
        }
        assert!(parse_f64(b"nan").unwrap().is_nan());
        assert_eq!(parse_f64(b"-inf"), Some(f64::NEG_INFINITY));
        for bad in ["", "-", ".", "e5", "1e", "1.2.3", "abc", "1,5", "--1"] {
            assert_eq!(parse_f64(bad.as_bytes()), None, "{bad}");
        }
    }

    #[test]
    fn eight_digits_at_once() {
        assert_eq!(eight_digits(b"12345678"), Some(12_345_678));
        assert_eq!(eight_digits(b"00000009"), Some(9));
        assert_eq!(eight_digits(b"99999999"), Some(99_999_999));
        for bad in [
            &b"1234567/"[..],
            b"1234567:",
            b"1234 678",
            b"123.5678",
            b"\xb0\x30000000",
        ] {
            assert_eq!(eight_digits(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn parses_integers() {
        assert_eq!(parse_u64(b"18446744073709551615"), Some(u64::MAX));
        assert_eq!(parse_u64(b"18446744073709551616"), None);
        assert_eq!(parse_u64(b"-1"), None);
        assert_eq!(parse_u64(b""), None);
        assert_eq!(parse_i64(b"-9223372036854775808"), Some(i64::MIN));
        assert_eq!(parse_i64(b"9223372036854775808"), None);
        assert_eq!(parse_i64(b"-+1"), None);
        assert_eq!(parse_i64(b"+7"), Some(7));
    }

    proptest! {
        #[test]
        fn matches_std_on_formatted_floats(x in any::<f64>().prop_filter("finite", |x| x.is_finite())) {
            for text in [format!("{x}"), format!("{x:e}"), format!("{x:.6}"), format!("{x:.17e}")] {
                prop_assert_eq!(parse_f64(text.as_bytes()), Some(text.parse::<f64>().unwrap()));
            }
        }

        #[test]
        fn matches_std_on_digit_strings(s in "[+-]?[0-9]{0,20}(\\.[0-9]{0,20})?([eE][+-]?[0-9]{1,3})?") {
            let ours = parse_f64(s.as_bytes());
            let theirs = s.parse::<f64>().ok();
            prop_assert_eq!(ours.map(f64::to_bits), theirs.map(f64::to_bits));
        }

        #[test]
        fn written_floats_round_trip(x in any::<f64>().prop_filter("finite", |x| x.is_finite())) {
            let mut text = Vec::new();
            write_f64(&mut text, x).unwrap();
            prop_assert_eq!(parse_f64(&text).map(f64::to_bits), Some(x.to_bits()));
        }

        #[test]
        fn integers_match_std(s in "[+-]?[0-9]{1,21}") {
            prop_assert_eq!(parse_u64(s.as_bytes()), s.parse::<u64>().ok());
            prop_assert_eq!(parse_i64(s.as_bytes()), s.parse::<i64>().ok());
        }
    }
}
