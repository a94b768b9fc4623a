# Tangled from spec/15-rounding-once.md, spec/16-rounding-once-other-operations.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Answers that round once: sphere roots, a plane's t, points, normals and the closest
hit, correctly rounded at binary32 and binary64."""
import math
import struct
from fractions import Fraction

from .constants import NO_HIT
from .plane import Plane
from .ray import Ray
from .sphere import Sphere, difference, lab_convention
from .vector import Vec3, exponent, normalized, real, scaled, split_exponent, unscale, vector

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
"""The unit roundoff of binary64, in which both fast rungs compute."""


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
        f = P - C       # finite: an overflowing P - C goes straight to the exact rung
        s = exponent(f[0], f[1], f[2], r)
        f, r = scaled(f, -s), math.ldexp(r, -s)
        # <<Compute the quadratic's coefficients about the center>>
        a = D.dot(D)
        b = 2 * f.dot(D)
        c = f.dot(f) - r * r
        # <<Compute the discriminant without cancellation>>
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
        rho, small enough for first-order bounds (else: the exact rung)."""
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


def binary32_stable_roots(P, D, C, r):
    """(near, far): chapter 5's stable roots for the direction as given, every
    operation rounded to binary32 (round32 of a binary64 operation on binary32
    operands is the binary32 operation: 53 >= 2 * 24 + 2), or None for a miss, a
    tangent or a P - C that overflows binary32."""
    def dot(u, w):
        return round32(round32(round32(u[0] * w[0]) + round32(u[1] * w[1]))
                       + round32(u[2] * w[2]))
    f = [round32(p - c) for p, c in zip(P, C)]
    if not all(math.isfinite(x) for x in f):
        return None
    e, s = exponent(*D), exponent(*f, r)
    D = [round32(math.ldexp(x, -e)) for x in D]
    f, r = [round32(math.ldexp(x, -s)) for x in f], round32(math.ldexp(r, -s))
    a, b = dot(D, D), round32(2 * dot(f, D))
    c = round32(dot(f, f) - round32(r * r))
    h = round32(b / round32(2 * a))
    l = [round32(x - round32(d * h)) for x, d in zip(f, D)]
    l_len = round32(math.sqrt(dot(l, l)))
    discrim = round32(round32(round32(4 * a) * round32(r + l_len)) * round32(r - l_len))
    if not discrim > 0:
        return None
    q = round32(-0.5 * round32(b + math.copysign(round32(math.sqrt(discrim)), b)))
    t0, t1 = round32(q / a), round32(c / q)
    return tuple(round32(math.ldexp(t, s - e)) for t in sorted((t0, t1)))


def binary32_cell(v):
    """(m_lo, m_hi): the binary32 midpoints either side of the binary32 v != 0,
    increasing, as binary64 numbers (25 significant bits: exact)."""
    bits = struct.unpack("<I", struct.pack("<f", abs(v)))[0]
    below, above = (struct.unpack("<f", struct.pack("<I", b))[0] for b in (bits - 1, bits + 1))
    lo, hi = (abs(v) + below) * 0.5, (abs(v) + above) * 0.5
    return (lo, hi) if v > 0 else (-hi, -lo)


def certified_residual(f, x, r_square, m):
    """(g, bound): g(m) = |f + x m|^2 - r^2 in binary64 and 2**-48 S, a bound of
    its error there and, for m the cell's end farther from 0, at the other end."""
    p = [xi * m for xi in x]
    w = [fi + pi for fi, pi in zip(f, p)]
    g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
    A = [abs(fi) + abs(pi) for fi, pi in zip(f, p)]
    return g, 2.0 ** -48 * (((A[0] * A[0] + A[1] * A[1]) + A[2] * A[2]) + r_square)


def binary32_roots(P, D, C, r, normalize):
    """[near, far] each the exact root rounded once to binary32, certified by
    the signs of the residual at its cell's ends, or None (the next rung)."""
    stable = binary32_stable_roots(P, D, C, r)
    if stable is None or not all(math.isfinite(t) for t in stable):
        return None
    f = [p - c for p, c in zip(P, C)]
    r_square = r * r
    if normalize:
        n = math.sqrt((D[0] * D[0] + D[1] * D[1]) + D[2] * D[2])
        x = [d / n for d in D]
    else:
        n, x = 1.0, list(D)
    roots = []
    for sign, tau in zip((1, -1), stable):        # g falls through the near root
        w = [fi + di * tau for fi, di in zip(f, D)]
        g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
        slope = 2 * ((w[0] * D[0] + w[1] * D[1]) + w[2] * D[2])
        if slope == 0:
            return None
        v = round32((tau - g / slope) * n)
        if not 2.0 ** -125 <= abs(v) < math.inf:
            return None
        lo, hi = binary32_cell(v)
        outer = hi if v > 0 else lo
        g_outer, bound = certified_residual(f, x, r_square, outer)
        g_inner, _ = certified_residual(f, x, r_square, lo if v > 0 else hi)
        g_lo, g_hi = (g_inner, g_outer) if v > 0 else (g_outer, g_inner)
        if not (sign * g_lo > bound and sign * g_hi < -bound):
            return None
        roots.append(v)
    return roots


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


