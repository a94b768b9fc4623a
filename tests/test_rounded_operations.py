"""The other operations that round once (spec/16): a plane's t,
point_at, the normals and the closest hit.

On the committed vectors the runner's strict grade is the measure: every binary32 case
passes at --max-ulps 0.5 (and a sample of the binary64 ones, where the answers must be the
expected bits).  The properties (hypothesis) aim at what a fast rung cannot see: a plane's t
and a point's coordinate placed on a rounding boundary or a tiny distance beside one (the
answer known by construction, ties to even included), rounded ties of hits that differ
exactly, and random inputs checked against a 300-digit evaluation (mpmath), not against the
module under test.
"""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from conformance.clients.python import rounds_once as client
from conformance.runner import session
from reference import NO_HIT, Plane, Sphere
from reference import rounded
from test_rounded import beside, near_midpoint

PRECISIONS = ("binary32", "binary64")
WIDTH = {"binary32": 32, "binary64": 64}
DTYPE = {"binary32": np.float32, "binary64": np.float64}


# -- the vectors -----------------------------------------------------------------

def test_every_binary32_case_passes_the_strict_grade(committed_suite, rounded_answers):
    """Every binary32 case of the other operations (tests/test_rounded.py grades the spheres')."""
    cases = [c for c in committed_suite.select("binary32") if c.id in rounded_answers]
    assert {c.file for c in cases} == {"plane", "point_at", "normal_at", "scene", "errors"}
    report = session.grade_text(committed_suite, cases, "binary32", "\n".join(rounded_answers.values()),
                            "the rounds-once reference", offline=True, max_ulps=0.5)
    assert report.ok and not report.problems, report.render()


def test_binary64_answers_are_the_expected_bits(committed_suite):
    """At binary64 a correctly rounded answer is `expected` itself: every eighth case of the
    other operations, graded at --max-ulps 0 (the exact rung answers them all)."""
    cases = [c for c in committed_suite.select("binary64") if c.file != "sphere"][::8]
    text = "\n".join(client.answer(c.line, "binary64") for c in cases)
    report = session.grade_text(committed_suite, cases, "binary64", text, "the rounds-once reference",
                            offline=True, max_ulps=0)
    assert report.ok and not report.problems, report.render()


# -- oracles -----------------------------------------------------------------------

def rounds_correctly(got, exact, precision):
    """`got` is within half an ulp of the many-digit `exact` (the oracle's own error, some
    1e-280 of it, allowed at an exact tie)."""
    if exact == 0:
        return got == 0
    ulp = float(np.spacing(DTYPE[precision](abs(float(exact)))))
    return abs(mpmath.mpf(got) - exact) <= mpmath.mpf(ulp) / 2 * (1 + mpmath.mpf(10) ** -280)


def floats(precision, low=-8.0, high=8.0):
    return st.floats(low, high, width=WIDTH[precision])


def vectors(precision, low=-8.0, high=8.0):
    return st.tuples(*(floats(precision, low, high) for _ in range(3)))


def fr(v):
    return [Fraction(x) for x in v]


def mpq(x):
    """The Fraction x at the working precision (exact sums and products stay Fractions: a
    300-digit sum of binary64 numbers could cancel away)."""
    return mpmath.mpf(x.numerator) / x.denominator


def quadratic(P, D, C, r):
    """(f, a, b, delta) in Fractions: f = P - C, a = D.D, b = f.D, delta = b^2 - a (f.f - r^2)."""
    f = [p - c for p, c in zip(fr(P), fr(C))]
    d = fr(D)
    a, b = sum(x * x for x in d), sum(x * y for x, y in zip(f, d))
    return f, a, b, b * b - a * (sum(x * x for x in f) - Fraction(r) ** 2)


# -- the plane's t -----------------------------------------------------------------

