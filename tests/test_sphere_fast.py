"""The one-pass sphere case (conformance/generator/sphere_fast.py) is the part-by-part one, byte for byte.

`sphere_case(..., fast=False)` builds a case from its definitions alone —
solve_sphere and exact.Value for every expected value, SphereConditioning
for the tolerances, outcomes.root_outcomes for the outcomes and the
Fraction arithmetic of exactness.py for the `exact` and zero-root checks.
The fast path must give the same JSON text on every input: here on random
binary32 and binary64 scenes, on the shapes that take its less travelled
branches (rays near tangency, on either side, where the near-tangency
outcomes are built from a shape; roots exactly at 0; exact cases, where the
integer necessary conditions must not rule out a case the Fractions call
exact; far spheres whose roots merge at binary32; scenes scaled to the ends
of both ranges, where it hands the case back), and on the committed
vectors' own inputs (test_regeneration: `make check-vectors`).  Nothing
here measures time.
"""
import json
import math
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from conformance.generator import sphere_fast
from conformance.generator.exact import common_scale
from conformance.generator.exactness import sphere_exact, sphere_exact_possible
from conformance.generator.outcomes import root_outcomes
from conformance.generator.sphere import sphere_case
from conformance.precision import BINARY32, BINARY64, PRECISIONS, to_binary32

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"


def both(P, D, C, r, normalize):
    """The fast and the general case's JSON text, and whether the fast path took it."""
    args = ("fam", "comment", P, D, normalize, C, r)
    fast = json.dumps(sphere_case(*args))
    slow = json.dumps(sphere_case(*args, fast=False))
    took = sphere_fast.whole_case(tuple(map(float, P)), tuple(map(float, D)),
                                  tuple(map(float, C)), float(r), normalize) is not None
    return fast, slow, took


def same(P, D, C, r, normalize):
    fast, slow, took = both(P, D, C, r, normalize)
    assert fast == slow, (P, D, C, r, normalize)
    return took


def v32(v):
    return tuple(to_binary32(x) for x in v)


def unit(u):
    n = math.hypot(*u) or 1.0
    return tuple(x / n for x in u)


def add(x, y, s=1.0):
    return tuple(a + s * b for a, b in zip(x, y))


def perpendicular(u, w):
    """A unit vector perpendicular to the unit vector u (w: a hint)."""
    p = add(w, u, -sum(a * b for a, b in zip(w, u)))
    if math.hypot(*p) < 1e-6:
        p = add((1.0, 0.0, 0.0) if abs(u[0]) < 0.9 else (0.0, 1.0, 0.0), u,
                -(u[0] if abs(u[0]) < 0.9 else u[1]))
    return unit(p)


coordinate = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vector = st.tuples(coordinate, coordinate, coordinate)
direction = vector.filter(lambda d: math.hypot(*d) > 1e-3)
radius = st.floats(0.05, 10)
narrowing = st.sampled_from([v32, tuple])         # binary32 inputs, or binary64


@settings(max_examples=100, deadline=None, derandomize=True)
@given(vector, direction, vector, radius, st.booleans(), narrowing)
def test_random_scenes(P, D, C, r, normalize, rnd):
    same(rnd(P), rnd(D), rnd(C), rnd((r,))[0], normalize)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(vector, vector, vector, radius, st.integers(1, 15), st.sampled_from([-1, 1]),
       st.floats(3, 30), st.booleans(), narrowing, st.sampled_from([0, 0, -120, -60, 60, 100]))
def test_near_tangency(C, u, w, r, k, side, back, normalize, rnd, j):
    """Rays at impact parameter r (1 +- 10^-k), grazing or just missing: the count may flip;
    the scene scaled by 2^j, to the ends of binary32's range."""
    u = unit(u) if math.hypot(*u) > 1e-3 else (0.0, 0.0, 1.0)
    e = perpendicular(u, w)
    h = r * (1 + side * 10.0 ** -k)
    P = add(add(C, e, h), u, -back * r)
    s = 2.0 ** j
    P, D, C, r = [tuple(x * s for x in v) for v in (rnd(P), rnd(u), rnd(C))] + [rnd((r,))[0] * s]
    if any(D):
        same(P, D, C, r, normalize)