def exact_quadratic(P, D, C, r):
    """(f, d, a, b, delta) as Fractions: f = P - C, d = D, a = D.D, the half
    coefficient b = f.D and delta = b^2 - ac, c = f.f - r^2, all exact."""
    f = [Fraction(p) - Fraction(c) for p, c in zip(P, C)]
    d = [Fraction(x) for x in D]
    a = sum(x * x for x in d)
    b = sum(x * y for x, y in zip(f, d))
    c = sum(x * x for x in f) - Fraction(r) ** 2
    return f, d, a, b, b * b - a * c


def exact_roots(P, D, C, r, normalize, precision):
    """The real roots of |P + D t - C| = r for the binary inputs, increasing, each
    exact and rounded once to `precision` (-inf for a negative one)."""
    _, _, a, b, delta = exact_quadratic(P, D, C, r)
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


def binary32_number(value, name):
    """`value` as a finite binary32 number, or an error naming `name`."""
    x = real(value, name)
    if round32(x) != x:
        raise ValueError(f"{name} = {x!r} is not a binary32 number "
                         "(round the inputs to binary32 first)")
    return x


def _precision(precision):
    if precision not in FORMATS:
        raise ValueError(f"precision must be 'binary32' or 'binary64', not {precision!r}")
    return precision


def _ray_inputs(origin, direction, normalize, precision):
    """The ray's arguments checked as the reference's Ray checks them (and, for
    binary32 answers, that they are binary32 numbers): (P, D)."""
    if not isinstance(normalize, bool):
        raise TypeError(f"normalize must be True or False, not {normalize!r}")
    take = binary32_vector if precision == "binary32" else vector
    P, D = take(origin, "origin"), take(direction, "direction")
    if D == (0.0, 0.0, 0.0):
        raise ValueError("direction must not be the zero vector")
    return P, D


def sphere_inputs(center, radius, precision):
    """The sphere's arguments checked as the reference's Sphere checks them: (C, r)."""
    C = (binary32_vector if precision == "binary32" else vector)(center, "center")
    r = (binary32_number if precision == "binary32" else real)(radius, "radius")
    if r <= 0:
        raise ValueError(f"radius must be > 0, got {r!r}")
    return C, r


def rounded_roots(P, D, C, r, normalize, precision, binary32_rung=True):
    """(roots, rung): the real roots of the checked inputs, increasing, each rounded
    once to `precision` (-inf for a negative one), and the rung that settled them.
    binary32_rung=False climbs the ladder without the binary32 rung (the C++
    client's rounded build has not taken it up: its rungs are compared so)."""
    attempts = [("double-word", lambda: refined_roots(P, D, C, r, normalize))]
    if precision == "binary32":
        unit = normalized(D, "direction") if normalize else D
        attempts.insert(0, ("binary64", lambda: binary64_roots(P, unit, C, r)))
    if all(math.isfinite(x) for x in P - C):
        if precision == "binary32" and binary32_rung:
            roots = binary32_roots(P, D, C, r, normalize)
            if roots is not None:
                return roots, "binary32"
        for rung, attempt in attempts:
            roots = attempt()
            if roots is not None:
                rounded = [settle(hi, lo, bound, precision) for hi, lo, bound in roots]
                if None not in rounded:
                    return rounded, rung
    return exact_roots(P, D, C, r, normalize, precision), "exact"


def solve(origin, direction, center, radius, normalize=True, precision="binary64"):
    """((count, t1, t2), rung): the roots rounded once to `precision`, and which
    rung settled them: "binary32", "binary64", "double-word" or "exact"."""
    _precision(precision)
    P, D = _ray_inputs(origin, direction, normalize, precision)
    C, r = sphere_inputs(center, radius, precision)
    roots, rung = rounded_roots(P, D, C, r, normalize, precision)
    return lab_convention(roots), rung


