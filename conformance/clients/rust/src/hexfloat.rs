//! Numbers as the flat form writes them (spec/09, 'The flat form'): C99 hex
//! floats (`%a`, Python's `float.hex()`), `inf`, `-inf`, `nan`, and plain
//! decimals.  Rust's std parses decimals correctly rounded but has no hex
//! float parser, so this one rounds to nearest-even itself, exactly, for
//! any number of digits and into the subnormal range.

/// The binary64 value of `text`, or None if it is not a number in full.
pub fn parse_number(text: &str) -> Option<f64> {
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let magnitude = if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        f64::INFINITY
    } else if body.eq_ignore_ascii_case("nan") {
        f64::NAN
    } else if let Some(hex) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        parse_hex(hex)?
    } else if body.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
        // A decimal (std rounds it correctly); the sign is taken already, and
        // std's own spellings of inf and nan are covered above.
        body.parse::<f64>().ok()?
    } else {
        return None;
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// HEXDIGITS[.HEXDIGITS][p[+-]DIGITS] after the "0x", as a non-negative value.
fn parse_hex(text: &str) -> Option<f64> {
    let (digits, exponent) = match text.find(['p', 'P']) {
        Some(i) => (&text[..i], parse_exponent(&text[i + 1..])?),
        None => (text, 0),
    };
    let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
    if whole.is_empty() && fraction.is_empty() {
        return None;
    }
    // value = (mantissa + a fraction below it, if sticky) * 2^shift.  The
    // mantissa keeps the leading 60 bits' worth of digits; the rest only
    // matter through whether any is non-zero (the sticky bit).
    let (mut mantissa, mut sticky, mut shift) = (0u64, false, exponent);
    for (c, after_point) in whole
        .chars()
        .map(|c| (c, false))
        .chain(fraction.chars().map(|c| (c, true)))
    {
        let digit = c.to_digit(16)? as u64;
        if mantissa >> 56 == 0 {
            mantissa = mantissa << 4 | digit;
            if after_point {
                shift -= 4;
            }
        } else {
            sticky |= digit != 0;
            if !after_point {
                shift += 4;
            }
        }
    }
    Some(compose(mantissa, sticky, shift))
}

/// The decimal exponent of a 'p', saturated: beyond ±10^6 every value is 0 or inf anyway.
fn parse_exponent(text: &str) -> Option<i64> {
    let (negative, digits) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    if digits.is_empty() || !digits.bytes().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let value = digits
        .bytes()
        .fold(0i64, |v, c| (v * 10 + (c - b'0') as i64).min(1_000_000));
    Some(if negative { -value } else { value })
}

/// (mantissa + sticky) * 2^shift rounded to the nearest binary64, ties to even.
fn compose(mantissa: u64, sticky: bool, shift: i64) -> f64 {
    if mantissa == 0 {
        return 0.0; // no digit was non-zero, so the dropped ones were zero too
    }
    // Normalize: m in [2^63, 2^64), value in [2^top, 2^(top+1)).
    let zeros = mantissa.leading_zeros();
    let m = mantissa << zeros;
    let top = shift + 63 - zeros as i64;
    if top > 1023 {
        return f64::INFINITY;
    }
    // Bits of the result's significand: 53, fewer for a subnormal.
    let keep = if top >= -1022 { 53 } else { 53 + (top + 1022) };
    if keep <= 0 {
        // Below 2^-1074: only [2^-1075, 2^-1074) can round up, and its
        // lower end is a tie that goes to even, i.e. to zero.
        let above_tie = keep == 0 && (m != 1 << 63 || sticky);
        return if above_tie { f64::from_bits(1) } else { 0.0 };
    }
    let dropped = (64 - keep) as u32; // 11 ..= 63
    let mut kept = m >> dropped;
    let rest = m & ((1u64 << dropped) - 1);
    let half = 1u64 << (dropped - 1);
    if rest > half || (rest == half && (sticky || kept & 1 == 1)) {
        kept += 1;
    }
    if keep < 53 {
        // A subnormal is kept * 2^-1074, whose bits are kept itself (a carry
        // into bit 52 makes it the smallest normal, correctly).
        return f64::from_bits(kept);
    }
    let (kept, top) = if kept >> 53 == 1 {
        (kept >> 1, top + 1)
    } else {
        (kept, top)
    };
    if top > 1023 {
        return f64::INFINITY;
    }
    f64::from_bits(((top + 1023) as u64) << 52 | (kept & ((1u64 << 52) - 1)))
}

#[cfg(test)]
mod tests {
    use super::parse_number;

    fn bits(text: &str) -> u64 {
        parse_number(text)
            .unwrap_or_else(|| panic!("{text} did not parse"))
            .to_bits()
    }

    /// x as Python's float.hex() writes it: an independent path from bits to text.
    fn float_hex(x: f64) -> String {
        let b = x.to_bits();
        let sign = if b >> 63 == 1 { "-" } else { "" };
        let (field, fraction) = ((b >> 52) & 0x7ff, b & ((1 << 52) - 1));
        match (field, fraction) {
            (0, 0) => format!("{sign}0x0.0p+0"),
            (0, f) => format!("{sign}0x0.{f:013x}p-1022"),
            (e, f) => format!("{sign}0x1.{f:013x}p{:+}", e as i64 - 1023),
        }
    }

    #[test]
    fn exact_values() {
        assert_eq!(parse_number("0x1.0000000000000p+0"), Some(1.0));
        assert_eq!(parse_number("0x1.8p1"), Some(3.0));
        assert_eq!(parse_number("-0x1.4000000000000p+4"), Some(-20.0));
        assert_eq!(
            parse_number("0x1.3333340000000p-1"),
            Some(0.6000000238418579)
        );
        assert_eq!(parse_number("0x1.d1a94a2000000p+39"), Some(1e12));
        assert_eq!(parse_number("0x.8p1"), Some(1.0));
        assert_eq!(parse_number("0x10p-4"), Some(1.0));
        assert_eq!(parse_number("0X1P-1"), Some(0.5));
        assert_eq!(parse_number("0x1"), Some(1.0));
        assert_eq!(parse_number("0x1.fffffffffffffp+1023"), Some(f64::MAX));
        assert_eq!(
            parse_number("0x0.0000000000001p-1022"),
            Some(f64::from_bits(1))
        );
        assert_eq!(parse_number("0x1p-1022"), Some(f64::MIN_POSITIVE));
        assert_eq!(
            parse_number("0x0.fffffffffffffp-1022"),
            Some(f64::from_bits((1 << 52) - 1))
        );
    }

    #[test]
    fn signed_zeros_and_specials() {
        assert_eq!(bits("0x0.0p+0"), 0);
        assert_eq!(bits("-0x0.0p+0"), 1 << 63);
        assert_eq!(bits("0x0p-99999999999"), 0);
        assert_eq!(parse_number("inf"), Some(f64::INFINITY));
        assert_eq!(parse_number("-inf"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_number("Infinity"), Some(f64::INFINITY));
        assert!(parse_number("nan").unwrap().is_nan());
        assert!(parse_number("-nan").unwrap().is_nan());
    }

    #[test]
    fn decimals_as_strtod_reads_them() {
        assert_eq!(parse_number("0"), Some(0.0));
        assert_eq!(parse_number("-1"), Some(-1.0));
        assert_eq!(parse_number("2.857142857142857e0"), Some(2.857142857142857));
        assert_eq!(parse_number("1e-320"), Some(1e-320));
    }

    #[test]
    fn rounds_to_nearest_even() {
        let one_ulp = f64::EPSILON;
        assert_eq!(parse_number("0x1.00000000000008p0"), Some(1.0)); // tie, to even (down)
        assert_eq!(
            parse_number("0x1.00000000000018p0"),
            Some(1.0 + 2.0 * one_ulp)
        ); // tie, to even (up)
        assert_eq!(
            parse_number("0x1.000000000000080000000000000001p0"),
            Some(1.0 + one_ulp)
        ); // the sticky bit
        assert_eq!(parse_number("0x1.00000000000007ffffffffffffp0"), Some(1.0));
        assert_eq!(parse_number("0x1.fffffffffffff8p0"), Some(2.0)); // carry into the exponent
        assert_eq!(parse_number("0x1.fffffffffffff8p1023"), Some(f64::INFINITY));
        assert_eq!(parse_number("0x1.fffffffffffff7ffp1023"), Some(f64::MAX));
        assert_eq!(parse_number("0x1p1024"), Some(f64::INFINITY));
        assert_eq!(
            parse_number("0x123456789abcdef0123p-70"),
            Some(f64::from_bits(bits("0x1.23456789abcdfp+2")))
        ); // ...e|f0123 rounds up
    }

    #[test]
    fn rounds_into_the_subnormals_once() {
        assert_eq!(bits("0x1p-1074"), 1);
        assert_eq!(bits("0x1p-1075"), 0); // tie, to even: zero
        assert_eq!(bits("0x1.0000000000001p-1075"), 1);
        assert_eq!(bits("0x1.8p-1074"), 2); // tie between 1 and 2, to even
        assert_eq!(bits("0x1.4p-1074"), 1);
        assert_eq!(bits("0x1p-1076"), 0);
        assert_eq!(bits("0x0.00000000000018p-1022"), 2); // 1.5 ulp, to even
        assert_eq!(bits("0x1.fffffffffffffp-1023"), 1 << 52); // carries into the smallest normal
        assert_eq!(bits("0x1.ffffffffffffe8p-1023"), (1 << 52) - 1);
    }

    #[test]
    fn round_trips_every_kind_of_bit_pattern() {
        // xorshift64*: a fixed, dependency-free stream of patterns, with the
        // exponent field forced through its whole range and the edges.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for i in 0..200_000u64 {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let r = state.wrapping_mul(0x2545_f491_4f6c_dd1d);
            let field = match i % 4 {
                0 => 0,               // subnormal (or zero)
                1 => 1 + (i / 4) % 3, // the smallest normals
                _ => (r >> 40) % 0x7ff,
            };
            let x = f64::from_bits((r & (1 << 63)) | field << 52 | (r & ((1 << 52) - 1)));
            assert_eq!(bits(&float_hex(x)), x.to_bits(), "{}", float_hex(x));
        }
    }

    #[test]
    fn refuses_what_strtod_would_not_read_in_full() {
        for text in [
            "",
            "-",
            "0x",
            "0x.",
            "0xp1",
            "0x1p",
            "0x1p+",
            "0x1g",
            "0x1.0p1.5",
            "1x",
            "zero",
            "0x1 ",
            "infx",
            "--1",
        ] {
            assert_eq!(parse_number(text), None, "{text:?}");
        }
    }
}