def test_the_off_tangency_bound_at_its_edge():
    """Off tangency at every precision is decided from bounds on f.Dhat and the across terms
    (sphere_fast, the conditioning); on either side of the edge where the count may flip
    at binary32 the fast path must decide as the general one: binary32 rays whose impact
    parameter is bisected to that edge, along diagonals, from origins near and far."""
    from conformance.generator.sphere_exact import solve_sphere
    from conformance.generator.sphere_tolerance import SphereConditioning
    from conformance.generator.tolerance import K
    for u, back in (((1.0, 1.0, 1.0), 4.0), ((1.0, -1.0, 1.0), 300.0), ((2.0, 1.0, -1.0), 3e4),
                    ((1.0, 1.0, 0.0), 50.0)):
        u = unit(u)
        e = perpendicular(u, (0.3, -0.5, 0.8))
        C, r = v32((0.5, -1.25, 2.0)), 1.0
        for normalize in (True, False):
            def ray(h):
                return v32(add(add(C, e, h), u, -back * r)), v32(u)

            def near(h):
                P, D = ray(h)
                sol = solve_sphere(P, D, C, r, normalize)
                return SphereConditioning(P, D, C, r, normalize, sol).tangency_slack(
                    K * BINARY32.u)[0]
            lo, hi = 0.5, 1.0                     # not near at h = r/2; near at h = r
            assert not near(lo) and near(hi)
            for _ in range(40):
                mid = (lo + hi) / 2
                lo, hi = (lo, mid) if near(mid) else (mid, hi)
            for h in (lo * (1 - 2.0 ** -20), lo, hi, hi * (1 + 2.0 ** -20)):
                same(*ray(h), C, r, normalize)


PYTHAGOREAN = ((3, 4, 0, 5), (1, 2, 2, 3), (2, 3, 6, 7), (0, 0, 1, 1), (2, 6, 9, 11))
small = st.integers(-8, 8)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.sampled_from(PYTHAGOREAN), st.tuples(small, small, small),
       st.tuples(small, small, small).filter(any), st.integers(-30, 30),
       st.permutations([0, 1, 2]), st.booleans())
def test_exact_and_zero_roots(pyth, C, D, j, axes, normalize):
    """The origin exactly on the surface (c = 0: the root at t = 0) or near it, small
    integers scaled by powers of two: cases the Fractions may find exact."""
    *n, r0 = pyth
    n = [n[i] for i in axes]
    s = 2.0 ** j
    C = tuple(x * s for x in C)
    P = tuple(C[i] + n[i] * s for i in range(3))
    D = tuple(float(x) for x in D)
    same(P, D, C, r0 * s, normalize)
    same(tuple(x + s for x in P), D, C, r0 * s, normalize)     # off the surface


@settings(max_examples=100, deadline=None, derandomize=True)
@given(vector, vector, radius, st.integers(-140, 140), st.integers(-1000, 1000),
       st.booleans(), st.booleans())
def test_scales(C, u, r, k32, k64, wide, normalize):
    """One scene scaled by 2^k exactly: to the ends of binary32's range, and of binary64's
    (where the fast path hands the case to the general one)."""
    u = unit(u) if math.hypot(*u) > 1e-3 else (1.0, 0.0, 0.0)
    P = add(C, u, -4 * r)
    D = add(add(C, (0.3 * r, -0.2 * r, 0.1 * r)), P, -1.0)
    if not wide:                                  # binary32 inputs, graded at binary32 too
        P, D, C, r = v32(P), v32(D), v32(C), to_binary32(r)
    s = 2.0 ** (k64 if wide else k32)
    scaled = [tuple(x * s for x in v) for v in (P, D, C)] + [r * s]
    if all(map(math.isfinite, (*scaled[0], *scaled[1], *scaled[2], scaled[3]))) \
            and scaled[3] > 0 and any(scaled[1]):
        same(*scaled, normalize)


