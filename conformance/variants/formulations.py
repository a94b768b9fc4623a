"""The must-pass table: correct formulations, each with its contract.

A formulation is a correct way to compute what the spec asks, other than the
reference's own: a whole function of the reference replaced (a
compiled.Replacement, compiled at binary32 and binary64 as the mutants are),
or another answer function altogether (the rounds-once reference).  Its
contract says what it claims: every case at both precisions but the
families it excuses, each with the reason (a formulation without the
reference's power-of-two scalings does not claim the families built to
leave the range).  On every claimed case it must pass, but for the cases it
records in `known_unfair`: cases the suite fails it on although it is
correct, a finding recorded with its explanation rather than hidden — the
check requires the failures to be exactly those, so the set can neither
grow nor shrink silently.  No formulation has one: the suite claims one
right answer only where every formulation's replay in exact rationals
(`exact_replay`, conformance/generator/exactness.py) is exact (spec/13,
"Cases with one right answer"), so a new formulation whose intermediates
differ gets a replay there, and a case it fails under such a claim is
mended in the generator, not listed here.  passing.json records, per formulation and
precision, the cases graded and its worst margin to the tolerance (written
by `python -m conformance.variants --record`, checked by
tests/test_variants.py).
"""
import functools
from typing import NamedTuple

from ..clients.python import rounds_once as rounds_once_client
from ..precision import NAMES
from .compiled import Replacement, build


class Contract(NamedTuple):
    """What a formulation claims: every case of `precisions` but the families in `excused`."""
    excused: dict = {}          # family -> why the formulation does not claim it
    precisions: tuple = NAMES

    def claims(self, case, precision):
        return precision in self.precisions and precision in case.results and case.group not in self.excused

    def describe(self):
        if not self.excused:
            return "every case"
        reasons = {}
        for family, why in self.excused.items():
            reasons.setdefault(why, []).append(family)
        return "every case but " + "; ".join(f"{', '.join(families)} ({why})"
                                             for why, families in reasons.items())


class Formulation(NamedTuple):
    name: str
    description: str
    answers: object             # precision -> (case line -> answer line)
    contract: Contract = Contract()
    known_unfair: dict = {}     # precision -> {family: numbers of the claimed cases it fails, though correct}
    unfair_because: str = ""    # why those cases fail it: the suite's claim that is not the spec's
    max_ulps: float = None      # graded with the strict grade's bound (--max-ulps), or not
    exact_replay: str = "stable"
    """Its replay in exact rationals among conformance/generator/exactness.SPHERE_FORMULATIONS: the
    suite claims one right answer only where every replay's intermediates are exact, so a
    formulation with intermediates of its own needs one (spec/13, "Cases with one right answer")."""

    def unfair(self, precision):
        """The ids of the claimed cases this formulation is known to fail at `precision` (a finding)."""
        return {f"{family}/{n:04d}" for family, numbers in self.known_unfair.get(precision, {}).items()
                for n in numbers}

    def answer(self, precision):
        """This formulation's answer function at `precision` (case line -> answer line)."""
        return self.answers(precision)


class Compiled(NamedTuple):
    """`answers` of the reference compiled for a precision with `replacement` made (None: the
    reference itself; a list: each of them), and with every a*b + c fused (`fused`, compiled.build)."""
    replacement: Replacement = None
    fused: bool = False

    def __call__(self, precision):
        return build(precision, self.replacement, fused=self.fused).answer


def rounds_once(precision):
    """`answers` of the rounds-once reference (reference/rounded.py) at `precision`."""
    return functools.partial(rounds_once_client.answer, precision=precision)


RANGE_FAMILIES = {
    family: "no range scalings: a family built to leave the range (spec/05's problem 4)"
    for family in ("sphere/direction-scale", "sphere/huge-radius", "sphere/tiny-radius",
                   "sphere/range-binary32", "sphere/range-binary64", "scene/range-binary64")}

SQRT_DOT_RANGE = {
    family: "v.v unscaled: a family where it overflows or underflows (spec/02's scaling)"
    for family in ("normal_at/magnitude", "normal_at/non-unit-plane", "point_at/zero-and-range",
                   "plane/range-binary32",
                   "plane/range-binary64", "plane/direction-scale")}


def one_right_answer(case, precision):
    """Which claim of one right answer grades `case` at `precision` (spec/13, 'Cases with one right
    answer'): "exact" (its valid outcome is flagged exact), "zero-root" (a root's interval starts at
    exactly 0 and no other outcome is acceptable: t = 0 must count), or None."""
    outcomes = case.results[precision]
    if "exact" in outcomes[0].get("flags", []):
        return "exact"
    if len(outcomes) == 1 and any(lo == 0.0 for lo, _ in outcomes[0].get("t", [])):
        return "zero-root"
    return None


