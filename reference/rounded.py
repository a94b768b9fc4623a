# Tangled from spec/15-rounding-once.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Sphere roots that round once: correctly rounded binary32 and binary64 answers."""
import math
import struct
from fractions import Fraction

from .sphere import lab_convention
from .vector import exponent, normalized, real, scaled, split_exponent, unscale, vector

FORMATS = {"binary32": (24, -126, 128), "binary64": (53, -1022, 1024)}
"""precision -> (p, emin, emax + 1): significand bits, least normal exponent,
and the exponent of the first power of two past the largest finite number."""


def round_rational(x, precision):
    """The Fraction x rounded once to `precision`, ties to even; +-inf past the range."""
    p, emin, top = FORMATS[precision]
    if x == 0:
        return 0.0
    n, d = abs(x.numerator), x.denominator
    e = n.bit_length() - d.bit_length()          # 2**e <= n/d < 2**(e+1), once corrected
    if (n << max(-e, 0)) < (d << max(e, 0)):
        e -= 1
    q = max(e, emin) - (p - 1)                   # the result's quantum (subnormals: emin's)
    num, den = (n, d << q) if q >= 0 else (n << -q, d)
    m, rest = divmod(num, den)
    if 2 * rest > den or (2 * rest == den and m & 1):
        m += 1
    value = math.inf if m.bit_length() + q > top else math.ldexp(m, q)
    return -value if x < 0 else value