def plane_beside_midpoint(m, e, d, sigma, k, normalize):
    """(P, D, N, dist, t): a plane and a ray whose t is m 2**e + 2**(e-1) + sigma 2**(e-d)
    (times 2**k normalized), correctly rounded: P.N + d carries the offset in a product of
    its own (P_x the offset, N = (2**k, 0, 1)), and D = -2**k along z."""
    s = 2.0 ** k
    P = (sigma * math.ldexp(1, e - d), 0.0, s * math.ldexp(m, e))
    D, N, dist = (0.0, 0.0, -s), (s, 0.0, 1.0), s * math.ldexp(1, e - 1)
    return P, D, N, dist, beside(m, e, sigma, +1) * (s if normalize else 1.0)


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_a_planes_t_at_and_beside_midpoints_rounds_correctly(precision, data):
    m, e, d, sigma = data.draw(near_midpoint(precision))
    k, normalize = data.draw(st.integers(-3, 3)), data.draw(st.booleans())
    P, D, N, dist, want = plane_beside_midpoint(m, e, d, sigma, k, normalize)
    assert rounded.plane_intersection(P, D, N, dist, normalize, precision) == want
    # behind the origin, parallel, in the plane: no hit
    assert rounded.plane_intersection(P, (0.0, 0.0, -D[2]), N, dist, normalize, precision) == NO_HIT
    assert rounded.plane_intersection(P, (0.0, -D[2], 0.0), N, dist, normalize, precision) == NO_HIT


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_a_planes_t_rounds_correctly(precision, data):
    """Random rays and planes, near-parallel and near-origin ones among them."""
    P, D, N = (data.draw(vectors(precision)) for _ in range(3))
    dist, normalize = data.draw(floats(precision)), data.draw(st.booleans())
    if N == (0.0, 0.0, 0.0):
        return
    tilt = data.draw(st.sampled_from([None, 0.0, 2.0 ** -12, 2.0 ** -24, 2.0 ** -40]))
    if tilt is not None:        # D nearly in the plane, D.N cancelling: D's part along N, tilt N
        along = sum(x * y for x, y in zip(fr(D), fr(N))) / sum(x * x for x in fr(N)) - Fraction(tilt)
        try:
            with np.errstate(over="ignore"):
                D = tuple(float(DTYPE[precision](float(x - along * y))) for x, y in zip(fr(D), fr(N)))
        except OverflowError:
            return
    if D == (0.0, 0.0, 0.0):
        return
    got = rounded.plane_intersection(P, D, N, dist, normalize, precision)
    n = sum(p * q for p, q in zip(fr(P), fr(N))) + Fraction(dist)
    m = sum(p * q for p, q in zip(fr(D), fr(N)))
    if m == 0:
        assert got == NO_HIT
        return
    with mpmath.workdps(300):
        t = mpq(-n / m) * (mpmath.sqrt(mpq(sum(x * x for x in fr(D)))) if normalize else 1)
        with np.errstate(over="ignore"):
            past = not math.isfinite(float(DTYPE[precision](float(t))))
        if t < 0 or past:
            assert got == NO_HIT
        else:
            assert rounds_correctly(got, t, precision)


# -- a point on the ray ------------------------------------------------------------

