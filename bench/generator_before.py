"""The generator's whole-case path as it was before bench.generator's goal: the peer it is timed beside.

A faithful copy, frozen at commit f3de841 (main, before branch gen-speed),
of every function `conformance.generator.sphere.sphere_case` ran then: the
exact solver and its brackets (sphere.py), the conditioning, the outcomes
(outcomes.py), the `exact` and zero-root checks (exactness.py, with
Fractions) and exact.Value's rounding (exact.py).  `python -m
bench.generator` times it and today's sphere_case on the same cases in one
run and requires the two to give identical case records.  Only the
definitions the two share by design — the precisions, K, `widen` and
`scaled_length` — are imported; nothing here is to be edited except to
follow a change of those.  Standard library only.
"""
import math
from dataclasses import dataclass, field
from fractions import Fraction
from itertools import product
from math import frexp, isqrt, nextafter
from struct import pack, unpack

from conformance.precision import BINARY32, PRECISIONS, is_binary32, to_binary32
from conformance.generator.tolerance import K, scaled_length, widen


# ---- exact.py ---------------------------------------------------------------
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



# ---- exactness.py (the sphere's checks) ------------------------------------

class Inexact(Exception):
    """An intermediate is not a number of the precision."""


class Arithmetic:
    """Exact operations that raise Inexact when a result is not representable."""

    def __init__(self, precision):
        bits = 24 if precision.name == "binary32" else 53
        self.bits = bits
        self.min_exp = -149 if bits == 24 else -1074      # the smallest subnormal's exponent
        self.max_exp = 127 if bits == 24 else 1023        # the largest finite's top bit

    def check(self, x):
        x = Fraction(x)
        n, d = x.numerator, x.denominator
        if n == 0:
            return x
        if d & (d - 1):
            raise Inexact                       # not a dyadic rational
        m = abs(n)
        low = (m & -m).bit_length() - 1         # trailing zero bits of the numerator
        m >>= low
        e = low - (d.bit_length() - 1)          # x = +- m 2**e, m odd
        if m.bit_length() > self.bits or e < self.min_exp or e + m.bit_length() - 1 > self.max_exp:
            raise Inexact
        return x

    def mul(self, a, b):
        return self.check(Fraction(a) * b)

    def div(self, a, b):
        return self.check(Fraction(a) / b)

    def add(self, a, b):
        return self.check(Fraction(a) + b)

    def sub(self, a, b):
        return self.check(Fraction(a) - b)

    def sqrt(self, x):
        x = Fraction(x)
        if x < 0:
            raise Inexact
        n, d = x.numerator, x.denominator
        s = isqrt(n * d)
        if s * s != n * d:
            raise Inexact
        return self.check(Fraction(s, d))

    def total(self, terms):
        """The sum of representable terms, every partial sum of every order checked:
        the partial sums of any order are sums of subsets of the terms."""
        terms = [self.check(t) for t in terms]
        for subset in range(1, 1 << len(terms)):
            self.check(sum((t for i, t in enumerate(terms) if subset >> i & 1), Fraction(0)))
        return self.check(sum(terms, Fraction(0)))

    def dot(self, u, v):
        return self.total([self.mul(x, y) for x, y in zip(u, v)])

    def scale2(self, v, k):
        """v * 2**k (a power-of-two scaling: exact unless it leaves the range)."""
        return [self.check(Fraction(x) * Fraction(2) ** k) for x in v]

    def unit(self, v):
        """v / |v|, both as given (D.D, sqrt, divide) and scaled first (spec/02)."""
        length = self.sqrt(self.dot(v, v))
        out = [self.div(x, length) for x in v]
        w = self.scale2(v, -_exponent(v))
        wl = self.sqrt(self.dot(w, w))
        for x in w:
            self.div(x, wl)
        return out


def _exponent(values):
    return frexp(max(abs(float(x)) for x in values))[1]


def _exact(compute):
    try:
        compute()
        return True
    except Inexact:
        return False


def direction(arith, D, normalize):
    D = [arith.check(x) for x in D]
    return arith.unit(D) if normalize else D


def _square(x):
    """True if the dyadic rational x >= 0 has an exact dyadic square root."""
    n, d = x.numerator, x.denominator
    return n >= 0 and isqrt(n) ** 2 == n and isqrt(d) ** 2 == d


