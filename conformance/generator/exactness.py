"""Which cases have exactly one right answer at a precision: the `exact` flag.

One right answer is claimed only where every formulation of the catalogue
gives it: the lab's formulas (spec/05 "The lab's quadratic", spec/04
"Intersection"), the stable formulation (spec/05 "A formulation that keeps
its accuracy") and the correct formulations of the must-pass table
(conformance/variants/formulations.py) — Mitsuba 3's origin shift, the unit
sphere in object space, the half-b quadratic with its discriminant by
Lagrange's identity — each with the normalizations of the direction the
table has (hypot after a power-of-two scaling, sqrt(D.D), a reciprocal
square root).  A case is *exact* at a precision when every intermediate of
every one of them, evaluated in exact rationals, is a number of that
precision (a square root must be exact too).  Then each of those
computations, in any order of its sums and with or without fused
multiply-adds (a fused result is the exact one rounded once: exact where the
unfused steps are), gives the exact result with no rounding at all, so the
outcome is the exact one and no perturbation argument applies: the case gets
no acceptable outcome at that precision (spec/13 "Cases with one right
answer").  Each step below is one operation of those formulations; a sum is
checked in every order (every partial sum of every order is a subset sum).
These rationals are one of the exact computations kept apart on purpose
(spec/13, "The independent exact computations").

A narrower certainty settles one verdict: whether a root at t = 0 counts.
Where every formulation of the catalogue computes that root as exactly 0 —
the lab's and the stable (and half-b) c, and the object-space o.o - 1, are
exactly 0 in every order of their sums (then c/q = 0, and the lab's
-b + sqrt(b*b) = 0, since sqrt(fl(b*b)) = |b| in round-to-nearest), and the
origin shift's t = shift + t' is exactly 0 because each of its steps is exact
— and the plane's P.N + d is exactly 0, t = 0 is a hit (decision 2): no
outcome may drop it (`zero_root_certain_*`, spec/13 "Cases with one right
answer").  Elsewhere a root at exactly 0 is `root-near-zero`: a correct
formulation may compute it as a rounding error of either sign.

Nothing is hand-labelled: `sphere_exact` and `plane_exact` decide from the
inputs.  Standard library only (fractions).
"""
from fractions import Fraction
from math import frexp, isqrt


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
        """v / |v|, as given (D.D, sqrt, divide) and scaled first (spec/02), and by a
        reciprocal square root, v * (1 / |v|), in both."""
        length = self.sqrt(self.dot(v, v))
        out = [self.div(x, length) for x in v]
        inverse = self.div(1, length)
        for x in v:
            self.mul(x, inverse)
        w = self.scale2(v, -_exponent(v))
        wl = self.sqrt(self.dot(w, w))
        inverse = self.div(1, wl)
        for x in w:
            self.div(x, wl)
            self.mul(x, inverse)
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
    """True if every intermediate of every sphere formulation of the catalogue
    (SPHERE_FORMULATIONS) is exact at `precision`."""
    if not _roots_rational(P, D, C, r, normalize):
        return False
    arith = Arithmetic(precision)

    def compute():
        P_, C_ = [arith.check(x) for x in P], [arith.check(x) for x in C]
        D_ = direction(arith, D, normalize)
        r_ = arith.check(r)
        for formulation in SPHERE_FORMULATIONS.values():
            formulation(arith, P_, D_, C_, r_)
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
    """The lab's quadratic (spec/05): b*b - 4ac and (-b -+ sqrt)/2a."""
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
    """The stable formulation (spec/05): scalings, 4a(r + |l|)(r - |l|), q/a and c/q."""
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


def _origin_shift_sphere(A, P, D, C, r):
    """Mitsuba 3's sphere: the origin moved to the foot of the perpendicular, t = shift + t',
    b*b - 4ac and the stable roots there, no scalings.  Its roots."""
    a = A.dot(D, D)
    f = [A.sub(p, c) for p, c in zip(P, C)]
    shift = A.div(-A.dot(f, D), a)
    o = [A.sub(A.add(P[i], A.mul(D[i], shift)), C[i]) for i in range(3)]
    b = A.mul(2, A.dot(o, D))
    c = A.total([*(A.mul(x, x) for x in o), -A.mul(r, r)])
    discrim = A.sub(A.mul(b, b), A.mul(A.mul(4, a), c))
    if discrim < 0:
        return []
    root = A.sqrt(discrim)
    q = A.mul(Fraction(-1, 2), A.add(b, root if b >= 0 else -root))
    taus = [A.div(q, a)] if discrim == 0 else [A.div(q, a), A.div(c, q)]
    return [A.add(shift, t) for t in taus]


