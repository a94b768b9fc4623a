"""Which of spec/05's accuracy problems a sphere case's inputs provoke (and spec/04's range
problem a plane case's).

spec/05-sphere.md, 'Where the lab's formulas lose accuracy', names three
cancellations and a range problem; each is a property of the inputs alone,
so the report can say of a failing case which one it meets, and the C++
check (conformance/variants/predicted.py) can say whether the lab's
formulas fail only there.  The terms are computed exactly (rationals) from
the JSON inputs, so that an estimate never overflows or underflows to 0
itself where the implementation's does; the thresholds are orders of
magnitude, not tolerances.
"""
import math
from fractions import Fraction

from ..operations import spheres_of
from ..precision import BY_NAME

FACTOR = 5          # "far": a ratio of at least 5 (an amplification u*25 or more)

DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG = (
    "discriminant-cancels", "far-from-origin", "near-surface", "out-of-range")
PLANE_RANGE = "plane-out-of-range"
TAGS = {DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG, PLANE_RANGE}


def _norm(v):
    """|v| in binary64 without overflow or underflow in the squares (scaled by the largest |x|)."""
    m = max(abs(x) for x in v)
    return m * math.sqrt(math.fsum((x / m) ** 2 for x in v)) if m else 0.0


def _dot(x, y):
    """x·y exactly (the inputs' binary64 values as rationals): no estimate here leaves the range."""
    return sum(Fraction(a) * Fraction(b) for a, b in zip(x, y))


def _finite(*xs):
    return all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in xs)


def _unit(ray):
    """The ray's direction as the implementation uses it: normalized if `normalize` says so."""
    D = ray["direction"]
    return [x / _norm(D) for x in D] if ray["normalize"] else list(D)


def _out_of_range(terms, precision):
    """Some term (an exact rational) is past the largest finite number or among the subnormals."""
    largest, smallest = Fraction(BY_NAME[precision].max), Fraction(BY_NAME[precision].tiny)
    return any(abs(t) > largest or 0 < abs(t) < smallest for t in terms)


def problems(case, precision):
    """The problem tags a sphere or scene case's inputs meet at `precision` (a scene: any of its spheres)."""
    found = set()
    try:
        for sphere in spheres_of(case.input):
            found |= sphere_problems(case.input["ray"], sphere, precision)
    except (KeyError, TypeError, AttributeError):
        return set()
    return found


def sphere_problems(ray, sphere, precision):
    """The set of problem tags (above) that a ray and a sphere (their JSON inputs) meet at `precision`.

    A range problem is the whole diagnosis when it is there: an overflow or
    an underflow to 0 loses every digit, whatever the cancellations would.
    """
    try:
        P, C, r = ray["origin"], sphere["center"], sphere["radius"]
        if not _finite(*P, *ray["direction"], *C, r) or not _norm(ray["direction"]):
            return set()
        D = _unit(ray)
    except (KeyError, TypeError):
        return set()
    f = [Fraction(p) - Fraction(c) for p, c in zip(P, C)]
    L2, r2 = sum(x * x for x in f), Fraction(r) ** 2
    PP, CC = _dot(P, P), _dot(C, C)
    a = _dot(D, D)
    b = 2 * (_dot(P, D) - _dot(D, C))
    # problem 4: a term of a, b, c or of the stable form's f·f, r² leaves the range
    if _out_of_range([a, b, b * b, 4 * a * L2, L2, r2, PP, CC, *f], precision):
        return {RANGE_TAG}
    found = set()
    if L2 >= FACTOR ** 2 * r2:                                   # problem 1: u (L/r)^2
        found.add(DISCRIMINANT)
    if max(PP, CC) >= FACTOR ** 2 * max(L2, r2):                 # problem 2: c's terms ~ |P|^2
        found.add(FAR_FROM_ORIGIN)
    near = Fraction(1, 1000)
    if (1 - near) ** 2 * r2 <= L2 <= (1 + near) ** 2 * r2:       # problem 3: c ~ 0, |L - r| <= r/1000
        found.add(NEAR_SURFACE)
    return found


def plane_problems(case, precision):
    """{PLANE_RANGE} if a plane case's D·N or P·N + d (or one of their products) overflows or
    is subnormal at `precision` — spec/04's reason for scaling D — else the empty set."""
    try:
        ray, plane = case.input["ray"], case.input["plane"]
        P, N, d = ray["origin"], plane["normal"], plane["distance"]
        if not _finite(*P, *ray["direction"], *N, d) or not _norm(ray["direction"]):
            return set()
        D = _unit(ray)
    except (KeyError, TypeError, AttributeError):
        return set()
    products = [Fraction(x) * Fraction(n) for x, n in zip([*D, *P], [*N, *N])]
    return {PLANE_RANGE} if _out_of_range([*products, _dot(D, N), _dot(P, N) + Fraction(d)],
                                          precision) else set()