def _roots_rational(P, D, C, r, normalize):
    """A necessary condition, cheap to test first: |D| (if normalized) and the lab's
    sqrt(b^2 - 4ac) are exact rationals — most cases fail here."""
    D = [Fraction(x) for x in D]
    if normalize:
        DD = sum(x * x for x in D)
        if not _square(DD):
            return False
        length = Fraction(isqrt(DD.numerator), isqrt(DD.denominator))
        D = [x / length for x in D]
    P, C, r = [Fraction(x) for x in P], [Fraction(x) for x in C], Fraction(r)
    a = sum(x * x for x in D)
    b = 2 * sum(d * (p - c) for p, d, c in zip(P, D, C))
    c = sum((p - q) ** 2 for p, q in zip(P, C)) - r * r
    disc = b * b - 4 * a * c
    return disc < 0 or _square(disc)


def sphere_exact(P, D, C, r, normalize, precision):
    """True if every intermediate of both sphere formulations is exact at `precision`."""
    if not _roots_rational(P, D, C, r, normalize):
        return False
    arith = Arithmetic(precision)

    def compute():
        P_, C_ = [arith.check(x) for x in P], [arith.check(x) for x in C]
        D_ = direction(arith, D, normalize)
        r_ = arith.check(r)
        _lab_sphere(arith, P_, D_, C_, r_)
        _stable_sphere(arith, P_, D_, C_, r_)
    return _exact(compute)


def _lab_c(A, P, C, r):
    """The lab's c = P.P + C.C - 2 P.C - r r, its four terms summed in every order."""
    return A.total([A.dot(P, P), A.dot(C, C), A.mul(-2, A.dot(P, C)), -A.mul(r, r)])


def _stable_f_r(A, P, C, r):
    """f = P - C and r, scaled jointly by a power of two (spec/05)."""
    f = [A.sub(p, c) for p, c in zip(P, C)]
    s = _exponent([*f, r])
    return A.scale2(f, -s), A.scale2([r], -s)[0], s


def _lab_sphere(A, P, D, C, r):
    a = A.dot(D, D)
    b = A.mul(2, A.sub(A.dot(P, D), A.dot(D, C)))
    c = _lab_c(A, P, C, r)
    disc = A.sub(A.mul(b, b), A.mul(A.mul(4, a), c))
    A.mul(a, c)
    if disc < 0:
        return
    root = A.sqrt(disc)
    two_a = A.mul(2, a)
    for s in (-1, 1):
        A.div(A.add(-b, s * root), two_a)


def _stable_sphere(A, P, D, C, r):
    e = _exponent(D)
    D = A.scale2(D, -e)
    f, r, s = _stable_f_r(A, P, C, r)
    a = A.dot(D, D)
    b = A.mul(2, A.dot(f, D))
    c = A.total([*(A.mul(x, x) for x in f), -A.mul(r, r)])
    k = A.div(b, A.mul(2, a))
    l = [A.sub(f[i], A.mul(D[i], k)) for i in range(3)]
    l_len = A.sqrt(A.dot(l, l))
    discrim = A.mul(A.mul(A.mul(4, a), A.add(r, l_len)), A.sub(r, l_len))
    if discrim < 0:
        return
    if discrim == 0:
        taus = [A.div(-b, A.mul(2, a))]
    else:
        root = A.sqrt(discrim)
        q = A.mul(Fraction(-1, 2), A.add(b, root if b >= 0 else -root))
        taus = [A.div(q, a), A.div(c, q)]
    for tau in taus:
        A.scale2([tau], s - e)


def _zero(compute):
    try:
        return compute() == 0
    except Inexact:
        return False


def zero_root_certain_sphere(P, C, r, precision):
    """True if c is exactly 0 at `precision` in the lab's form and the stable one, every
    sum in every order: the root at t = 0 is computed as 0, and counts, everywhere."""
    A = Arithmetic(precision)
    # c's exact value first: it is rarely 0, and then nothing need be checked
    if sum((Fraction(p) - Fraction(c)) ** 2 for p, c in zip(P, C)) != Fraction(r) ** 2:
        return False

    def c_both():
        P_, C_, r_ = [A.check(x) for x in P], [A.check(x) for x in C], A.check(r)
        f, rs, _ = _stable_f_r(A, P_, C_, r_)
        stable = A.total([*(A.mul(x, x) for x in f), -A.mul(rs, rs)])
        return abs(_lab_c(A, P_, C_, r_)) + abs(stable)
    return _zero(c_both)