def _object_space_c(A, P, C, r):
    """The unit sphere in object space: o = (P - C)/r and its c = o.o - 1, every order."""
    o = [A.div(A.sub(p, c), r) for p, c in zip(P, C)]
    return o, A.total([*(A.mul(x, x) for x in o), -1])


def _object_space_sphere(A, P, D, C, r):
    """The unit sphere in object space: o = (P - C)/r, d = D/r, then the stable
    discriminant 4a(1 + |l|)(1 - |l|) and roots."""
    o, c = _object_space_c(A, P, C, r)
    d = [A.div(x, r) for x in D]
    a = A.dot(d, d)
    b = A.mul(2, A.dot(o, d))
    k = A.div(b, A.mul(2, a))
    l = [A.sub(o[i], A.mul(d[i], k)) for i in range(3)]
    l_len = A.sqrt(A.dot(l, l))
    discrim = A.mul(A.mul(A.mul(4, a), A.add(1, l_len)), A.sub(1, l_len))
    if discrim < 0:
        return
    if discrim == 0:
        A.div(-b, A.mul(2, a))
        return
    root = A.sqrt(discrim)
    q = A.mul(Fraction(-1, 2), A.add(b, root if b >= 0 else -root))
    A.div(q, a)
    A.div(c, q)


def _half_b_sphere(A, P, D, C, r):
    """The half-b quadratic a t^2 + 2 h t + c after the stable scalings, its discriminant
    h^2 - ac both directly and by Lagrange's identity a r^2 - |f x D|^2 (each component of
    f x D a difference of two products, the six squares summed in every order), the roots
    q/a and c/q, q = -(h +- sqrt)."""
    e = _exponent(D)
    D = A.scale2(D, -e)
    f, r, s = _stable_f_r(A, P, C, r)
    a = A.dot(D, D)
    h = A.dot(f, D)
    c = A.total([*(A.mul(x, x) for x in f), -A.mul(r, r)])
    A.sub(A.mul(h, h), A.mul(a, c))
    w = [A.sub(A.mul(f[i], D[j]), A.mul(f[j], D[i])) for i, j in ((1, 2), (2, 0), (0, 1))]
    Dr = [A.mul(x, r) for x in D]
    discrim = A.total([*(A.mul(x, x) for x in Dr), *(-A.mul(x, x) for x in w)])
    if discrim < 0:
        return
    if discrim == 0:
        taus = [A.div(-h, a)]
    else:
        root = A.sqrt(discrim)
        q = -A.add(h, root if h >= 0 else -root)
        taus = [A.div(q, a), A.div(c, q)]
    for tau in taus:
        A.scale2([tau], s - e)


SPHERE_FORMULATIONS = {
    "lab": _lab_sphere,
    "stable": _stable_sphere,
    "origin-shift": _origin_shift_sphere,
    "object-space": _object_space_sphere,
    "half-b": _half_b_sphere,
}
"""The catalogue's sphere formulations, replayed in exact rationals: a case is exact only where
each is (spec/13, "Cases with one right answer"; conformance/variants/formulations.py)."""


def plane_exact(P, D, N, d, normalize, precision):
    """True if P.N, P.N + d, D.N and their quotient (and D/|D|) are exact at `precision`."""
    arith = Arithmetic(precision)

    def compute():
        P_, N_ = [arith.check(x) for x in P], [arith.check(x) for x in N]
        D_ = direction(arith, D, normalize)
        n = arith.total([*(arith.mul(p, x) for p, x in zip(P_, N_)), arith.check(d)])
        m = arith.dot(D_, N_)
        if m != 0:
            arith.div(-n, m)
    return _exact(compute)


def _zero(compute):
    try:
        return compute() == 0
    except Inexact:
        return False