ORIGIN_SHIFT = Replacement("sphere", "intersections_stable", '''
def intersections_stable(ray, C, r):
    """Mitsuba 3's sphere (src/shapes/sphere.cpp): the origin moved along the ray to the foot of
    the perpendicular from the center, then the quadratic there by the stable root formula; no
    range scalings."""
    P, D = ray.origin, ray.direction
    a = D.dot(D)
    shift = -(P - C).dot(D) / a
    o = (P + D * shift) - C
    b = 2 * o.dot(D)
    c = o.dot(o) - r * r
    discrim = b * b - 4 * a * c
    if discrim < 0:
        return lab_convention(())
    q = -0.5 * (b + math.copysign(math.sqrt(discrim), b))
    roots = (q / a,) if discrim == 0 else tuple(sorted((q / a, c / q)))
    return lab_convention(tuple(shift + t for t in roots))
''')

OBJECT_SPACE = Replacement("sphere", "intersections_stable", '''
def intersections_stable(ray, C, r):
    """The unit sphere in object space: o = (P - C)/r, d = D/r (t unchanged), then the
    reference's discriminant 4a(1 + |l|)(1 - |l|) and stable roots; divisions by r instead of
    power-of-two scalings."""
    o, d = (ray.origin - C) / r, ray.direction / r
    a = d.dot(d)
    b = 2 * o.dot(d)
    c = o.dot(o) - 1
    l = o - d * (b / (2 * a))
    l_len = math.sqrt(l.dot(l))
    discrim = 4 * a * (1 + l_len) * (1 - l_len)
    if discrim < 0:
        return lab_convention(())
    if discrim == 0:
        roots = (-b / (2 * a),)
    else:
        q = -0.5 * (b + math.copysign(math.sqrt(discrim), b))
        roots = tuple(sorted((q / a, c / q)))
    return lab_convention(roots)
''')

HALF_B_LAGRANGE = Replacement("sphere", "intersections_stable", '''
def significand_bits():
    """p of the arithmetic this module is compiled for (53; 24 when compiled for binary32)."""
    bits, u = 0, 1.0
    while 1.0 + u != 1.0:
        u, bits = u / 2, bits + 1
    return bits


SPLITTER = math.ldexp(1.0, (significand_bits() + 1) // 2) + 1   # Veltkamp's 2^ceil(p/2) + 1


def two_sum(x, y):
    """(s, e): s = fl(x + y) and s + e = x + y exactly (Knuth)."""
    s = x + y
    z = s - x
    return s, (x - (s - z)) + (y - z)


def two_product(x, y):
    """(p, e): p = fl(x * y) and p + e = x * y exactly, without a fused multiply-add (Dekker,
    Veltkamp's splitting), barring underflow."""
    p = x * y
    c, d = SPLITTER * x, SPLITTER * y
    xh, yh = c - (c - x), d - (d - y)
    xl, yl = x - xh, y - yh
    return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl


def dot2(xs, ys):
    """The dot product as accurate as in twice the precision (Ogita, Rump and Oishi's Dot2)."""
    s, c = 0.0, 0.0
    for x, y in zip(xs, ys):
        p, e = two_product(x, y)
        s, t = two_sum(s, p)
        c = c + (t + e)
    return s + c


def difference_of_products(w, x, y, z):
    """w*x - y*z to within about an ulp of the result: Kahan's algorithm, with Dekker's products
    in place of the fused multiply-add."""
    p, e = two_product(w, x)
    q, g = two_product(y, z)
    return (p - q) + (e - g)


def intersections_stable(ray, C, r):
    """The half-b quadratic a t^2 + 2 h t + c, h = f.D: its discriminant h^2 - ac by Lagrange's
    identity as a r^2 - |f x D|^2, each component of f x D by Kahan's difference of products and the
    sum by Dot2, all without a fused multiply-add; the reference's power-of-two scalings first."""
    P = ray.origin
    D, e = split_exponent(ray.direction)
    f, p = difference(P, C)
    s = exponent(f[0], f[1], f[2], math.ldexp(r, -p))
    f, r = scaled(f, -s), math.ldexp(r, -p - s)
    a = D.dot(D)
    h = f.dot(D)
    c = f.dot(f) - r * r
    w = [difference_of_products(f[1], D[2], f[2], D[1]),
         difference_of_products(f[2], D[0], f[0], D[2]),
         difference_of_products(f[0], D[1], f[1], D[0])]
    Dr = [x * r for x in D]
    discrim = dot2(Dr + w, Dr + [-x for x in w])
    if discrim < 0:
        return lab_convention(())
    if discrim == 0:
        roots = (-h / a,)
    else:
        q = -(h + math.copysign(math.sqrt(discrim), h))
        roots = tuple(sorted((q / a, c / q)))
    return lab_convention(tuple(unscale(t, e - s - p) for t in roots))
''')