def test_raw_direction_scales():
    """normalize=False with |D| = 2^j: roots in binary32's subnormal range (|D| huge) or past
    its largest number (|D| tiny), off tangency and near it (impact parameter r (1 +- 10^-k))."""
    for C, u, r in (((0.5, -2.0, 1.0), (0.6, 0.0, 0.8), 0.1), ((3.0, 1.0, -2.0), (1.0, 2.0, 2.0), 2.0),
                    ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), 0.375)):
        u = unit(u)
        e = perpendicular(u, (0.2, 0.7, -0.4))
        for j in (-140, -126, -100, 0, 100, 125, 127):
            for side, k in ((0, 0), (-1, 3), (1, 3), (-1, 7), (1, 7)):
                h = r * (1 + side * 10.0 ** -k) if side else 0.3 * r
                P = add(add(C, e, h), u, -5 * r)
                D = tuple(x * 2.0 ** j for x in v32(u))
                same(v32(P), D, v32(C), to_binary32(r), False)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(10, 62), st.floats(0, 0.99), st.integers(0, 2), st.booleans())
def test_far_spheres(k, off, axis, normalize):
    """A unit sphere 2^k away along an axis: its roots merge at binary32 (and at binary64
    past 2^53), one intersection (decision 1)."""
    C = tuple(2.0 ** k if i == axis else 0.0 for i in range(3))
    D = tuple(1.0 if i == axis else 0.0 for i in range(3))
    P = tuple(to_binary32(off) if i == (axis + 1) % 3 else 0.0 for i in range(3))
    same(P, D, C, 1.0, normalize)


def test_near_tangency_shapes():
    """Near tangency the outcomes are rebuilt from a shape met before (sphere_fast._near):
    each interval, precision, count of roots, validity, merge and zero-root certainty meets
    both a cold and a warm table of shapes, in both orders, and gives root_outcomes' list."""
    samples = [[-3.0, -1.0], [-1.0, 0.5], [-2.0, 7.0], [0.0, 2.0], [0.25, 4.0], [5.0, 1e39],
               [4e38, 5e38], [-1.0, 1e39], [1e300, math.inf], [2.0, 3.0], [-0.5, 0.0]]
    calls = [(W, n, ok, precision, merged, zero)
             for precision in (BINARY32, BINARY64) for n in (0, 1, 2)
             for ok in {0: [[]], 1: [[False], [True]], 2: [[False, False], [False, True],
                                                          [True, True]]}[n]
             for merged in ((False, True) if ok == [True, True] else (False,))
             for W in samples for zero in (False, True)]
    for order in (calls, calls[::-1]):
        sphere_fast._NEAR_SHAPES.clear()
        for W, n, ok, precision, merged, zero in order:
            configs = [((), [W] * n)] + [(("near-tangent",), [W] * j) for j in (0, 1, 2)]
            want = root_outcomes([(o, W) for o in ok], configs, precision, merged, zero)
            got, flags = sphere_fast._near(W[0], W[1], tuple(ok), precision, merged, zero)
            assert flags == {f for o in want for f in o.get("flags", ())}
            assert json.dumps(got) == json.dumps(want), (W, n, ok, precision.name, merged, zero)
    # and through the whole case: rays grazing the unit sphere from its surface (c = 0, the
    # root at t = 0 certain) and one binary32 ulp inside and outside it
    for eps in (2.0 ** -20, 2.0 ** -17):
        for P in ((0.0, 1.0, 0.0), (0.0, 1 - 2.0 ** -24, 0.0), (0.0, 1 + 2.0 ** -23, 0.0)):
            for D in ((1.0, -eps, 0.0), (1.0, eps, 0.0), (-3.0, -eps, 0.0)):
                for normalize in (True, False):
                    same(P, D, (0.0, 0.0, 0.0), 1.0, normalize)


def test_brackets_that_straddle_a_rounding_boundary(monkeypatch):
    """A hit point's z nearly cancels (the ray crosses z = 0 almost at the sphere, D_z with
    16 bits): its bracket straddles a rounding boundary and exact.Value decides, as in the
    general path; and a coordinate below half the smallest subnormal is +0, not -0."""
    rounded, Value = [], sphere_fast.Value
    monkeypatch.setattr(sphere_fast, "Value", type("Value", (Value,), {
        "to_float": lambda self: rounded.append(self) or Value.to_float(self)}))
    for z0, Dz in ((0.5, -0.39825439453125), (0.25, -0.199127197265625),
                   (0.75, -0.597381591796875),            # at the near root, and the far one
                   (0.5, -0.260284423828125), (-0.5, 0.260284423828125)):
        for axes in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):          # z as each coordinate
            P, D = (-7.0, 1.0, z0), (4.0, 1.0, Dz)
            for normalize in (True, False):
                same(tuple(P[i] for i in axes), tuple(D[i] for i in axes), (0.0, 0.0, 0.0),
                     3.0, normalize)
    assert len(rounded) >= 30
    for normalize in (True, False):          # (subnormal inputs: the general path)
        same((0.0, 0.0, 0.0), (1.0, -5e-324, 0.0), (0.3, 0.0, 0.0), 0.1, normalize)