# ---- outcomes.py ------------------------------------------------------------

IN, OUT, EITHER = "in", "out", "either"


def clip(interval, precision):
    lo, hi = interval
    return [max(lo, 0.0), min(hi, precision.max)]


def status(interval, precision):
    """Whether a root in `interval` is certainly valid, certainly not, or may be either."""
    lo, hi = interval
    if lo >= 0 and hi <= precision.max:
        return IN
    if hi < 0 or lo > precision.max:
        return OUT
    return EITHER


def flip_flag(interval, precision):
    lo, hi = interval
    if lo < 0 <= hi:
        return "root-near-zero"
    return "binary32-overflow" if precision.name == "binary32" else "t-overflow"


def root_outcomes(exact, configurations, precision, merged=False, zero_certain=False):
    """The outcomes list from real-root configurations.

    `exact` is [(valid, interval)] for the exact roots, `valid` meaning
    t* >= 0 and t* within the precision's range; `merged` says that the two
    valid roots round to the same number at this precision, which is one
    intersection (decision 1).  `configurations` is a list of
    (flags, [interval, ...]) — every arrangement of real roots that inputs
    within the tolerance may have, the exact one included.

    Two valid roots whose intervals overlap may be computed equal, and then
    are one intersection, or distinct: both counts are listed (`close-roots`).

    `zero_certain` says that the exact root t = 0 is computed as exactly 0 by
    every implementation (exactness.zero_root_certain_*): the one interval of a
    configuration around 0 is then a root that counts, not a `root-near-zero`.
    """
    valid_roots = [clip(iv, precision) for ok, iv in exact if ok]
    if merged and len(valid_roots) == 2:
        configurations = [((), [iv for ok, iv in exact])] + configurations
        valid_roots = [_hull(valid_roots)]
    valid = {"result": "valid", "count": len(valid_roots), "t": valid_roots}
    seen = {_key(valid): None}
    outcomes = [valid]
    for flags, roots in configurations:
        around_zero = [iv for iv in roots if iv[0] < 0 <= iv[1]]
        settled = around_zero[0] if zero_certain and len(around_zero) == 1 else None
        choices, undecided = [], []
        for iv in roots:
            s = IN if iv is settled else status(iv, precision)
            choices.append([True] if s == IN else [False] if s == OUT else [True, False])
            if s == EITHER:
                undecided.append(iv)
        for pick in product(*choices):
            kept = sorted((clip(iv, precision) for iv, keep in zip(roots, pick) if keep),
                          key=lambda iv: iv[0])
            why = set(flags)
            why.update(flip_flag(iv, precision) for iv in undecided)
            variants = [(kept, why)]
            if len(kept) == 2 and kept[0][1] >= kept[1][0]:
                variants += [([_hull(kept)], why | {"close-roots"}), (kept, why | {"close-roots"})]
            for roots_kept, reasons in variants:
                _add(outcomes, seen, roots_kept, reasons)
    return outcomes


def _add(outcomes, seen, kept, why):
    outcome = {"result": "acceptable", "count": len(kept), "t": kept}
    key = _key(outcome)
    if key in seen:
        if seen[key] is not None and why:
            seen[key]["flags"] = sorted(set(seen[key]["flags"]) | why)
        return
    if not why:
        return
    outcome["flags"] = sorted(why)
    seen[key] = outcome
    outcomes.append(outcome)


def _hull(intervals):
    return [min(iv[0] for iv in intervals), max(iv[1] for iv in intervals)]


def _key(outcome):
    return (outcome["count"], tuple(tuple(iv) for iv in outcome["t"]))


def exact_only(outcomes):
    """The valid outcome alone, flagged `exact`: every intermediate is exact at the
    precision (exactness.py), so a correct implementation has one answer."""
    return [{**outcomes[0], "flags": ["exact"]}]


# ---- sphere.py: the exact roots, the conditioning, the case ----------------

