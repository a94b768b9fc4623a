"""Exact arithmetic on binary inputs: integers, square roots, and one rounding.

Every binary64 number is an integer times a power of two, so a case's inputs,
brought to their smallest common exponent, are plain Python integers.  The
expected results are then values of the form

    v = (c_1 sqrt(R_1) + c_2 sqrt(R_2) + ...) / delta  *  2**shift

with integers c_j, R_j >= 0 and delta > 0 (a rational part is a term with
R = 1).  `round_value` rounds such a v once, to the nearest binary64, ties
to even.  Nothing here uses floating-point arithmetic on the way: floats
appear only as the final, correctly rounded result of an integer division.

Other exact computations of the same values are kept apart from this one on
purpose (spec/13, "The independent exact computations"): do not merge them.
"""
from math import isqrt, nextafter
from struct import pack, unpack

# Python's int / int is correctly rounded to nearest-even binary64, subnormals
# included, and raises OverflowError exactly when the rounded result is
# infinite (CPython's long_true_divide); every rounding below goes through it.


def split(x):
    """(m, e) with x = m * 2**e exactly, m an integer (x a finite float)."""
    n, d = x.as_integer_ratio()
    return n, 1 - d.bit_length()


def common_scale(values):
    """(ints, E): the floats `values` as integers times 2**E, E <= 0 the smallest exponent."""
    ratios = [x.as_integer_ratio() for x in values]
    # Every denominator is a power of two; the largest gives the common scale.
    den = max(d for n, d in ratios)
    return [n * (den // d) for n, d in ratios], 1 - den.bit_length()


def sign(x):
    return (x > 0) - (x < 0)


def sign1(x, y, R):
    """The sign of x + y sqrt(R), exactly (integers, R >= 0)."""
    sx, sy = sign(x), sign(y) if R else 0
    if sy == 0 or sx == sy:
        return sx or sy
    if sx == 0:
        return sy
    # Opposite signs: the larger magnitude wins; compare the squares.
    return sx * sign(x * x - y * y * R)


def sign2(x, y, R1, z, R2):
    """The sign of x + y sqrt(R1) + z sqrt(R2), exactly."""
    sL, sz = sign1(x, y, R1), sign(z) if R2 else 0
    if sz == 0 or sL == sz:
        return sL or sz
    if sL == 0:
        return sz
    # L = x + y sqrt(R1) and z sqrt(R2) have opposite signs:
    # L**2 - z**2 R2 = (x**2 + y**2 R1 - z**2 R2) + 2xy sqrt(R1).
    return sL * sign1(x * x + y * y * R1 - z * z * R2, 2 * x * y, R1)


class Value:
    """(sum of c_j sqrt(R_j)) / delta * 2**shift, kept exact.

    Perfect squares are taken out of the roots at construction, so a value
    that is rational has only the term R = 1 and rounds by one division.
    """
    __slots__ = ("terms", "delta", "shift")

    def __init__(self, terms, delta=1, shift=0):
        if delta < 0:
            terms, delta = [(-c, R) for c, R in terms], -delta
        rational, surds = 0, {}
        for c, R in terms:
            if c == 0 or R == 0:
                continue
            s = isqrt(R)
            if s * s == R:
                rational += c * s
            else:
                surds[R] = surds.get(R, 0) + c
        self.terms = [(rational, 1)] + [(c, R) for R, c in surds.items() if c]
        self.delta = delta
        self.shift = shift

    def sign(self):
        """The exact sign of the value."""
        return self._sign_of(0, 0)

    def _sign_of(self, M, q):
        """The sign of v - M * 2**q."""
        # v - M 2**q = (sum c_j sqrt(R_j) - M delta 2**(q - shift)) 2**shift / delta
        s = q - self.shift
        scale = 1 << -s if s < 0 else 1
        x = self.terms[0][0] * scale - (M * self.delta << s if s >= 0 else M * self.delta)
        rest = [(c * scale, R) for c, R in self.terms[1:]]
        if not rest:
            return sign(x)
        if len(rest) == 1:
            return sign1(x, rest[0][0], rest[0][1])
        if len(rest) == 2:
            return sign2(x, rest[0][0], rest[0][1], rest[1][0], rest[1][1])
        raise ValueError("at most two square roots")

    def compare(self, x):
        """The sign of v - x for a float x, exactly."""
        m, e = split(x)
        return self._sign_of(m, e)

    def to_float(self):
        """v rounded once to the nearest binary64, ties to even (inf past the range)."""
        rational = self.terms[0][0]
        if len(self.terms) == 1:
            return divide(rational, self.delta, self.shift)
        # Bracket v: isqrt(R 4**k) <= sqrt(R) 2**k < isqrt(R 4**k) + 1, so the
        # numerator scaled by 2**k lies within sum |c_j| of the integer sum.
        size = max(max(abs(c).bit_length() + R.bit_length() // 2 for c, R in self.terms),
                   1)
        slack = max(abs(c).bit_length() for c, R in self.terms[1:])
        k = max(0, 64 + slack - size + 2)
        while True:
            num, err = rational << k, 0
            for c, R in self.terms[1:]:
                num += c * isqrt(R << 2 * k)
                err += abs(c)
            # Each isqrt is a floor, so the truth lies in [num - err, num + err].
            lo = divide(num - err, self.delta << k, self.shift)
            hi = divide(num + err, self.delta << k, self.shift)
            if lo == hi:
                return lo          # rounding is monotone: v rounds there too
            if nextafter(lo, hi) == hi:
                return _round_between(self, lo, hi)
            k = 2 * k + 64


def divide(n, d, shift):
    """n / d * 2**shift rounded once to binary64 (d > 0)."""
    if n == 0:
        return 0.0
    if shift >= 0:
        n <<= shift
    else:
        d <<= -shift
    try:
        return n / d + 0.0
    except OverflowError:
        return float("inf") if n > 0 else float("-inf")


INF = float("inf")


def _round_between(v, lo, hi):
    """v lies between adjacent floats lo < hi: the exact midpoint decides."""
    if hi == INF or lo == -INF:
        # Past the largest float F the boundary is F + ulp(F)/2 = (2**54 - 1) 2**970;
        # a tie there goes to the even neighbour, "2**1024", that is, to inf.
        big, M = (lo, (1 << 54) - 1) if hi == INF else (hi, 1 - (1 << 54))
        s = v._sign_of(M, 970)
        if hi == INF:
            return INF if s >= 0 else big
        return -INF if s <= 0 else big
    m1, e1 = split(lo)
    m2, e2 = split(hi)
    e = min(e1, e2)
    s = v._sign_of((m1 << (e1 - e)) + (m2 << (e2 - e)), e - 1)   # (lo + hi) / 2
    if s:
        return lo if s < 0 else hi
    return lo if _even(lo) else hi


def _even(x):
    """True if the last bit of x's significand is 0 (the ties-to-even winner)."""
    return unpack("<q", pack("<d", x))[0] & 1 == 0


def compare(v, w):
    """The sign of v - w for two Values, exactly (at most two square roots in all)."""
    shift = min(v.shift, w.shift)
    terms = ([(c * w.delta << (v.shift - shift), R) for c, R in v.terms]
             + [(-c * v.delta << (w.shift - shift), R) for c, R in w.terms])
    return Value(terms, v.delta * w.delta, shift).sign()