def point_beside_midpoint(m, e, h, sigma, j, normalize):
    """(P, D, t, X): a ray and a t whose point's x is m 2**e + 2**(e-1) + sigma 2**(e-d),
    d = 2h + 1, correctly rounded in X: t D_x = +-(2**(e-1) - 2**(e-d)) as (2**h + 1) 2**j
    times (2**h - 1) 2**(e-d-j), from P_x = m 2**e or (m + 1) 2**e.  Normalized, D = (+-2**j,
    0, 0) and t carries the whole offset (h small enough for t to be a number)."""
    d = 2 * h + 1
    toward = -1.0 if sigma > 0 else 1.0       # from above toward the midpoint, or from below
    P = (math.ldexp(m + (sigma > 0), e), 1.5, -0.25)
    offset = math.ldexp(1, e - 1) - (math.ldexp(1, e - d) if sigma else 0.0)
    if normalize:
        t, D = offset, (toward * 2.0 ** j, 0.0, 0.0)
    elif sigma:
        t, D = math.ldexp(2 ** h + 1, j), (toward * math.ldexp(2 ** h - 1, e - d - j), 0.0, 0.0)
    else:
        t, D = 2.0 ** j, (toward * math.ldexp(1, e - 1 - j), 0.0, 0.0)
    return P, D, t, (beside(m, e, sigma, +1), 1.5, -0.25)


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_a_point_at_and_beside_midpoints_rounds_correctly(precision, data):
    p = 24 if precision == "binary32" else 53
    m = data.draw(st.integers(2 ** (p - 1) + 1, 2 ** p - 2))
    e, sigma, normalize = data.draw(st.integers(-20, 20)), data.draw(st.sampled_from([-1, 0, 1])), \
        data.draw(st.booleans())
    h = data.draw(st.integers(1, (p - 2) // 2 if normalize else p - 1))
    P, D, t, want = point_beside_midpoint(m, e, h, sigma, data.draw(st.integers(-3, 3)), normalize)
    assert rounded.point_at(P, D, t, normalize, precision) == want


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_a_point_rounds_correctly(precision, data):
    P, D = data.draw(vectors(precision)), data.draw(vectors(precision))
    t, normalize = data.draw(floats(precision, 0.0, 100.0)), data.draw(st.booleans())
    if D == (0.0, 0.0, 0.0):
        return
    X = rounded.point_at(P, D, t, normalize, precision)
    with mpmath.workdps(1200):      # P_i + t D_i/|D| may cancel to the least subnormal
        length = mpmath.sqrt(mpq(sum(x * x for x in fr(D)))) if normalize else 1
        for got, p, d in zip(X, fr(P), fr(D)):
            exact = mpq(p + Fraction(t) * d) if not normalize else mpq(p) + mpq(Fraction(t) * d) / length
            assert rounds_correctly(got, exact, precision)


def test_a_point_past_the_range_is_an_error():
    big = float(np.float32(3e38))
    with pytest.raises(ValueError, match="overflows binary32"):
        rounded.point_at((big, 0, 0), (1, 0, 0), big, True, "binary32")
    assert rounded.point_at((big, 0, 0), (1, 0, 0), big, True, "binary64") == (2 * big, 0, 0)


# -- the normals -----------------------------------------------------------------

@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_normals_round_correctly(precision, data):
    """normal_at for spheres (X - C at any magnitude, components that cancel) and planes;
    and the exact rung alone, which the fast one leaves only near a rounding boundary."""
    scale = 2.0 ** data.draw(st.integers(-120, 120))
    C, X = data.draw(vectors(precision)), data.draw(vectors(precision))
    C = tuple(float(DTYPE[precision](c * scale)) for c in C)
    X = tuple(float(DTYPE[precision](x * scale)) for x in X)
    if X == C:
        with pytest.raises(ValueError, match="center"):
            rounded.sphere_normal(C, X, precision)
        return
    w = [x - c for x, c in zip(fr(X), fr(C))]
    with mpmath.workdps(300):
        exact = [mpq(x) / mpmath.sqrt(mpq(sum(y * y for y in w))) for x in w]
        for n in (rounded.sphere_normal(C, X, precision),
                  rounded.normal_exact([Fraction(x) - Fraction(c) for x, c in zip(X, C)], precision)):
            assert all(rounds_correctly(a, b, precision) for a, b in zip(n, exact)), (n, exact)
        if X != (0.0, 0.0, 0.0):
            exact = [mpq(x) / mpmath.sqrt(mpq(sum(y * y for y in fr(X)))) for x in fr(X)]
            n = rounded.plane_normal(X, C, precision)          # N = X, at the point C
            assert all(rounds_correctly(a, b, precision) for a, b in zip(n, exact)), (n, exact)


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_a_spheres_normal_at_its_hit_rounds_correctly(precision, data):
    """The closest hit's normal, (P + D t - C)/r at the exact root, for rays near the
    surface's silhouette too (where the root's conditioning reaches the normal); the fast
    rung and the exact rung alone."""
    P = data.draw(vectors(precision))
    C, r = (5.0, data.draw(floats(precision, -1.0, 1.0)), 0.0), 1.0
    D = tuple(float(DTYPE[precision](c - p)) for c, p in zip((5.0, 0.0, 0.0), P))
    normalize = data.draw(st.booleans())
    if D == (0.0, 0.0, 0.0):
        return
    hit = rounded.closest_hit(P, D, [Sphere(C, r)], normalize, precision)
    f, a, b, delta = quadratic(P, D, C, r)
    with mpmath.workdps(1200):      # a component may cancel to binary64's least subnormal
        root = mpmath.sqrt(mpq(delta)) if delta >= 0 else None
        roots = [] if root is None else [s for s in (-1, 1) if mpq(-b) + s * root >= 0]
        if not roots:
            assert hit is None
            return
        # (P + D t - C)/r with t = (-b -+ sqrt(delta))/a: (a f - b D -+ D sqrt(delta)) / (a r)
        which, s = (0, roots[0]) if roots[0] < 0 else (1, roots[0])
        exact = [(mpq(a * x - b * y) + s * mpq(y) * root) / mpq(a * Fraction(r)) for x, y in zip(f, fr(D))]
        assert hit is not None and hit[0] == 0
        for n in (hit[2], rounded.hit_normal_exact(P, D, C, r, which, precision)):
            assert all(rounds_correctly(x, y, precision) for x, y in zip(n, exact)), (n, exact)


# -- the closest hit -----------------------------------------------------------------

def near_ties(T, choices):
    """(objects, exact t, normals): objects on the x axis hit from the origin at T + delta,
    one per (delta, x) of `choices` — a sphere of center T + x and radius x - delta, or, for
    x = 0 (delta = 0), the plane through T."""
    objects, exact, normals = [], [], []
    for delta, x in choices:
        if x == 0:
            objects.append(Plane(-T, (1.0, 0.0, 0.0)))
            normals.append((1.0, 0.0, 0.0))           # N/|N|, not turned toward the ray
        else:
            objects.append(Sphere((T + x, 0.0, 0.0), x - delta))
            normals.append((-1.0, 0.0, 0.0))
        exact.append(Fraction(T) + Fraction(delta))
    return objects, exact, normals


def tie_choices(T, pick):
    """`pick(options)` chooses one of: (delta, x) for near_ties, delta below half T's ulp."""
    ulp = float(np.spacing(np.float32(T)))
    delta = pick([0.0, ulp / 8, ulp / 64, -ulp / 8, -ulp / 64, ulp * 2.0 ** -20])
    return delta, (0.0 if delta == 0 and pick([True, False]) else ulp * 2.0 ** pick([0, 1, 2, 3]))


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_rounded_ties_are_settled_by_the_exact_t(data):
    """Objects hit at T + delta_j, T a binary32 number and every delta_j below half its ulp:
    every t rounds to T, and the winner is the smallest exact t, the first added among equal
    ones — not simply the first added."""
    T = math.ldexp(data.draw(st.integers(2 ** 23, 2 ** 24 - 16)), data.draw(st.integers(-22, -20)))
    pick = lambda options: data.draw(st.sampled_from(options))
    objects, exact, normals = near_ties(T, [tie_choices(T, pick) for _ in range(data.draw(st.integers(2, 4)))])
    length = 2.0 ** data.draw(st.integers(-2, 2))
    normalize = data.draw(st.booleans())
    winner = min(range(len(exact)), key=lambda i: (exact[i], i))
    for precision in PRECISIONS:
        index, t, normal = rounded.closest_hit((0, 0, 0), (length, 0, 0), objects, normalize, precision)
        assert index == winner
        want = exact[winner] / (1 if normalize else Fraction(length))
        assert t == (float(np.float32(float(want))) if precision == "binary32" else float(want))
        assert normal == normals[winner]


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_the_closest_hit_is_the_exact_one(precision, data):
    """Random scenes of spheres and planes: the index of the smallest exact first hit (by a
    300-digit evaluation), its t rounded once."""
    P, D = data.draw(vectors(precision)), data.draw(vectors(precision))
    normalize = data.draw(st.booleans())
    if D == (0.0, 0.0, 0.0):
        return
    objects = []
    for _ in range(data.draw(st.integers(1, 4))):
        if data.draw(st.booleans()):
            objects.append(Sphere(data.draw(vectors(precision)), data.draw(floats(precision, 0.5, 6.0))))
        else:
            N = data.draw(vectors(precision))
            if N != (0.0, 0.0, 0.0):
                objects.append(Plane(data.draw(floats(precision)), N))
    hit = rounded.closest_hit(P, D, objects, normalize, precision)
    with mpmath.workdps(300):
        length = mpmath.sqrt(mpq(sum(x * x for x in fr(D)))) if normalize else 1
        firsts = []
        for obj in objects:
            if isinstance(obj, Sphere):
                _, a, b, delta = quadratic(P, D, obj.center, obj.radius)
                roots = [] if delta < 0 else [(mpq(-b) + s * mpmath.sqrt(mpq(delta))) / mpq(a) for s in (-1, 1)]
            else:
                m = sum(x * y for x, y in zip(fr(D), fr(obj.normal)))
                n = sum(x * y for x, y in zip(fr(P), fr(obj.normal))) + Fraction(obj.distance)
                roots = [] if m == 0 else [mpq(-n / m)]
            firsts.append(next((t * length for t in roots if t >= 0), None))
        with np.errstate(over="ignore"):     # past the largest finite number: no hit (decision 10)
            hits = [(t, i) for i, t in enumerate(firsts)
                    if t is not None and math.isfinite(DTYPE[precision](float(t)))]
        if not hits:
            assert hit is None
            return
        t, index = min(hits)
        assert hit is not None and hit[0] == index and rounds_correctly(hit[1], t, precision)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match=r"distance = 0\.1 is not a binary32"):
        rounded.plane_intersection((0, 0, 0), (1, 0, 0), (1, 0, 0), 0.1, True, "binary32")
    with pytest.raises(ValueError, match="normal must not be the zero vector"):
        rounded.plane_intersection((0, 0, 0), (1, 0, 0), (0, 0, 0), 1)
    with pytest.raises(ValueError, match="t must be >= 0"):
        rounded.point_at((0, 0, 0), (1, 0, 0), -1.0)
    with pytest.raises(ValueError, match=r"point\[2\]"):
        rounded.plane_normal((0, 0, 1), (0, 0, math.nan))
    with pytest.raises(TypeError, match=r"objects\[0\]"):
        rounded.closest_hit((0, 0, 0), (1, 0, 0), ["sphere"])
    with pytest.raises(ValueError, match=r"radius = 0\.1 is not a binary32"):
        rounded.closest_hit((0, 0, 0), (1, 0, 0), [Sphere((3, 0, 0), 0.1)], True, "binary32")