def intersections_binary32(origin, direction, center, radius, normalize=True):
    """(count, t1, t2) with the lab's conventions, every t the exact root for
    these binary32 inputs rounded once to binary32."""
    return solve(origin, direction, center, radius, normalize, "binary32")[0]


def intersections_binary64(origin, direction, center, radius, normalize=True):
    """(count, t1, t2) with the lab's conventions, every t the exact root for
    these inputs rounded once to binary64."""
    return solve(origin, direction, center, radius, normalize, "binary64")[0]


def settle_value(x, bound):
    """settle() at binary32 for a value whose sign needs no certifying: also an
    exact 0 (x and bound both 0)."""
    return 0.0 if x == 0 and bound == 0 else settle(x, 0.0, bound, "binary32")


def round_signed(terms, den, precision):
    """sum(coef sqrt(R) for coef, R in terms) / den (den > 0), of either sign,
    rounded once to `precision`; +0.0 for 0."""
    value = round_surds(terms, den, precision)
    if value == -math.inf:      # negative: its magnitude, rounded (ties to even is symmetric)
        value = -round_surds([(-coef, R) for coef, R in terms], den, precision)
    return value + 0.0


def plane_binary64(P, D, N, d, normalize):
    """(t, bound): chapter 4's t = -(P.N + d)/(D.N) in binary64 for binary32
    inputs, times |D| for a normalized ray; None if the sign of D.N is uncertain."""
    n, m = P.dot(N) + d, D.dot(N)
    size_n = abs(P[0] * N[0]) + abs(P[1] * N[1]) + abs(P[2] * N[2]) + abs(d)
    size_m = abs(D[0] * N[0]) + abs(D[1] * N[1]) + abs(D[2] * N[2])
    error_n, error_m = 4 * U * size_n, 4 * U * size_m
    if not abs(m) > error_m:
        return None
    t = -n / m
    bound = U * abs(t) + (error_n + abs(t) * (1 + 2 * U) * error_m) / (abs(m) - error_m)
    if normalize:
        length = D.length()
        t, bound = t * length, length * ((1 + 2 * U) * bound + 2 * U * abs(t)) + 2 * U * abs(t * length)
    return t, bound


def plane_exact(P, D, N, d, normalize, precision):
    """-(P.N + d)/(D.N), times |D| for a normalized ray, exact and rounded once
    to `precision` (-inf if negative); None where D.N = 0."""
    p, v, w = ([Fraction(x) for x in u] for u in (P, D, N))
    n = sum(x * y for x, y in zip(p, w)) + Fraction(d)
    m = sum(x * y for x, y in zip(v, w))
    if m == 0:
        return None
    unit = sum(x * x for x in v) if normalize else Fraction(1)
    sign = 1 if m > 0 else -1
    return round_surds([(-sign * n, unit)], abs(m), precision)


def plane_t(P, D, N, d, normalize, precision):
    """The plane's t for checked inputs, rounded once, with the lab's conventions
    (NO_HIT: parallel, behind the origin, or past the largest finite number)."""
    t = None
    if precision == "binary32":
        fast = plane_binary64(P, D, N, d, normalize)
        t = None if fast is None else settle(fast[0], 0.0, fast[1], precision)
    if t is None:
        t = plane_exact(P, D, N, d, normalize, precision)
    return t + 0.0 if t is not None and 0 <= t < math.inf else NO_HIT


def point_binary64(P, D, t, normalize):
    """(X, bounds): chapter 2's P + D t in binary64 (the reference's Ray) for
    binary32 inputs, and a bound of each coordinate's error."""
    ray = Ray(P, D, normalize)
    X = ray.point_at(t)
    if normalize:
        return X, [5 * U * abs(u * t) + 2 * U * abs(x) for u, x in zip(ray.direction, X)]
    return X, [2 * U * abs(x) for x in X]


def point_exact(P, D, t, normalize, precision):
    """P + D t (D/|D| for a normalized ray), each coordinate exact and rounded
    once to `precision` (+-inf past its range)."""
    p, v, tt = [Fraction(x) for x in P], [Fraction(x) for x in D], Fraction(t)
    if not normalize:
        return Vec3(*(round_signed([(p[i] + tt * v[i], 1)], 1, precision) for i in range(3)))
    a = sum(x * x for x in v)
    return Vec3(*(round_signed([(p[i] * a, 1), (tt * v[i], a)], a, precision) for i in range(3)))