FMA = '''from fractions import Fraction


def significand_bits():
    """p of the arithmetic this module is compiled for (53; 24 when compiled for binary32)."""
    bits, u = 0, 1.0
    while 1.0 + u != 1.0:
        u, bits = u / 2, bits + 1
    return bits


BITS = significand_bits()


def fma(x, y, z):
    """x*y + z rounded once to nearest-even at this module's precision, as a hardware fused
    multiply-add (math.fma is Python 3.13's): the exact value in rationals, then one rounding of
    its integer significand (barring underflow, which the contract's families do not reach)."""
    v = Fraction(x) * Fraction(y) + Fraction(z)
    if v == 0:
        return 0.0
    n, d = abs(v.numerator), v.denominator
    shift = BITS - 1 - (n.bit_length() - d.bit_length())
    q, rest = divmod(n << shift if shift >= 0 else n, d if shift >= 0 else d << -shift)
    while q >= 1 << BITS:           # the estimate was one too high: one bit fewer
        shift -= 1
        q, rest = divmod(n << shift if shift >= 0 else n, d if shift >= 0 else d << -shift)
    while q < 1 << (BITS - 1):      # one too low: one bit more
        shift += 1
        q, rest = divmod(n << shift if shift >= 0 else n, d if shift >= 0 else d << -shift)
    denominator = d if shift >= 0 else d << -shift
    if 2 * rest > denominator or (2 * rest == denominator and q % 2 == 1):
        q += 1
    return math.copysign(math.ldexp(q, -shift), v)
'''
"""A correctly rounded fused multiply-add for a Replacement's source, at the precision it is compiled for."""

HALF_B_FMA = Replacement("sphere", "intersections_stable", FMA + '''

def difference_of_products(w, x, y, z):
    """w*x - y*z to within about an ulp of the result: Kahan's algorithm with fused multiply-adds."""
    p = y * z
    return fma(w, x, -p) + fma(-y, z, p)


def intersections_stable(ray, C, r):
    """The half-b quadratic a t^2 + 2 h t + c, h = f.D, its discriminant h^2 - ac by Lagrange's
    identity as a r^2 - |f x D|^2: each component of f x D by Kahan's difference of products with
    fused multiply-adds, each sum of squares by a chain of them; the reference's scalings first."""
    P = ray.origin
    D, e = split_exponent(ray.direction)
    f, p = difference(P, C)
    s = exponent(f[0], f[1], f[2], math.ldexp(r, -p))
    f, r = scaled(f, -s), math.ldexp(r, -p - s)
    a = D.dot(D)
    h = f.dot(D)
    c = f.dot(f) - r * r
    w = [difference_of_products(f[1], D[2], f[2], D[1]),
         difference_of_products(f[2], D[0], f[0], D[2]),
         difference_of_products(f[0], D[1], f[1], D[0])]
    Dr = [x * r for x in D]
    discrim = fma(Dr[2], Dr[2], fma(Dr[1], Dr[1], Dr[0] * Dr[0])) \
        - fma(w[2], w[2], fma(w[1], w[1], w[0] * w[0]))
    if discrim < 0:
        return lab_convention(())
    if discrim == 0:
        roots = (-h / a,)
    else:
        q = -(h + math.copysign(math.sqrt(discrim), h))
        roots = tuple(sorted((q / a, c / q)))
    return lab_convention(tuple(unscale(t, e - s - p) for t in roots))
''')

RECIPROCAL_SQRT = Replacement("vector", "normalized", '''
def normalized(v, name):
    """v times a reciprocal square root, 1/sqrt(w.w), after the power-of-two scaling: a
    multiplication by one rounded reciprocal in place of three divisions."""
    if v == (0.0, 0.0, 0.0):
        raise ValueError(f"{name} must not be the zero vector")
    w, _ = split_exponent(v)
    return w * (1.0 / math.sqrt(w.dot(w)))
''')

SQRT_DOT = Replacement("vector", "normalized", '''
def normalized(v, name):
    """v / sqrt(v.v), as given: no scaling, no hypot."""
    if v == (0.0, 0.0, 0.0):
        raise ValueError(f"{name} must not be the zero vector")
    return v / math.sqrt(v.dot(v))
''')