def test_the_general_roundings_behind_each_bracket(monkeypatch):
    """Where a bracket straddles a rounding boundary (about one value in 2**60: the draws
    hardly show it) exact.Value decides: forced here for f.Dhat, h/r and r/|w.D| (every bracket
    of _quotient refused) and for each root (_root against the general path's t)."""
    import random
    from conformance.generator.draws import draw
    from conformance.generator.sphere_exact import solve_sphere
    rand = random.Random("scenery/test/sphere_fast/brackets")
    draws = [draw(rand)[1:] for _ in range(40)]
    monkeypatch.setattr(sphere_fast, "_quotient", lambda *args: None)
    for P, D, C, r, normalize in draws:
        same(P, D, C, r, normalize)
    monkeypatch.undo()
    for P, D, C, r, normalize in draws:
        sol = solve_sphere(P, D, C, r, normalize)
        if len(sol.roots) != 2:
            continue
        (p0, p1, p2, c0, c1, c2, rr), E = common_scale((*P, *C, r))   # P, C, r at 2**E
        (d0, d1, d2), Ed = common_scale(D)                               # D at its own
        f0, f1, f2 = p0 - c0, p1 - c1, p2 - c2
        a, b = d0 * d0 + d1 * d1 + d2 * d2, f0 * d0 + f1 * d1 + f2 * d2
        discrim = b * b - a * (f0 * f0 + f1 * f1 + f2 * f2 - rr * rr)
        for larger, root in ((False, sol.roots[0]), (True, sol.roots[1])):
            t = sphere_fast._root(b, discrim, a, E if normalize else E - Ed, normalize, larger)
            assert t == abs(root.t), (P, D, C, r, normalize, larger)


def test_roots_near_zero():
    """The origin just inside or outside the unit sphere, off tangency: a root a hair from
    t = 0 whose interval holds 0 (root-near-zero), or does not, at each precision."""
    for k in (8, 16, 20, 23, 30, 40, 52):
        for side in (1, -1):
            for D in ((0.6, -0.8, 0.0), (0.6, 0.8, 0.0), (0.0, -1.0, 0.0)):
                for normalize in (True, False):
                    assert same((0.0, 1 + side * 2.0 ** -k, 0.0), D, (0.0, 0.0, 0.0), 1.0,
                                normalize)


def test_near_outcomes_depend_on_the_interval_through_its_shape():
    """The claim _near rests on: with every configuration holding copies of one interval W,
    root_outcomes' list depends on W only through its status and whether it holds 0, and
    each outcome's t is copies of W clipped."""
    samples = [[-3.0, -1.0], [-1.0, 0.5], [-2.0, 7.0], [0.0, 2.0], [0.25, 4.0], [1.0, 1.0],
               [5.0, 1e39], [1e38, 1e39], [4e38, 5e38], [-1.0, 1e39], [1e300, math.inf],
               [2.0, 3.0], [-0.5, 0.0]]
    for precision in (BINARY32, BINARY64):
        top = precision.max
        for n in (0, 1, 2):
            for ok in ([], [False], [True], [False, False], [False, True], [True, True])[
                    (0, 1, 3)[n]:(1, 3, 6)[n]]:
                for merged in ((False, True) if ok == [True, True] else (False,)):
                    for zero in (False, True):
                        shapes = {}
                        for W in samples:
                            lo, hi = W
                            key = (lo >= 0 and hi <= top, hi < 0 or lo > top, lo < 0 <= hi)
                            configs = [((), [W] * n)] + [(("near-tangent",), [W] * j)
                                                         for j in (0, 1, 2)]
                            outs = root_outcomes([(o, W) for o in ok], configs, precision,
                                                 merged, zero)
                            clipped = [max(lo, 0.0), min(hi, top)]
                            assert all(o["t"] == [clipped] * o["count"] for o in outs)
                            shape = [(o["result"], o["count"], o.get("flags")) for o in outs]
                            assert shapes.setdefault(key, shape) == shape, (precision.name, W)