@dataclass
class Root:
    """One real root of the quadratic, exact sign and rounded values."""
    t: float                 # the root, rounded once (t of the ray as given)
    exact: tuple             # (b, s, discrim, a): t_raw = (-b + s sqrt(discrim)) / a
    valid: bool              # t >= 0 exactly and finite in binary64
    point: tuple = ()        # P + D t, rounded once per coordinate
    normal: tuple = ()       # (X - C) / r, likewise

    @property
    def raw(self):
        """The exact root for the raw direction, as an exact.Value (scene ties)."""
        b, s, discrim, a = self.exact
        return Value([(-b, 1), (s, discrim)], a)


@dataclass
class SphereSolution:
    roots: list              # the real roots in increasing order (0, 1 or 2)
    discrim_sign: int
    # Integers kept for the tolerance model (tolerance.py):
    a: int = 0
    b: int = 0
    discrim: int = 0
    E: int = 0
    scaled: dict = field(default_factory=dict)

    @property
    def valid(self):
        return [root for root in self.roots if root.valid]


def solve_sphere(P, D, C, r, normalize, with_points=True, fast=True):
    """The exact SphereSolution of the ray P + D t and the sphere (C, r).

    fast=False rounds every value by the general path alone (exact.Value), so
    the tests can check the two paths against each other."""
    ints, E = common_scale((*P, *D, *C, r))
    p, d, cc, rr = ints[0:3], ints[3:6], ints[6:9], ints[9]
    f = [p[i] - cc[i] for i in range(3)]
    a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2]
    c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - rr * rr
    discrim = b * b - a * c
    solution = SphereSolution([], (discrim > 0) - (discrim < 0), a, b, discrim, E,
                              {"p": p, "d": d, "f": f, "r": rr})
    if discrim < 0:
        return solution
    branches = (0,) if discrim == 0 else (-1, 1)
    bracket = _sqrt_bracket(discrim) if with_points and discrim > 0 and fast else None
    quick_roots = _fast_roots(a, b, c, discrim, normalize, E) if discrim > 0 and fast \
        else (None, None)
    for s, quick in zip(branches, quick_roots):
        root = Root(0.0, (b, s, discrim, a), False)
        if quick is not None:
            t, nonneg = quick
        else:
            raw = root.raw
            nonneg = raw.sign() >= 0
            t = (Value([(-b, a), (s, discrim * a)], a, E) if normalize else raw).to_float()
        root.t, root.valid = t, nonneg and t < float("inf")
        if with_points:
            # X = P + D t_raw = (p a - d b + s d sqrt(discrim)) / a * 2**E, and
            # the normal (X - C)/r = (f a - d b + s d sqrt(discrim)) / (a r).
            root.point = tuple(_linear(p[i] * a - d[i] * b, s * d[i], bracket, a, E, discrim)
                               for i in range(3))
            root.normal = tuple(_linear(f[i] * a - d[i] * b, s * d[i], bracket, a * rr, 0, discrim)
                                for i in range(3))
        solution.roots.append(root)
    return solution