PLANE_REVERSED = Replacement("plane", "scaled_dot", '''
def scaled_dot(u, v, extra=0.0):
    """The reference's scaled dot product with its terms summed in the reverse order: the
    extra term first, then the products from the last to the first."""
    terms = [math.frexp(extra)]
    for x, y in reversed(list(zip(u, v))):
        (mx, ex), (my, ey) = math.frexp(x), math.frexp(y)
        terms.append((mx * my, ex + ey))
    E = max((e for m, e in terms if m != 0), default=0)
    total = 0.0
    for m, e in terms:
        total += math.ldexp(m, e - E)
    return total, E
''')

PLANE_FMA = Replacement("plane", "scaled_dot", FMA + '''


def scaled_dot(u, v, extra=0.0):
    """The reference's scaled dot product by fused multiply-adds: the extra term scaled first,
    then total = fma(mx, my 2**(ex + ey - E), total) for each product, from frexp mantissas
    as the reference's, so that none overflows or underflows."""
    factors = []
    for x, y in zip(u, v):
        (mx, ex), (my, ey) = math.frexp(x), math.frexp(y)
        factors.append((mx, my, ex + ey))
    m_extra, e_extra = math.frexp(extra)
    exponents = [e for mx, my, e in factors if mx * my != 0] + ([e_extra] if m_extra != 0 else [])
    E = max(exponents, default=0)
    total = math.ldexp(m_extra, e_extra - E)
    for mx, my, e in factors:
        total = fma(mx, math.ldexp(my, e - E), total)
    return total, E
''')

FORMULATIONS = {f.name: f for f in [
    Formulation("reference-stable", "the reference as tangled: chapter 5's stable formulation, "
                "compiled for each precision", Compiled()),
    Formulation("rounds-once", "the rounds-once reference (reference/rounded.py, spec/15) through "
                "conformance/clients/python/rounds_once.py: every number the exact one rounded once, "
                "graded with the strict grade (--max-ulps 0.5)", rounds_once, max_ulps=0.5),
    Formulation("origin-shift", "Mitsuba 3's sphere: the origin moved to the foot of the "
                "perpendicular from the center, then b*b - 4ac and the stable roots",
                Compiled(ORIGIN_SHIFT), Contract(RANGE_FAMILIES), exact_replay="origin-shift"),
    Formulation("object-space", "the unit sphere in object space, o = (P - C)/r, d = D/r, with "
                "the reference's discriminant and roots", Compiled(OBJECT_SPACE), Contract(RANGE_FAMILIES),
                exact_replay="object-space"),
    Formulation("half-b-lagrange", "the half-b quadratic, its discriminant a r^2 - |f x D|^2 (Lagrange's "
                "identity) by Kahan's FMA-free difference of products and Dot2, after the reference's "
                "scalings", Compiled(HALF_B_LAGRANGE), exact_replay="half-b"),
    Formulation("half-b-fma", "the half-b quadratic, its discriminant a r^2 - |f x D|^2 (Lagrange's "
                "identity) by Kahan's difference of products and sums of squares with a correctly rounded "
                "fused multiply-add (emulated), after the reference's scalings",
                Compiled(HALF_B_FMA), exact_replay="half-b"),
    Formulation("reciprocal-sqrt", "every normalization (the direction, the normals) as w * (1/sqrt(w.w)) "
                "after the power-of-two scaling, in place of w / hypot(w)", Compiled(RECIPROCAL_SQRT)),
    Formulation("sqrt-dot", "every normalization (the direction, the normals) as v / sqrt(v.v), "
                "unscaled", Compiled(SQRT_DOT), Contract({**RANGE_FAMILIES, **SQRT_DOT_RANGE})),
    Formulation("origin-shift-rsqrt", "Mitsuba 3's sphere (origin-shift) with every normalization by a "
                "reciprocal square root (reciprocal-sqrt)", Compiled([ORIGIN_SHIFT, RECIPROCAL_SQRT]),
                Contract(RANGE_FAMILIES), exact_replay="origin-shift"),
    Formulation("object-space-sqrt-dot", "the unit sphere in object space (object-space) with every "
                "normalization as v / sqrt(v.v) (sqrt-dot)", Compiled([OBJECT_SPACE, SQRT_DOT]),
                Contract({**RANGE_FAMILIES, **SQRT_DOT_RANGE}), exact_replay="object-space"),
    Formulation("fma-contracted", "the reference with every a*b + c, a*b - c and c - a*b contracted to "
                "one correctly rounded fused multiply-add, as -ffp-contract=fast compiles it",
                Compiled(fused=True)),
    Formulation("plane-reversed", "the plane's scaled sums in the reverse order (d first)",
                Compiled(PLANE_REVERSED)),
    Formulation("plane-fma", "the plane's scaled sums by correctly rounded fused multiply-adds "
                "(emulated), d first", Compiled(PLANE_FMA)),
]}
