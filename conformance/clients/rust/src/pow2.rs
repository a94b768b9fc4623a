//! Exact scaling by powers of two: C's frexp exponent and ldexp, which Rust's
//! std does not have (spec/01-conventions.md, 'Scaling by a power of two').
use crate::real::Real;

const BIAS: i32 = 1023;

/// The e with |x| in [2^(e-1), 2^e), as frexp gives it; 0 for x = 0.
/// x must be finite.
pub fn exponent64(x: f64) -> i32 {
    let bits = x.to_bits() & !(1u64 << 63);
    if bits == 0 {
        return 0;
    }
    let biased = (bits >> 52) as i32;
    if biased != 0 {
        biased - (BIAS - 1)
    } else {
        // A subnormal m * 2^-1074 with m < 2^52: its top bit sets the binade.
        -1010 - bits.leading_zeros() as i32
    }
}

/// x * 2^n, rounded once (exact unless the result leaves the normal range;
/// inf on overflow, as IEEE multiplication gives it).  musl's scalbn: at most
/// three multiplications, all exact but the last, so a subnormal result is
/// rounded only once.
pub fn ldexp64(x: f64, mut n: i32) -> f64 {
    let mut y = x;
    if n > BIAS {
        y *= f64::from_bits(((2 * BIAS) as u64) << 52); // 2^1023
        n -= BIAS;
        if n > BIAS {
            y *= f64::from_bits(((2 * BIAS) as u64) << 52);
            n -= BIAS;
            n = n.min(BIAS);
        }
    } else if n < 1 - BIAS {
        // 2^-969 = 2^-1022 * 2^53 keeps the last factor's exponent below -53:
        // the intermediate stays normal, and only the last product rounds.
        let down = f64::from_bits(((BIAS - 969) as u64) << 52);
        y *= down;
        n += 969;
        if n < 1 - BIAS {
            y *= down;
            n += 969;
            n = n.max(1 - BIAS);
        }
    }
    y * f64::from_bits(((BIAS + n) as u64) << 52)
}

/// frexp's exponent of a Real (binary32 widens to binary64 exactly).
#[allow(clippy::useless_conversion)] // a no-op in the binary64 build
pub fn exponent(x: Real) -> i32 {
    exponent64(f64::from(x))
}

/// x * 2^n in Real, rounded once: a binary32 x * 2^n is exact in binary64
/// wherever binary32 can hold it or its subnormal rounding, so the cast
/// below is the only rounding (beyond binary64's range the answer is 0 or
/// inf in both).
#[allow(clippy::unnecessary_cast, clippy::useless_conversion)] // no-ops in the binary64 build
pub fn ldexp(x: Real, n: i32) -> Real {
    ldexp64(f64::from(x), n) as Real
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_is_frexps() {
        assert_eq!(exponent64(1.0), 1);
        assert_eq!(exponent64(0.5), 0);
        assert_eq!(exponent64(-0.75), 0);
        assert_eq!(exponent64(f64::MAX), 1024);
        assert_eq!(exponent64(f64::MIN_POSITIVE), -1021);
        assert_eq!(exponent64(f64::from_bits(1)), -1073);
        assert_eq!(exponent64(f64::from_bits(1 << 51)), -1022);
        assert_eq!(exponent64(0.0), 0);
    }

    #[test]
    fn ldexp_is_exact_in_range_and_rounds_once_below_it() {
        assert_eq!(ldexp64(1.0, 1023), 2f64.powi(1023));
        assert_eq!(ldexp64(1.0, 1024), f64::INFINITY);
        assert_eq!(ldexp64(-3.0, 2000), f64::NEG_INFINITY);
        assert_eq!(ldexp64(f64::MAX, -2098), f64::from_bits(1)); // (2 - 2^-52) 2^-1075: above the tie
        assert_eq!(ldexp64(1.0, -1074), f64::from_bits(1));
        assert_eq!(ldexp64(1.0, -1075), 0.0); // a tie, to even: zero
        assert_eq!(ldexp64(1.5, -1074), f64::from_bits(2)); // a tie, to even: 2
        assert_eq!(ldexp64(1.25, -1074), f64::from_bits(1));
        assert_eq!(ldexp64(f64::from_bits(1), 1074), 1.0);
        assert_eq!(ldexp64(f64::from_bits(3), -1), f64::from_bits(2)); // 1.5 ulp, to even
        assert!(ldexp64(-1.0, -1080).is_sign_negative());
        let x = 1.2345678901234567e-300;
        for k in [-22, 0, 300, 1500, 1800] {
            assert_eq!(ldexp64(ldexp64(x, k), -k), x, "k = {k}");
        }
    }
}