def test_most_draws_take_the_fast_path():
    """The comparisons above would pass vacuously if the fast path handed every case back."""
    import random
    from conformance.generator.draws import draw
    rand = random.Random("scenery/test/sphere_fast")
    took = 0
    for _ in range(200):
        kind, P, D, C, r, normalize = draw(rand)
        took += same(P, D, C, r, normalize)
    assert took >= 190


def test_the_exact_filter_never_rules_out_an_exact_case():
    """exactness.sphere_exact_possible is a necessary condition: every committed sphere case
    flagged exact passes it, and so does every exact case of small integers."""
    cases = json.loads((VECTORS / "sphere.json").read_text())["cases"]
    flagged = 0
    for case in cases:
        if not any(o[0].get("flags") == ["exact"] for o in case["results"].values()):
            continue
        flagged += 1
        i = case["input"]
        assert _possible(i["ray"]["origin"], i["ray"]["direction"], i["sphere"]["center"],
                         i["sphere"]["radius"], i["ray"]["normalize"]), case["id"]
    assert flagged > 100
    found = 0
    for P, D, C, r in (((0, 0, 0), (1, 0, 0), (3, 0, 0), 1), ((1, 2, 2), (0, 0, 4), (1, 2, 2), 3),
                       ((3, 4, 0), (-3, -4, 0), (0, 0, 0), 5), ((0, 0, 0), (2, 0, 0), (8, 1, 0), 1),
                       ((-4, 1, 0), (1, 0, 0), (0, 0, 0), 1), ((0, 0, 0), (1, 1, 0), (4, 0, 0), 1)):
        for normalize in (True, False):
            P_, D_, C_ = (tuple(map(float, v)) for v in (P, D, C))
            exact = any(sphere_exact(P_, D_, C_, float(r), normalize, p) for p in PRECISIONS)
            found += exact
            assert not exact or _possible(P_, D_, C_, r, normalize)
    assert found >= 5


def _possible(P, D, C, r, normalize):
    from conformance.generator.exact import common_scale
    ints, E = common_scale((*map(float, P), *map(float, D), *map(float, C), float(r)))
    p, d, c, rr = ints[0:3], ints[3:6], ints[6:9], ints[9]
    f = [p[i] - c[i] for i in range(3)]
    a = sum(x * x for x in d)
    b = sum(f[i] * d[i] for i in range(3))
    ff = sum(x * x for x in f)
    discrim = b * b - a * (ff - rr * rr)
    square = discrim >= 0 and math.isqrt(discrim) ** 2 == discrim
    return sphere_exact_possible(a, discrim, a * ff - b * b, normalize, square, p, c, rr)


# -- the helpers both paths call (tolerance.py; spec/13, "The bounds' arithmetic") --------

@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=3,
                max_size=3).filter(any))
def test_unit_direction_is_the_ldexp_scaling_it_replaces(D):
    """Where 2**-e is a normal number, unit_direction scales by a product; that is exactly
    math.ldexp's scaling (the form of the definition), so |D| and D/|D| keep every bit."""
    from conformance.generator.tolerance import unit_direction
    e = math.frexp(max(map(abs, D)))[1]
    try:
        length = math.ldexp(math.hypot(*[math.ldexp(x, -e) for x in D]), e)
    except OverflowError:
        return                                  # |D| itself past binary64's range
    assert unit_direction(*D) == (length, *(x / length for x in D))


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(-2 ** 1100, 2 ** 1100) | st.integers(-2 ** 70, 2 ** 70),
                min_size=3, max_size=3))
def test_approx_unit_is_the_scaled_rounding_it_replaces(ints):
    """approx_unit rounds each integer once without scaling where it stays below 2**1022:
    the same unit vector as scaling each to about 2**60 first (exact.divide) does."""
    from conformance.generator.exact import divide
    from conformance.generator.tolerance import approx_unit
    big = max(abs(x) for x in ints).bit_length()
    if big == 0:
        assert approx_unit(ints) == (0.0, 0.0, 0.0)
        return
    v = [divide(x, 1, 60 - big) for x in ints]
    n = math.hypot(*v)
    assert approx_unit(ints) == tuple(x / n for x in v)
