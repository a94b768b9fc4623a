"""Diagnoses: what caused a failure, from the inputs and from the answers as a whole.

From the inputs: whether the ray's own normalization D/√(D·D) leaves the
range (with normalize=1, D·D overflows or is subnormal at the precision: the
cause then is the ray, whatever the object), else which of spec/05's
accuracy problems a sphere case's inputs provoke (and spec/04's range
problem a plane case's).

From the answers as a whole: `Binary32` folds, answer by answer, whether
answers graded at binary64 are binary32 numbers (an implementation computing
in binary32 graded at the wrong precision).  A run-wide finding the report
says first is a `Diagnosis` (digits.py's fixed decimals is another).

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
from dataclasses import dataclass
from fractions import Fraction

from ..operations import measured_values, spheres_of
from ..precision import BY_NAME, is_binary32, to_binary32
from ..suite import FAIL, grade

FACTOR = 5          # "far": a ratio of at least 5 (an amplification u*25 or more)

DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG = (
    "discriminant-cancels", "far-from-origin", "near-surface", "out-of-range")
PLANE_RANGE = "plane-out-of-range"
TAGS = {DISCRIMINANT, FAR_FROM_ORIGIN, NEAR_SURFACE, RANGE_TAG, PLANE_RANGE}
"""What the inputs provoke in the formulas: hints to give only where the answers show no
pattern of their own (hints.for_counts)."""

RAY_RANGE, BINARY32, FIXED_DECIMALS = "ray-out-of-range", "binary32-answers", "fixed-decimals"
DIGITS = "digits"
DIAGNOSES = (BINARY32, FIXED_DECIMALS, RAY_RANGE, DIGITS)
"""The diagnoses, in the order they win: a failure one of them explains counts for that one
alone, and the report says each before any formula's hint.  Computing in binary32 explains
printing 9 digits; a fixed number of decimals explains more than the digit count does; a ray
whose normalization leaves the range fails whatever the object's formulas."""


@dataclass
class Diagnosis:
    """A finding about the whole run that explains failures: `tag` (one of DIAGNOSES),
    `message` the report's line, `explained` how many of the `failures` it explains."""
    tag: str
    message: str
    explained: int = 0
    failures: int = 0

    def as_dict(self):
        return {"tag": self.tag, "message": self.message, "explained": self.explained}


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


def ray_problems(case, precision):
    """{RAY_RANGE} if the case's ray has normalize=1 and D·D (exactly) is past the largest
    finite number or below the smallest normal one at `precision`: D/√(D·D) computed as
    written then overflows, or loses digits to underflow (spec/02 normalizes with a scaling
    that keeps it in range), and every answer built on it is wrong whatever the object."""
    try:
        ray = case.input["ray"]
        D = ray["direction"]
        if not ray["normalize"] or not _finite(*D):
            return set()
    except (KeyError, TypeError, AttributeError):
        return set()
    square = _dot(D, D)
    return {RAY_RANGE} if square and _out_of_range([square], precision) else set()


def input_problems(case, precision):
    """The problem tags a failing case's inputs meet at `precision`, for the hints: the ray's
    normalization out of range alone if it is, else the spheres' (problems) and a plane's
    range problem (plane_problems)."""
    return ray_problems(case, precision) or problems(case, precision) | plane_problems(case, precision)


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


def exact_tangent(case):
    """Whether a sphere case's ray is exactly tangent, ahead of its origin: the line is at
    distance exactly r from the center, |f × D|² = r² D·D with f = P − C (exact rationals;
    normalization does not move the line), and the tangent point is at t > 0 (f·D < 0)."""
    try:
        ray, sphere = case.input["ray"], case.input["sphere"]
        P, D, C, r = ray["origin"], ray["direction"], sphere["center"], sphere["radius"]
        if not _finite(*P, *D, *C, r):
            return False
    except (KeyError, TypeError, AttributeError):
        return False
    f = [Fraction(p) - Fraction(c) for p, c in zip(P, C)]
    d = [Fraction(x) for x in D]
    cross = [f[1] * d[2] - f[2] * d[1], f[2] * d[0] - f[0] * d[2], f[0] * d[1] - f[1] * d[0]]
    return (sum(x * x for x in cross) == Fraction(r) ** 2 * sum(x * x for x in d)
            and sum(a * b for a, b in zip(f, d)) < 0)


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


# -- from the answers as a whole ----------------------------------------------------

def binary32_number(x):
    """x is a binary32 number, or the binary32 number nearest it printed with %.9g (the
    digits binary32 needs): what an implementation computing in binary32 answers."""
    if not math.isfinite(x):
        return False
    if is_binary32(x):
        return True
    try:
        return float(f"{to_binary32(x):.9g}") == x
    except OverflowError:
        return False


def telling_binary32(case, answer, precision):
    """Whether `answer` looks computed in binary32, at binary64: None if nothing tells (another
    precision, or no answered number whose exact value, rounded to binary64, is no binary32
    number — a binary64 implementation answers such a value with a binary32 number about once
    in 2²⁹), else True if every such number answered is a binary32 number (binary32_number)."""
    if precision != "binary64":
        return None
    values = measured_values(case, answer)
    telling = [x for _, x, exact, _ in values or []
               if isinstance(exact, float) and math.isfinite(exact) and not is_binary32(exact)
               and isinstance(x, float) and x == x]
    if not telling:
        return None
    return all(binary32_number(x) for x in telling)


def binary32_explains(case, answer, precision, shaped):
    """Whether computing in binary32 explains a failure at binary64: its answer looks computed
    in binary32 (`shaped`, telling_binary32's), or is right at binary32 — one of the case's
    binary32 outcomes matches it (a count that flips near a tangent at binary32 has no number
    to tell by)."""
    if precision != "binary64":
        return False
    if shaped:
        return True
    outcomes = case.results.get("binary32")
    return bool(outcomes) and grade(answer, outcomes, case)[0] != FAIL


class Binary32:
    """The answers, folded one at a time: how many could tell binary32 from binary64
    (telling_binary32 not None) and how many of those are binary32 numbers."""
    LEAST = 2          # answers that must tell before the diagnosis is said
    SHARE = 0.9        # the share of them that must be binary32 numbers

    def __init__(self):
        self.telling = self.binary32 = 0

    def see(self, shaped):
        if shaped is not None:
            self.telling += 1
            self.binary32 += shaped

    def diagnosis(self):
        """The Diagnosis if the answers are binary32 numbers (its `explained` for the report
        to count), else None."""
        if self.binary32 < self.LEAST or self.binary32 < self.SHARE * self.telling:
            return None
        every = ("every answer is a binary32 number" if self.binary32 == self.telling else
                 f"{self.binary32} of the {self.telling} answers that could tell are binary32 numbers")
        return Diagnosis(BINARY32, f"{every} (of those whose exact value is no binary32 number): "
                                   f"did you mean --precision binary32?")