def normal_binary64(w):
    """(n, bounds): chapter 1's normalized(w) in binary64, w within u of the exact
    vector (a sphere's X - C) or exact (a plane's N)."""
    n = normalized(w, "the normal's vector")
    return n, [6 * U * abs(x) for x in n]


def normal_exact(w, precision):
    """w/|w| for the Fractions w, each component exact and rounded once."""
    S = sum(x * x for x in w)
    return Vec3(*(round_signed([(x, S)], S, precision) for x in w))


def hit_normal_binary64(P, D, C, r, normalize, which):
    """(n, bounds) at root `which` (0 near, 1 far) of the sphere's binary64 rung, in
    binary64, with a bound of each component's error; None where that rung is undecided."""
    problem = Scaled(P, normalized(D, "direction") if normalize else D, C, r)
    if not problem.decided() or problem.discrim < 0:
        return None
    tau, _, bound = problem.roots()[which]
    f, D, r = problem.f, problem.D, problem.r
    n, bounds = [], []
    for i in range(3):
        w = f[i] + D[i] * tau
        n.append(w / r)
        error = 2 * U * abs(f[i]) + 5 * U * abs(D[i] * tau) + (1 + 2.0 ** -40) * abs(D[i]) * bound
        bounds.append((error + 2 * U * abs(w)) / r + 2 * U * abs(n[-1]))
    return Vec3(*n), bounds


def hit_normal_exact(P, D, C, r, which, precision):
    """(X - C)/r at the sphere's exact root `which` (0 near or tangent, 1 far),
    each component exact and rounded once: (a f - b D -+ D sqrt(delta)) / (a r)."""
    f, d, a, b, delta = exact_quadratic(P, D, C, r)
    s = 0 if delta == 0 else (-1 if which == 0 else 1)
    return Vec3(*(round_signed([(a * f[i] - b * d[i], 1), (s * d[i], delta)], a * Fraction(r), precision)
                  for i in range(3)))


def _sign(x):
    return (x > 0) - (x < 0)


def sign_of(x, y, R):
    """The sign of x + y sqrt(R), exactly (Fractions, R >= 0)."""
    sx, sy = _sign(x), _sign(y) if R else 0
    if sy == 0 or sx == sy:
        return sx or sy
    if sx == 0:
        return sy
    return sx * _sign(x * x - y * y * R)     # opposite signs: the larger square wins


def sign_of_two(x, y, R1, z, R2):
    """The sign of x + y sqrt(R1) + z sqrt(R2), exactly."""
    left, sz = sign_of(x, y, R1), _sign(z) if R2 else 0
    if sz == 0 or left == sz:
        return left or sz
    if left == 0:
        return sz
    # (x + y sqrt(R1))^2 - z^2 R2 = (x^2 + y^2 R1 - z^2 R2) + 2 x y sqrt(R1)
    return left * sign_of(x * x + y * y * R1 - z * z * R2, 2 * x * y, R1)


def exact_hit(P, D, obj, which):
    """The object's hit t for D as given, exactly, as (x, y, R): t = x + y sqrt(R)."""
    if isinstance(obj, Sphere):
        _, _, a, b, delta = exact_quadratic(P, D, obj.center, obj.radius)
        return -b / a, Fraction(0 if delta == 0 else (-1 if which == 0 else 1), 1) / a, delta
    N, d = obj.normal, Fraction(obj.distance)
    n = sum(Fraction(p) * Fraction(x) for p, x in zip(P, N)) + d
    m = sum(Fraction(v) * Fraction(x) for v, x in zip(D, N))
    return -n / m, Fraction(0), Fraction(0)


def first_hit(P, D, obj, normalize, precision):
    """(t, which) of the object's closest hit, t rounded once, or None: `which` is
    the sphere's root (0 near or tangent, 1 far), None for a plane."""
    if isinstance(obj, Sphere):
        roots, _ = rounded_roots(P, D, obj.center, obj.radius, normalize, precision)
        return next(((t + 0.0, which) for which, t in enumerate(roots) if 0 <= t < math.inf), None)
    t = plane_t(P, D, obj.normal, obj.distance, normalize, precision)
    return None if t == NO_HIT else (t, None)


def _difference(first, second):
    """(x, y, R1, z, R2) with first - second = x + y sqrt(R1) + z sqrt(R2)."""
    (x1, y1, R1), (x2, y2, R2) = first, second
    return x1 - x2, y1, R1, -y2, R2


