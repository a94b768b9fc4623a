// What JavaScript lacks for the flat form and the stable formulas (spec/11,
// 'Notes for other languages'): an exact hex-float parser, C's frexp exponent
// and ldexp, copysign, and the rounding error of a product without a fused
// multiply-add.  Every Number is binary64, and every + - * / and Math.sqrt is
// rounded once to nearest-even, as IEEE 754 and ECMAScript require.
"use strict";

const view = new DataView(new ArrayBuffer(8));
const TWO_TO_64 = 18446744073709551616; // 2^64, exact

/** 2^n for an integer n in [-1022, 1023], built from its bits (exact). */
function powerOfTwo(n) {
  view.setUint32(0, (n + 1023) << 20);
  view.setUint32(4, 0);
  return view.getFloat64(0);
}

/** The e with |x| in [2^(e-1), 2^e), as frexp gives it; 0 for x = 0. x must be finite. */
function exponent(x) {
  if (x === 0) return 0;
  view.setFloat64(0, x);
  const biased = (view.getUint32(0) >>> 20) & 0x7ff;
  if (biased !== 0) return biased - 1022;
  return exponent(x * TWO_TO_64) - 64; // a subnormal: 2^64 x is normal, and exact
}

/**
 * x * 2^n, rounded once: exact unless the result leaves the normal range, and
 * then one rounding (or +-Infinity), as musl's scalbn: every product exact
 * but the last.
 */
function ldexp(x, n) {
  let y = x;
  if (n > 1023) {
    y *= powerOfTwo(1023);
    n -= 1023;
    if (n > 1023) {
      y *= powerOfTwo(1023);
      n = Math.min(n - 1023, 1023);
    }
  } else if (n < -1022) {
    // 2^-969 = 2^-1022 2^53: the intermediate stays normal, only the last product rounds
    y *= powerOfTwo(-969);
    n += 969;
    if (n < -1022) {
      y *= powerOfTwo(-969);
      n = Math.max(n + 969, -1022);
    }
  }
  return y * powerOfTwo(n);
}

/** Whether x's sign bit is set (-0 included, which x < 0 misses). */
function signBit(x) {
  return x < 0 || Object.is(x, -0);
}

/** |x| with the sign of s, as C's copysign (Math.sign(-0) is -0, but * would lose a NaN's sign). */
function copysign(x, s) {
  return signBit(s) ? -Math.abs(x) : Math.abs(x);
}

/**
 * a * b - fl(a * b), exactly, by Dekker's product of Veltkamp halves: what
 * Math.fma would give, had JavaScript one.  Exact while a * b neither
 * overflows nor underflows (the callers scale first).
 */
function productError(a, b, product) {
  const split = (x) => {
    const c = 134217729 * x; // 2^27 + 1
    const high = c - (c - x);
    return [high, x - high];
  };
  const [ah, al] = split(a);
  const [bh, bl] = split(b);
  return ((ah * bh - product) + ah * bl + al * bh) + al * bl;
}

const HEX = /^([+-]?)0[xX]([0-9a-fA-F]*)(?:\.([0-9a-fA-F]*))?(?:[pP]([+-]?[0-9]+))?$/;
const DECIMAL = /^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$/;

/**
 * The binary64 number a word of the flat form names, as strtod reads it, or
 * null: hex floats (float.hex, %a) rounded once to nearest-even, subnormals
 * included; decimals (Number() rounds them correctly); inf, -inf, nan.
 */
function parseNumber(word) {
  const lower = word.toLowerCase();
  if (/^[+-]?inf(inity)?$/.test(lower)) return lower.startsWith("-") ? -Infinity : Infinity;
  if (/^[+-]?nan$/.test(lower)) return NaN;
  if (DECIMAL.test(word)) return Number(word);
  const parts = HEX.exec(word);
  if (parts === null) return null;
  const [, sign, whole, fraction = ""] = parts;
  if (whole === "" && fraction === "") return null;
  const value = hexValue(BigInt("0x0" + whole + fraction), Number(parts[4] || 0) - 4 * fraction.length);
  return sign === "-" ? -value : value;
}

/** digits * 2^power (digits >= 0, a BigInt) rounded once to binary64. */
function hexValue(digits, power) {
  if (digits === 0n) return 0;
  const width = digits.toString(2).length;
  // the place of the last bit binary64 keeps: 53 bits, or fewer among the subnormals
  const last = Math.max(width + power - 53, -1074);
  if (last <= power) return ldexp(Number(digits), power); // every bit fits: exact
  const shift = BigInt(last - power);
  let kept = digits >> shift;
  const rest = digits - (kept << shift);
  const half = 1n << (shift - 1n);
  if (rest > half || (rest === half && (kept & 1n) === 1n)) kept += 1n;
  return ldexp(Number(kept), last); // kept <= 2^53: exact as a Number; one rounding in all
}

module.exports = { exponent, ldexp, signBit, copysign, productError, parseNumber };