def _sqrt_bracket(discrim):
    """(k, S, S_hi): S <= sqrt(discrim) 2**k <= S_hi, S_hi - S <= 1, about 2**64 <= S."""
    k = max(0, 64 - discrim.bit_length() // 2)
    S = isqrt(discrim << 2 * k)
    return k, S, S + (S * S != discrim << 2 * k)


def _linear(alpha, beta, bracket, delta, shift, discrim):
    """(alpha + beta sqrt(discrim)) / delta * 2**shift, rounded once.

    The bracket gives the value within |beta| / (delta 2**k); if both ends
    round alike that is the answer, otherwise (a coordinate that nearly
    cancels to 0, or a rounding boundary inside) exact.Value decides.
    """
    if bracket is not None and beta:
        k, S, S_hi = bracket
        lo, hi = (alpha << k) + beta * S, (alpha << k) + beta * S_hi
        if lo > hi:
            lo, hi = hi, lo
        x = divide(lo, delta << k, shift)
        if x == divide(hi, delta << k, shift):
            return x
    return Value([(alpha, 1), (beta, discrim)], delta, shift).to_float()


def _fast_roots(a, b, c, discrim, normalize, E):
    """[(t, t >= 0) or None for the smaller and the larger root], without cancellation.

    q = -(b + sign(b) sqrt(discrim)) never cancels; the roots are q/a and c/q
    (Vieta), times sqrt(a) 2**E for the unit direction.  With
    S = isqrt(discrim 4**k), |q| 2**k lies in [|b| 2**k + S, |b| 2**k + S + 1]
    and sqrt(a) 2**k in [A, A + 1], A = isqrt(a 4**k), so each root lies in an
    interval whose ends are quotients of integers.  If both ends round to the
    same float, so does the root (rounding is monotone); otherwise that root is
    left to the general path (exact.Value), which settles ties exactly.  The
    signs are exact: q has the sign of -b (negative when b = 0), c/q that of c q.
    """
    k = max(0, 66 - max(abs(b).bit_length(), (discrim.bit_length() + 1) // 2))
    if normalize:
        k = max(k, 66 - (a.bit_length() + 1) // 2)
    S = isqrt(discrim << 2 * k)
    q_lo = (abs(b) << k) + S
    q_hi = q_lo + (S * S != discrim << 2 * k)
    q_sign = -1 if b >= 0 else 1
    c_abs = abs(c)
    if normalize:
        A = isqrt(a << 2 * k)
        A_hi = A + (A * A != a << 2 * k)
        big = _same(q_lo * A, a << 2 * k, q_hi * A_hi, a << 2 * k, E)
        small = _same(c_abs * A, q_hi, c_abs * A_hi, q_lo, E) if c else 0.0
    else:
        big = _same(q_lo, a << k, q_hi, a << k, 0)
        small = _same(c_abs << k, q_hi, c_abs << k, q_lo, 0) if c else 0.0
    s_small = q_sign * ((c > 0) - (c < 0))
    big = None if big is None else (q_sign * big + 0.0, q_sign > 0)
    small = None if small is None else (s_small * small + 0.0, s_small >= 0)
    # q/a is (-b - sqrt(discrim))/a, the smaller root, exactly when b >= 0.
    return [big, small] if b >= 0 else [small, big]


def _same(n_lo, d_lo, n_hi, d_hi, shift):
    """The float both n_lo/d_lo and n_hi/d_hi (times 2**shift) round to, or None."""
    lo = divide(n_lo, d_lo, shift)
    return lo if lo == divide(n_hi, d_hi, shift) else None


def sphere_roots(P, D, C, r, normalize):
    """(count, t1, t2) with the lab's conventions, exact and rounded once: the
    expected answer alone, without points, normals or tolerances (the soak
    mode and the benchmark's hot path).  The same arithmetic as solve_sphere."""
    ints, E = common_scale((*P, *D, *C, r))
    p0, p1, p2, d0, d1, d2, c0, c1, c2, rr = ints
    f0, f1, f2 = p0 - c0, p1 - c1, p2 - c2
    a = d0 * d0 + d1 * d1 + d2 * d2
    b = f0 * d0 + f1 * d1 + f2 * d2
    c = f0 * f0 + f1 * f1 + f2 * f2 - rr * rr
    discrim = b * b - a * c
    if discrim < 0:
        return 0, -1.0, -1.0
    if discrim == 0:
        raw = Value([(-b, 1)], a)
        found = [((Value([(-b, a)], a, E) if normalize else raw).to_float(), raw.sign() >= 0)]
    else:
        found = _fast_roots(a, b, c, discrim, normalize, E)
        for j, s in enumerate((-1, 1)):
            if found[j] is None:
                raw = Value([(-b, 1), (s, discrim)], a)
                t = (Value([(-b, a), (s, discrim * a)], a, E) if normalize else raw).to_float()
                found[j] = (t, raw.sign() >= 0)
    valid = [t for t, nonneg in found if nonneg and t < float("inf")]
    return len(valid), valid[0] if valid else -1.0, valid[1] if len(valid) > 1 else -1.0

# ---- the conditioning: each root's tolerance (tolerance.py's model) --------

def approx_unit(ints):
    """The unit vector along an integer vector, in floats (zero vector: zeros)."""
    big = max(abs(x) for x in ints).bit_length()
    if big == 0:
        return (0.0, 0.0, 0.0)
    v = [divide(x, 1, 60 - big) for x in ints]
    n = math.hypot(*v)
    return tuple(x / n for x in v)


class SphereConditioning:
    """The closed-form condition numbers of one sphere case.

    In the scene's units, with w = X - C = r n at the hit and D the direction
    as the implementation uses it (unit when normalize=True),

        dg/dt = 2 w.D,  dg/dP_i = 2 w_i,  dg/dC_i = -2 w_i,
        dg/dD_i = 2 t w_i,  dg/dr = -2 r,

    so kappa = r (sum_i |n_i| (|P_i| + |C_i| + |t D_i|) + r) / |w.D|.  Exactly,
    w.D = -+ sqrt(discrim) 2**(2E) for the raw direction and
    -+ sqrt(discrim / a) 2**E for the unit one, so r/|w.D| is formed from
    integers and stays finite right up to tangency.

    Lengths are kept in units of 2**eS (eS the exponent of the largest of
    |P_i|, |C_i| and r), so that no sum overflows or underflows binary64 at
    the edges of its range; within the normal range the scaling changes no
    bit of any bound.
    """

    def __init__(self, P, D, C, r, normalize, sol):
        self.r, self.normalize = r, normalize
        self.sol = sol
        a, b, E = sol.a, sol.b, sol.E
        self.length = length = scaled_length(D)
        self.Du = tuple(x / length for x in D) if normalize else tuple(D)
        self.Dhat = tuple(x / length for x in D)
        sc = sol.scaled
        f, d, rr = sc["f"], sc["d"], sc["r"]
        ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2]
        # l = f - (b/a) d: from the center to the line's closest point; a l as integers.
        la = [f[i] * a - b * d[i] for i in range(3)]
        self.lhat = approx_unit(la)
        h2a = a * ff - b * b                      # a h^2, h^2 = f.f - b^2 / a
        self.h_rel = Value([(1, h2a * a)], a * rr).to_float()                 # h / r
        self.gap_rel = _gap_rel(sol.discrim, a, rr, self.h_rel)                # (r - h) / r
        self.eS = eS = math.frexp(max(*map(abs, P), *map(abs, C), r))[1]
        self.rs = math.ldexp(r, -eS)
        self.fD = Value([(b, a)], a, E - eS).to_float()                       # f . Dhat, scaled
        self.PC = tuple(math.ldexp(abs(P[i]), -eS) + math.ldexp(abs(C[i]), -eS)
                        for i in range(3))                                    # scaled

    def half_width(self, root, Ku):
        """K u kappa of the root (unscaled; inf where it passes binary64's range)."""
        sol = self.sol
        if sol.discrim == 0:
            return math.inf
        t = abs(root.t)
        s = sum(abs(root.normal[i]) * (self.PC[i] + self._scaled_product(t, abs(self.Du[i])))
                for i in range(3)) + self.rs
        if self.normalize:
            ratio = Value([(sol.scaled["r"], sol.a * sol.discrim)], sol.discrim).to_float()
            return _ldexp(Ku * (ratio * s), self.eS)
        # r / |w.D| has the units of t / length: scaled by 2**eS it stays in range
        ratio = Value([(sol.scaled["r"], sol.discrim)], sol.discrim, self.eS - sol.E).to_float()
        return Ku * (ratio * s)

    def _scaled_product(self, t, x):
        """t x 2**-eS, the product formed first where it is finite (then exactly scaled)."""
        p = t * x
        return math.ldexp(p, -self.eS) if math.isfinite(p) else math.ldexp(t, -self.eS) * x

    def tangency_slack(self, Ku):
        """(near, delta): whether the count may flip at K u, and by how much
        r - h may move, h = |l| the impact parameter.

        Moving P_i, C_i by at most K u |P_i|, K u |C_i| moves l by the part of
        that change across the ray, at most sum_i (|P_i| + |C_i|) sqrt(1 - Dhat_i^2);
        moving D_i by K u |D_i| turns the ray by at most
        sum_i |Dhat_i| sqrt(1 - Dhat_i^2) radians about P, which moves the
        closest point by that times |t_c|.  (These bounds hold for every h,
        0 included, where h is not differentiable.)  The radius moves by K u r.
        """
        across = [math.sqrt(max(0.0, 1.0 - x * x)) for x in self.Dhat]
        cond = (self.rs + sum(self.PC[i] * across[i] for i in range(3))
                + abs(self.fD) * sum(abs(self.Dhat[i]) * across[i] for i in range(3)))
        delta = Ku * cond                                   # scaled by 2**-eS
        return abs(self.gap_rel) * self.rs <= delta, delta

    def widened_roots(self, Ku, delta):
        """An interval holding every root of every input within K u, near tangency.

        The roots are t_c -+ sqrt(r^2 - h^2), t_c = -f.Dhat the closest point.
        dt_c/df_i = -Dhat_i and dt_c/dD_i = -l_i/|D| bound t_c's move; the
        half-chord is at most sqrt((r + h + delta)(max(r - h, 0) + delta)).
        """
        r, h = self.rs, self.h_rel * self.rs                # scaled by 2**-eS, as delta
        chord = math.sqrt((r + h + delta) * (max(r - h, 0.0) + delta))
        tc = -self.fD
        cond_tc = (sum(abs(self.Dhat[i]) * self.PC[i] for i in range(3))
                   + h * sum(abs(self.lhat[i]) * abs(self.Dhat[i]) for i in range(3)))
        lo = _ldexp(tc - chord - Ku * cond_tc, self.eS)
        hi = _ldexp(tc + chord + Ku * cond_tc, self.eS)
        if not self.normalize:
            # t of the raw direction is t / |D|; |D| itself moves by K u |D|.
            lo, hi = lo / self.length, hi / self.length
            lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
        return lo, hi


def _ldexp(x, e):
    """x 2**e, +-inf past binary64's range."""
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.copysign(math.inf, x)


def _gap_rel(discrim, a, rr, h_rel):
    """(r - h) / r = (r^2 - h^2) / (r (r + h)), r^2 - h^2 = discrim / a."""
    return Value([(discrim, 1)], a * rr * rr).to_float() / (1.0 + h_rel)

# ---- the case --------------------------------------------------------------

def sphere_case(family, comment, P, D, normalize, C, r, flags=()):
    """The case dict (without its id) for Sphere(C, r).intersections(Ray(P, D, normalize))."""
    P, D, C, r = tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, C)), float(r)
    sol = solve_sphere(P, D, C, r, normalize)
    cond = SphereConditioning(P, D, C, r, normalize, sol)
    narrow = all(is_binary32(x) for x in (*P, *D, *C, r))
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        exact = sphere_exact(P, D, C, r, normalize, precision)
        zero = zero_root_certain_sphere(P, C, r, precision)
        results[precision.name] = _outcomes(sol, cond, precision, exact, zero)
    case_flags = [family, *flags]
    if not narrow:
        case_flags.append("binary64-range")
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    valid = sol.valid
    if len(valid) == 2 and valid[0].t == valid[1].t:
        valid = valid[:1]              # one point: one intersection (decision 1)
    return {
        "family": family,
        "flags": case_flags,
        "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "sphere": {"center": list(C), "radius": r}},
        "expected": {"count": len(valid), "t": [x.t for x in valid],
                     "points": [list(x.point) for x in valid],
                     "normals": [list(x.normal) for x in valid]},
        "results": results,
    }


def _outcomes(sol, cond, precision, exact_arithmetic=False, zero_certain=False):
    """The outcomes at one precision; with exact arithmetic (exactness.py) only the valid
    one; with c exactly 0 everywhere (`zero_certain`) the root at t = 0 always counts."""
    Ku = K * precision.u
    near, delta = cond.tangency_slack(Ku)
    if near:
        lo, hi = cond.widened_roots(Ku, delta)
        W = [lo - precision.ulp(lo), hi + precision.ulp(hi)]
        intervals = [W for _ in sol.roots]
    else:
        intervals = [widen(root.t, cond.half_width(root, Ku) + precision.ulp(root.t))
                     for root in sol.roots]
    exact = [(root.valid and root.t <= precision.max, iv) for root, iv in zip(sol.roots, intervals)]
    configurations = [((), intervals)]
    if near:
        configurations += [(("near-tangent",), roots) for roots in ([], [W], [W, W])]
    valid = [root.t for root, (ok, _) in zip(sol.roots, exact) if ok]
    merged = len(valid) == 2 and _rounded(valid[0], precision) == _rounded(valid[1], precision)
    outcomes = root_outcomes(exact, configurations, precision, merged, zero_certain)
    return exact_only(outcomes) if exact_arithmetic else outcomes


def _rounded(t, precision):
    """t at the precision graded (binary32 via binary64: a double rounding that can
    only matter within an ulp, where `close-roots` accepts both counts anyway)."""
    return to_binary32(t) if precision is BINARY32 else t


