"""Which cases have exactly one right answer at a precision: the `exact` flag.

A case is *exact* at a precision when every intermediate of the lab's
formulas (spec/05 "The lab's quadratic", spec/04 "Intersection") and of the
stable formulation (spec/05 "A formulation that keeps its accuracy"),
evaluated in exact rationals, is a number of that precision (a square root
must be exact too).  Then every one of those computations, in any order of
its sums, gives the exact result with no rounding at all, so the outcome is
the exact one and no perturbation argument applies: the case gets no
acceptable outcome at that precision (spec/13 "Cases with one right
answer").  Each step below is one operation of those formulations; a sum is
checked in every order (every partial sum of every order is a subset sum).
These rationals are one of the exact computations kept apart on purpose
(spec/13, "The independent exact computations").

A narrower certainty settles one verdict: whether a root at t = 0 counts.
Where the quantity that decides it — the plane's P.N + d, the sphere's c in
the lab's form and in the stable one — is exactly 0 in every order of its
sums, every implementation computes the root as exactly 0 (c/q = 0; the
lab's -b + sqrt(b*b) = 0, since sqrt(fl(b*b)) = |b| in round-to-nearest),
and t = 0 is a hit (decision 2): no outcome may drop it
(`zero_root_certain_*`, spec/13 "Cases with one right answer").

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
