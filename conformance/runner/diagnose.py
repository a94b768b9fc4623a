"""Which of spec/05's accuracy problems a sphere case's inputs provoke.

spec/05-sphere.md, 'Where the lab's formulas lose accuracy', names three
cancellations and a range problem; each is a property of the inputs alone,
so the report can say of a failing case which one it meets, and the C++
check (conformance/clients/cpp/predicted.py) can say whether the lab's
formulas fail only there.  Magnitudes are estimated in binary64 from the
JSON inputs; the thresholds are orders of magnitude, not tolerances.
"""
import math

from ..operations import spheres_of
from ..precision import BY_NAME

FACTOR = 5          # "far": a ratio of at least 5 (an amplification u*25 or more)

DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG = (
    "discriminant-cancels", "far-from-origin", "near-surface", "out-of-range")
TAGS = {DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG}


def _norm(v):
    return math.sqrt(math.fsum(x * x for x in v))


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
    """The set of problem tags (above) that a ray and a sphere (their JSON inputs) meet at `precision`."""
    try:
        P, D, C, r = ray["origin"], ray["direction"], sphere["center"], sphere["radius"]
        if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in (*P, *D, *C, r)):
            return set()
        if ray["normalize"]:
            D = [x / _norm(D) for x in D]
    except (KeyError, TypeError, ZeroDivisionError, OverflowError):
        return set()
    f = [p - c for p, c in zip(P, C)]
    L = _norm(f)
    found = set()
    if L >= FACTOR * r:                                    # problem 1: u (L/r)^2
        found.add(DISCRIMINANT)
    if max(_norm(P), _norm(C)) >= FACTOR * max(L, r):      # problem 2: c's terms ~ |P|^2
        found.add(FAR_FROM_ORIGIN)
    if abs(L - r) <= r / 1000:                             # problem 3: c ~ 0
        found.add(NEAR_SURFACE)
    smallest, largest = BY_NAME[precision].tiny, BY_NAME[precision].max   # the normal range
    try:
        a = math.fsum(x * x for x in D)
        b = 2 * abs(math.fsum(x * y for x, y in zip(P, D)) - math.fsum(x * y for x, y in zip(D, C)))
        terms = [a, b * b, 4 * a * L * L, L * L, r * r, math.fsum(x * x for x in P),
                 math.fsum(x * x for x in C)]
    except (OverflowError, ValueError):   # a product past binary64 (fsum refuses inf terms)
        terms = [math.inf]
    if any(t > largest or 0 < t < smallest for t in terms):   # problem 4: range
        found.add(RANGE_TAG)
    return found