def plane_inputs(normal, distance, precision):
    """The plane's arguments checked as the reference's Plane checks them: (N, d)."""
    N = (binary32_vector if precision == "binary32" else vector)(normal, "normal")
    d = (binary32_number if precision == "binary32" else real)(distance, "distance")
    if N == (0.0, 0.0, 0.0):
        raise ValueError("normal must not be the zero vector")
    return N, d


def plane_intersection(origin, direction, normal, distance, normalize=True, precision="binary64"):
    """Plane(distance, normal).intersection(Ray(origin, direction, normalize)), the
    exact t rounded once to `precision`, or NO_HIT."""
    P, D = _ray_inputs(origin, direction, normalize, _precision(precision))
    N, d = plane_inputs(normal, distance, precision)
    return plane_t(P, D, N, d, normalize, precision)


def point_at(origin, direction, t, normalize=True, precision="binary64"):
    """Ray(origin, direction, normalize).point_at(t), each coordinate exact and rounded
    once to `precision`; an error where one is past its largest finite number."""
    P, D = _ray_inputs(origin, direction, normalize, _precision(precision))
    t = (binary32_number if precision == "binary32" else real)(t, "t") + 0.0
    if t < 0:
        raise ValueError(f"t must be >= 0, got {t!r}")
    X = None
    if precision == "binary32":
        fast, bounds = point_binary64(P, D, t, normalize)
        X = [settle_value(x, bound) for x, bound in zip(fast, bounds)]
    if X is None or None in X:
        X = point_exact(P, D, t, normalize, precision)
    if not all(math.isfinite(x) for x in X):
        raise ValueError(f"point_at({t!r}) overflows {precision}")
    return Vec3(*X)


def _normal(w, exact, precision):
    """w/|w| rounded once: the fast rung on the binary64 w (binary32), else `exact()`."""
    if precision == "binary32":
        fast, bounds = normal_binary64(w)
        n = [settle_value(x, bound) for x, bound in zip(fast, bounds)]
        if None not in n:
            return Vec3(*n)
    return normal_exact(exact(), precision)


def sphere_normal(center, point, precision="binary64"):
    """Sphere(center, r).normal_at(point), (X - C)/|X - C| exact and rounded once to
    `precision`; an error at the center."""
    take = binary32_vector if _precision(precision) == "binary32" else vector
    C, X = take(center, "center"), take(point, "point")
    if X == C:
        raise ValueError("point is the sphere's center, where no normal is defined")
    return _normal(difference(X, C)[0], lambda: [Fraction(x) - Fraction(c) for x, c in zip(X, C)],
                   precision)


def plane_normal(normal, point, precision="binary64"):
    """Plane(d, normal).normal_at(point), N/|N| exact and rounded once to `precision`
    (the same at every point, which must still be a point)."""
    N, _ = plane_inputs(normal, 0.0, _precision(precision))
    (binary32_vector if precision == "binary32" else vector)(point, "point")
    return _normal(N, lambda: [Fraction(x) for x in N], precision)


def closest_hit(origin, direction, objects, normalize=True, precision="binary64"):
    """(index, t, normal) of the object whose exact first hit is closest (the first
    added of exactly equal ones), t and the normal there rounded once to
    `precision`; None when the ray meets nothing."""
    P, D = _ray_inputs(origin, direction, normalize, _precision(precision))
    best = None
    for index, obj in enumerate(objects):
        if isinstance(obj, Sphere):
            sphere_inputs(obj.center, obj.radius, precision)
        elif isinstance(obj, Plane):
            plane_inputs(obj.normal, obj.distance, precision)
        else:
            raise TypeError(f"objects[{index}] must be a Sphere or a Plane, not {type(obj).__name__}")
        hit = first_hit(P, D, obj, normalize, precision)
        if hit is None:
            continue
        if best is None or hit[0] < best[1] or (
                hit[0] == best[1] and sign_of_two(*_difference(exact_hit(P, D, obj, hit[1]),
                                                               exact_hit(P, D, best[3], best[2]))) < 0):
            best = (index, hit[0], hit[1], obj)
    if best is None:
        return None
    index, t, which, obj = best
    if isinstance(obj, Plane):
        return index, t, plane_normal(obj.normal, P, precision)
    fast = None
    if precision == "binary32":
        fast = hit_normal_binary64(P, D, obj.center, obj.radius, normalize, which)
    if fast is not None:
        n = [settle_value(x, bound) for x, bound in zip(*fast)]
        if None not in n:
            return index, t, Vec3(*n)
    return index, t, hit_normal_exact(P, D, obj.center, obj.radius, which, precision)

