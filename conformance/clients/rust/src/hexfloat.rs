//! Numbers as the flat form writes them (spec/09, 'The flat form'): C99 hex
//! floats (`%a`, Python's `float.hex()`), `inf`, `-inf`, `nan`, and plain
//! decimals.  Rust's std parses decimals correctly rounded but has no hex
//! float parser, so this one rounds to nearest-even itself, exactly, for
//! any number of digits and into the subnormal range — in binary64 or
//! directly in binary32 (parsing to f64 and then casting would round twice).

/// An IEEE binary format: what rounding a hex float into it needs.
pub trait Binary: Copy + std::ops::Neg<Output = Self> + std::str::FromStr {
    /// Significand bits, the implicit one included.
    const PRECISION: i64;
    /// The exponent of the largest binade, and of the smallest normal one.
    const MAX_EXP: i64;
    const MIN_EXP: i64 = 1 - Self::MAX_EXP;
    const INFINITY: Self;
    const NAN: Self;
    fn from_bits64(bits: u64) -> Self;
}

impl Binary for f64 {
    const PRECISION: i64 = 53;
    const MAX_EXP: i64 = 1023;
    const INFINITY: f64 = f64::INFINITY;
    const NAN: f64 = f64::NAN;
    fn from_bits64(bits: u64) -> f64 {
        f64::from_bits(bits)
    }
}

impl Binary for f32 {
    const PRECISION: i64 = 24;
    const MAX_EXP: i64 = 127;
    const INFINITY: f32 = f32::INFINITY;
    const NAN: f32 = f32::NAN;
    fn from_bits64(bits: u64) -> f32 {
        f32::from_bits(bits as u32) // compose never sets bits above the format's
    }
}

/// The value of `text` in the format F, or None if it is not a number in full.
pub fn parse_number<F: Binary>(text: &str) -> Option<F> {
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let magnitude = if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        F::INFINITY
    } else if body.eq_ignore_ascii_case("nan") {
        F::NAN
    } else if let Some(hex) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        parse_hex::<F>(hex)?
    } else if body.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
        // A decimal (std rounds it correctly); the sign is taken already, and
        // std's own spellings of inf and nan are covered above.
        body.parse::<F>().ok()?
    } else {
        return None;
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// HEXDIGITS[.HEXDIGITS][p[+-]DIGITS] after the "0x", as a non-negative value.
fn parse_hex<F: Binary>(text: &str) -> Option<F> {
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
    let digits = whole
        .chars()
        .map(|c| (c, false))
        .chain(fraction.chars().map(|c| (c, true)));
    for (c, after_point) in digits {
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
    Some(F::from_bits64(compose::<F>(mantissa, sticky, shift)))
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

/// The bits of (mantissa + sticky) * 2^shift rounded to the nearest F, ties to even.
fn compose<F: Binary>(mantissa: u64, sticky: bool, shift: i64) -> u64 {
    let fraction_bits = F::PRECISION - 1;
    let infinity = ((2 * F::MAX_EXP + 1) as u64) << fraction_bits;
    if mantissa == 0 {
        return 0; // no digit was non-zero, so the dropped ones were zero too
    }
    // Normalize: m in [2^63, 2^64), value in [2^top, 2^(top+1)).
    let zeros = mantissa.leading_zeros();
    let m = mantissa << zeros;
    let top = shift + 63 - zeros as i64;
    if top > F::MAX_EXP {
        return infinity;
    }
    // Bits of the result's significand: PRECISION, fewer for a subnormal.
    let keep = F::PRECISION + (top - F::MIN_EXP).min(0);
    if keep <= 0 {
        // Below the smallest subnormal: only [half of it, all of it) can
        // round up, and its lower end is a tie that goes to even, to zero.
        let above_tie = keep == 0 && (m != 1 << 63 || sticky);
        return above_tie as u64;
    }
    let dropped = (64 - keep) as u32; // 64 - PRECISION ..= 63
    let mut kept = m >> dropped;
    let rest = m & ((1u64 << dropped) - 1);
    let half = 1u64 << (dropped - 1);
    if rest > half || (rest == half && (sticky || kept & 1 == 1)) {
        kept += 1;
    }
    if keep < F::PRECISION {
        // A subnormal's bits are its significand in units of the smallest
        // one (a carry into the exponent field makes it the smallest normal,
        // correctly).
        return kept;
    }
    let (kept, top) = if kept >> F::PRECISION == 1 {
        (kept >> 1, top + 1)
    } else {
        (kept, top)
    };
    if top > F::MAX_EXP {
        return infinity;
    }
    ((top + F::MAX_EXP) as u64) << fraction_bits | (kept & ((1u64 << fraction_bits) - 1))
}

#[cfg(test)]
mod tests {
    use super::parse_number as parse;

    fn parse_number(text: &str) -> Option<f64> {
        parse::<f64>(text)
    }

    fn parse32(text: &str) -> Option<f32> {
        parse::<f32>(text)
    }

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

    #[test]
    fn binary32_is_rounded_once_not_through_binary64() {
        assert_eq!(parse32("0x1.3333340000000p-1"), Some(0.6f32));
        assert_eq!(parse32("0x1.000001p0"), Some(1.0)); // tie, to even (down)
        assert_eq!(parse32("0x1.000003p0"), Some(1.0 + 2.0 * f32::EPSILON)); // tie, to even (up)
                                                                             // Just above the tie by 2^-60: binary64 would round it to the tie,
                                                                             // and a second rounding to binary32 would then go down.
        assert_eq!(parse32("0x1.000001000000001p0"), Some(1.0 + f32::EPSILON));
        assert_eq!(parse32("0x1.fffffep127"), Some(f32::MAX));
        assert_eq!(parse32("0x1.ffffffp127"), Some(f32::INFINITY));
        assert_eq!(parse32("0x1p-149").map(f32::to_bits), Some(1));
        assert_eq!(parse32("0x1p-150").map(f32::to_bits), Some(0)); // tie, to even: zero
        assert_eq!(parse32("0x1.8p-149").map(f32::to_bits), Some(2));
        assert_eq!(parse32("0x1.fffffep-127").map(f32::to_bits), Some(1 << 23)); // the smallest normal
        assert_eq!(parse32("-0x0.0p+0").map(f32::to_bits), Some(1 << 31));
        assert_eq!(parse32("1e-45").map(f32::to_bits), Some(1));
    }

    #[test]
    fn binary32_round_trips_as_float_hex_writes_it() {
        // Every binary32 number, subnormals included, is a normal binary64:
        // float.hex() writes it in binary64's form.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for i in 0..100_000u32 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let r = state as u32;
            let field = match i % 4 {
                0 => 0,
                1 => 1 + i % 3,
                _ => (r >> 23) % 0xff,
            };
            let x = f32::from_bits((r & (1 << 31)) | field << 23 | (r & ((1 << 23) - 1)));
            assert_eq!(
                parse32(&float_hex(x as f64)).map(f32::to_bits),
                Some(x.to_bits()),
                "{x:e}"
            );
        }
    }
}