def zero_root_certain_sphere(P, D, C, r, normalize, precision):
    """True if every sphere formulation of the catalogue computes the root at t = 0 as
    exactly 0 at `precision`: c exactly 0 in the lab's form, the stable (and half-b) one and
    object space's o.o - 1, every sum in every order, and the origin shift's shift + t'
    exactly 0, each of its steps exact (with the direction as used exact).  Then the root
    counts, everywhere."""
    A = Arithmetic(precision)
    # c's exact value first: it is rarely 0, and then nothing need be checked
    if sum((Fraction(p) - Fraction(c)) ** 2 for p, c in zip(P, C)) != Fraction(r) ** 2:
        return False

    def c_all():
        P_, C_, r_ = [A.check(x) for x in P], [A.check(x) for x in C], A.check(r)
        f, rs, _ = _stable_f_r(A, P_, C_, r_)
        stable = A.total([*(A.mul(x, x) for x in f), -A.mul(rs, rs)])
        _, object_space = _object_space_c(A, P_, C_, r_)
        shifted = _origin_shift_sphere(A, P_, direction(A, D, normalize), C_, r_)
        if 0 not in shifted:
            return 1
        return abs(_lab_c(A, P_, C_, r_)) + abs(stable) + abs(object_space)
    return _zero(c_all)


def zero_root_certain_plane(P, N, d, precision):
    """True if P.N + d is exactly 0 at `precision`, its four terms summed in every order:
    t = -0/(D.N) is 0, and counts, wherever the ray is not parallel."""
    if sum(Fraction(p) * Fraction(x) for p, x in zip(P, N)) + Fraction(d) != 0:
        return False                    # P.N + d is rarely exactly 0: nothing to check then
    A = Arithmetic(precision)
    return _zero(lambda: A.total([*(A.mul(A.check(p), A.check(x)) for p, x in zip(P, N)),
                                  A.check(d)]))


def sphere_exact_possible(a, discrim, h2a, normalize, discrim_square, p, c, rr):
    """False where sphere_exact is False at every precision, from the sphere's integers.

    With the inputs as integers at a common exponent 2**E (sphere_exact.solve_sphere: p, c
    and rr the origin's, the center's and the radius's), a = D.D, b = f.D,
    discrim = b^2 - a c, h2a = a f.f - b^2, and `discrim_square` whether discrim is
    a perfect square.  Each test is necessary:

    * normalize: the length sqrt(D.D) is computed, D.D = a 2**(2E), a dyadic
      square exactly when the integer a is a square;
    * the lab's sqrt(b^2 - 4ac) (and the stable one) is computed when discrim >= 0:
      it is 2 sqrt(discrim) times a power of two (raw direction) or times
      2**E / sqrt(a) (unit direction, a a square), rational only if discrim is a
      square (_roots_rational's test, in integers);
    * the stable formulation always takes |l| = sqrt(l.l), l = f - D (f.D)/(D.D) the
      line's closest point to C, for either direction: l.l = 2**(2E - 2s) h2a / a
      (s the joint scaling of f and r), the square of a rational only if h2a a is a
      perfect square;
    * the lab's c (_lab_c): every product and every partial sum of P.P, C.C, P.C,
      r r and of their total must be a number of the precision, so at least of 53
      bits (a binary32 number is a binary64 one).

    Random inputs fail one of the first three, in a few integer operations: then
    no Fraction is made.
    """
    if discrim > 0 and not discrim_square:
        return False
    if normalize and isqrt(a) ** 2 != a:
        return False
    ah = a * h2a
    if isqrt(ah) ** 2 != ah:
        return False
    PP, CC, PC = (_sum_fits([x * y for x, y in zip(u, v)]) for u, v in ((p, p), (c, c), (p, c)))
    return None not in (PP, CC, PC) and _sum_fits([PP, CC, -2 * PC, -rr * rr]) is not None


def _fits(n):
    """Whether the integer n (times any power of two) has at most 53 significant bits."""
    return not n or (n >> ((n & -n).bit_length() - 1)).bit_length() <= 53


def _sum_fits(terms):
    """The sum of the integers `terms` if each term and every partial sum of every order
    (every subset sum) has at most 53 significant bits, else None."""
    for subset in range(1, 1 << len(terms)):
        if not _fits(sum(t for i, t in enumerate(terms) if subset >> i & 1)):
            return None
    return sum(terms)