def round32(x):
    """The binary64 x rounded once to binary32 (C's cast), +-inf past its range."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def binary32_vector(value, name):
    """`value` as a Vec3 of binary32 numbers, or an error naming `name`."""
    v = vector(value, name)
    for i, x in enumerate(v):
        if round32(x) != x:
            raise ValueError(f"{name}[{i}] = {x!r} is not a binary32 number "
                             "(round the inputs to binary32 first)")
    return v


def settle(hi, lo, bound, precision):
    """round(hi + lo) to `precision` if every value within `bound` of hi + lo
    rounds to it (Ziv's test), else None.  For binary64, hi = fl(hi + lo)."""
    if not (math.isfinite(hi) and math.isfinite(lo) and bound < math.inf):
        return None
    if precision == "binary32":
        # The binary64 sums below round by at most 2**-53 |hi| each: widen by more.
        width = bound * (1 + 2.0 ** -40) + 2.0 ** -50 * abs(hi) + 2.0 ** -1074
        below, above = round32(hi + (lo - width)), round32(hi + (lo + width))
        return below if below == above != 0 else None
    # hi is a normal binary64 number; its cell is hi -+ half the gap to its
    # neighbours, the smaller gap (below a power of two) on both sides.
    if not 2.0 ** -1000 <= abs(hi):
        return None
    half = (abs(hi) - math.nextafter(abs(hi), 0)) / 2
    return hi if abs(lo) + bound < half * (1 - 2.0 ** -20) else None


U = 2.0 ** -53
"""The unit roundoff of binary64, in which both fast paths compute."""


def two_sum(x, y):
    """(s, e) with s = fl(x + y) and x + y = s + e exactly (Knuth)."""
    s = x + y
    y_part = s - x
    return s, (x - (s - y_part)) + (y - y_part)


def split(x):
    """(hi, lo), x = hi + lo, each half of x's significand (Veltkamp)."""
    t = 134217729.0 * x        # 2**27 + 1
    hi = t - (t - x)
    return hi, x - hi


def two_product(x, y):
    """(p, e) with p = fl(x y) and x y = p + e exactly (Dekker), for |x|, |y| < 2**995
    and a product whose error term is not below the subnormal range."""
    p = x * y
    xh, xl = split(x)
    yh, yl = split(y)
    return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl


class Scaled:
    """Chapter 5's scaled problem |f + D tau| = r, as the stable steps compute it in
    binary64, with what the error bounds need."""

    def __init__(self, P, D, C, r):
        D, e = split_exponent(D)
        f = P - C
        s = exponent(f[0], f[1], f[2], r)
        f, r = scaled(f, -s), math.ldexp(r, -s)
        a = D.dot(D)
        b = 2 * f.dot(D)
        c = f.dot(f) - r * r
        l = f - D * (b / (2 * a))
        l_len = math.sqrt(l.dot(l))
        discrim = 4 * a * (r + l_len) * (r - l_len)
        self.D, self.f, self.r, self.e, self.s = D, f, r, e, s
        self.a, self.b, self.c, self.l_len, self.discrim = a, b, c, l_len, discrim
        # Inputs' size for kappa: max(|P_i|, |C_i|) in the scaled problem.
        self.M = math.ldexp(max(abs(x) for x in (*P, *C)), -s)
        # |l_len - |l|| for the exact l of the exact inputs, with margin.
        self.l_error = 2.0 ** -46 * (3 * max(abs(x) for x in f) + r)

    def decided(self):
        """Whether the discriminant's sign is certain and its relative error,
        rho, small enough for first-order bounds (else: the exact path)."""
        if not (math.isfinite(self.discrim) and self.r != self.l_len):
            return False
        self.rho = 4 * U + self.l_error / abs(self.r - self.l_len)
        return self.rho <= 2.0 ** -10

    def roots(self):
        """[(tau, g'(tau), bound)]: the stable roots, increasing, the derivative of
        g = |f + D tau|^2 - r^2 there, and a first-order bound of each root's error."""
        if self.discrim < 0:
            return []
        R = math.sqrt(self.discrim)
        q = -0.5 * (self.b + math.copysign(R, self.b))
        near, far = sorted((q / self.a, self.c / q))
        return [(near, -R, self.bound(near, R)), (far, R, self.bound(far, R))]

    def bound(self, tau, R):
        """8 u kappa, kappa bounded above from computed quantities."""
        kappa = 2 * self.r * (6 * self.M + 3 * abs(tau) + self.r) / R
        return 8 * U * kappa


def residual(f, f_error, D, r, tau):
    """(g, W): g = |f + f_error + D tau|^2 - r^2 in double-word arithmetic, and
    the largest |w_i| of w = f + D tau."""
    hi, lo = two_product(-r, r)
    W = 0.0
    for i in range(3):
        p, p_error = two_product(D[i], tau)
        w, w_error = two_sum(f[i], p)
        w_error += f_error[i] + p_error
        square, square_error = two_product(w, w)
        hi, sum_error = two_sum(hi, square)
        lo += sum_error + square_error + (2 * w + w_error) * w_error
        W = max(W, abs(w))
    return hi + lo, W


def norm(D):
    """|D| as a double-word (hi, lo), for a scaled D (max |D_i| in [1/2, 1))."""
    hi, lo = 0.0, 0.0
    for x in D:
        square, square_error = two_product(x, x)
        hi, sum_error = two_sum(hi, square)
        lo += sum_error + square_error
    n = math.sqrt(hi)
    square, square_error = two_product(n, n)
    return n, ((hi - square) - square_error + lo) / (2 * n)


def binary64_roots(P, D, C, r):
    """[(t, 0.0, bound)]: the stable roots in binary64, unscaled, or None."""
    problem = Scaled(P, D, C, r)
    if not problem.decided():
        return None
    k = problem.e - problem.s
    return [(unscale(tau, k), 0.0, unscale(bound, k)) for tau, _, bound in problem.roots()]


def refined_roots(P, D, C, r, normalize):
    """[(hi, lo, bound)]: each stable root after one Newton step on a double-word
    residual, as a double-word hi + lo in t, or None."""
    problem = Scaled(P, D, C, r)
    if not problem.decided():
        return None
    f_error = scaled([two_sum(p, -c)[1] for p, c in zip(P, C)], -problem.s)
    M_f = max(abs(x) for x in problem.f)
    rho, a, r = problem.rho, problem.a, problem.r
    roots = []
    for tau, slope, first in problem.roots():
        g, W = residual(problem.f, f_error, problem.D, r, tau)
        delta = -g / slope
        hi, lo = two_sum(tau, delta)
        R = abs(slope)
        g_error = 2.0 ** -100 * (r * r + 3 * W * (3 * M_f + 3 * abs(tau) + 3 * W))
        bound = ((rho * first + 2 * a * first * first / R + 2 * g_error / R) * (1 + 2 * rho)
                 + 2.0 ** -50 * abs(delta) + 2.0 ** -1060)
        if normalize:
            n, n_lo = norm(problem.D)
            p, p_error = two_product(hi, n)
            hi, lo = two_sum(p, p_error + (hi * n_lo + lo * n))
            bound = bound * (n + abs(n_lo)) * (1 + 4 * U) + 2.0 ** -100 * abs(p)
            k = -problem.s
        else:
            k = problem.e - problem.s
        roots.append((unscale(hi, k), unscale(lo, k), unscale(bound, k) + 2.0 ** -1074))
    return roots


def exact_sqrt(R):
    """sqrt(R) as a Fraction if the Fraction R > 0 is a square, else None."""
    n, d = math.isqrt(R.numerator), math.isqrt(R.denominator)
    return Fraction(n, d) if n * n == R.numerator and d * d == R.denominator else None


def sqrt_bracket(R, k):
    """(lo, hi): Fractions with lo <= sqrt(R) <= hi and hi - lo = 2**-k / denominator."""
    n, d = R.numerator, R.denominator
    S = math.isqrt((n * d) << (2 * k))      # S <= sqrt(n d) 2**k < S + 1
    return Fraction(S, d << k), Fraction(S + 1, d << k)


def round_surds(terms, den, precision):
    """sum(coef sqrt(R) for coef, R in terms) / den (den > 0), rounded once to
    `precision`; -inf if the value is negative (a root behind the origin)."""
    rational, surds = Fraction(0), []
    for coef, R in terms:
        if coef == 0:
            continue
        root = exact_sqrt(R)
        if root is None:
            surds.append((coef, R))
        else:
            rational += coef * root
    if not surds:
        return -math.inf if rational < 0 else round_rational(rational / den, precision)
    # Irrational (a sum of surds with non-square radicands, over our forms):
    # it is no midpoint and not 0, so the bracket settles both (Ziv's loop).
    k = 64
    while True:
        lo = hi = rational
        for coef, R in surds:
            s_lo, s_hi = sqrt_bracket(R, k)
            lo += min(coef * s_lo, coef * s_hi)
            hi += max(coef * s_lo, coef * s_hi)
        if hi < 0:
            return -math.inf
        if lo > 0:
            below, above = round_rational(lo / den, precision), round_rational(hi / den, precision)
            if below == above:
                return below
        k *= 2


def exact_roots(P, D, C, r, normalize, precision):
    """The real roots of |P + D t - C| = r for the binary inputs, increasing, each
    exact and rounded once to `precision` (-inf for a negative one)."""
    f = [Fraction(p) - Fraction(c) for p, c in zip(P, C)]
    d = [Fraction(x) for x in D]
    a = sum(x * x for x in d)
    b = sum(x * y for x, y in zip(f, d))
    c = sum(x * x for x in f) - Fraction(r) ** 2
    delta = b * b - a * c
    if delta < 0:
        return []
    # t = (-b -+ sqrt(delta)) / a for the direction as given; for a unit one,
    # times |D| = sqrt(a).  With delta a square, -b -+ sqrt(delta) is rational
    # (0 for a root at the origin) and multiplies one surd; else the two
    # terms are surds whose sum is irrational unless b = 0, where one is left.
    unit = a if normalize else Fraction(1)
    root = Fraction(0) if delta == 0 else exact_sqrt(delta)
    if root is not None:
        values = [[(-b - root, unit)]] + ([[(-b + root, unit)]] if root else [])
    else:
        values = [[(-b, unit), (sign, delta * unit)] for sign in (-1, 1)]
    return [round_surds(terms, a, precision) for terms in values]


def _inputs(origin, direction, center, radius, normalize, precision):
    """The arguments checked as the reference's Ray and Sphere check them (and,
    for binary32 answers, that they are binary32 numbers)."""
    if not isinstance(normalize, bool):
        raise TypeError(f"normalize must be True or False, not {normalize!r}")
    take = binary32_vector if precision == "binary32" else vector
    P, D, C = take(origin, "origin"), take(direction, "direction"), take(center, "center")
    r = take((radius, 0, 0), "radius")[0] if precision == "binary32" else real(radius, "radius")
    if D == (0.0, 0.0, 0.0):
        raise ValueError("direction must not be the zero vector")
    if r <= 0:
        raise ValueError(f"radius must be > 0, got {r!r}")
    return P, D, C, r


def solve(origin, direction, center, radius, normalize=True, precision="binary64"):
    """((count, t1, t2), path): the roots rounded once to `precision`, and which
    path settled them: "binary64", "double-word" or "exact"."""
    if precision not in FORMATS:
        raise ValueError(f"precision must be 'binary32' or 'binary64', not {precision!r}")
    P, D, C, r = _inputs(origin, direction, center, radius, normalize, precision)
    attempts = [("double-word", lambda: refined_roots(P, D, C, r, normalize))]
    if precision == "binary32":
        unit = normalized(D, "direction") if normalize else D
        attempts.insert(0, ("binary64", lambda: binary64_roots(P, unit, C, r)))
    if all(math.isfinite(x) for x in P - C):
        for path, attempt in attempts:
            roots = attempt()
            if roots is not None:
                rounded = [settle(hi, lo, bound, precision) for hi, lo, bound in roots]
                if None not in rounded:
                    return lab_convention(rounded), path
    return lab_convention(exact_roots(P, D, C, r, normalize, precision)), "exact"


def intersections_binary32(origin, direction, center, radius, normalize=True):
    """(count, t1, t2) with the lab's conventions, every t the exact root for
    these binary32 inputs rounded once to binary32."""
    return solve(origin, direction, center, radius, normalize, "binary32")[0]


def intersections_binary64(origin, direction, center, radius, normalize=True):
    """(count, t1, t2) with the lab's conventions, every t the exact root for
    these inputs rounded once to binary64."""
    return solve(origin, direction, center, radius, normalize, "binary64")[0]
