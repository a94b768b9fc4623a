"""The expected values re-derived independently: mpmath, high precision, its own rounding.

Nothing here uses the generator's integer arithmetic or its rounding: the
inputs are read from the JSON, the equations are evaluated with mpmath at a
precision wide enough to hold every product of the inputs exactly (at least
256 bits), and the result is rounded to binary64 by mpmath's nint (ties to
even) on the scaled value, subnormals and overflow included: one of the
exact computations kept apart on purpose (spec/13, "The independent exact
computations").
"""
import json
import math
import random
from pathlib import Path

import mpmath
import pytest

from conformance.generator.exact import Value
from conformance.generator.sphere_exact import solve_sphere

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
SAMPLE = 3000          # per file for sphere and plane; all point_at cases


def round64(x):
    """The binary64 nearest to the mpf x, ties to even, by mpmath alone."""
    if x == 0:
        return 0.0
    _, e = mpmath.frexp(x)                       # |x| = m 2^e, 1/2 <= m < 1
    q = max(int(e) - 53, -1074)
    n = int(mpmath.nint(mpmath.ldexp(x, -q)))
    if abs(n) >= 2 ** 53 and q >= 1024 - 53:
        return math.inf if n > 0 else -math.inf
    try:
        return math.ldexp(n, q)
    except OverflowError:
        return math.inf if n > 0 else -math.inf


def precision_for(values):
    """Bits that hold every sum of products of up to four of these values exactly."""
    exps = [math.frexp(v)[1] for v in values if v]
    spread = max(exps) - min(exps) if exps else 0
    return max(256, 4 * spread + 4 * 53 + 128)


def mp(v):
    return mpmath.mpf(v)


def sample(name, k):
    """k random cases of the file, and every case of its range families (the edges of
    binary64, where scaling mistakes would show)."""
    cases = json.loads((VECTORS / f"{name}.json").read_text())["cases"]
    if len(cases) <= k:
        return cases
    edges = [c for c in cases if c["family"].startswith("range-")]
    return random.Random(f"exact/{name}").sample(cases, k) + edges


# Each value is formed as (numerator) / (denominator) with one division last:
# the numerators are sums of exact products, and of square roots that mpmath
# computes exactly when they are rational, so a value that is exactly zero,
# or exactly halfway between two floats, is computed as exactly that.

def sphere_expected(case):
    i = case["input"]
    P, D, C = i["ray"]["origin"], i["ray"]["direction"], i["sphere"]["center"]
    r, normalize = i["sphere"]["radius"], i["ray"]["normalize"]
    with mpmath.workprec(2 * precision_for(P + D + C + [r])):
        P, D, C, r = [mp(x) for x in P], [mp(x) for x in D], [mp(x) for x in C], mp(r)
        f = [P[k] - C[k] for k in range(3)]
        a = sum(d * d for d in D)
        b = sum(f[k] * D[k] for k in range(3))
        c = sum(x * x for x in f) - r * r
        disc = b * b - a * c                     # exact at this precision
        out = {"count": 0, "t": [], "points": [], "normals": []}
        if disc < 0:
            return out
        root = mpmath.sqrt(disc)
        for s in ((0,) if disc == 0 else (-1, 1)):
            num = -b + s * root                  # t_raw = num / a
            tn = num * mpmath.sqrt(a) / a if normalize else num / a
            if num < 0 or math.isinf(round64(tn)):
                continue
            out["count"] += 1
            out["t"].append(round64(tn))
            out["points"].append([round64((P[k] * a + D[k] * num) / a) for k in range(3)])
            out["normals"].append([round64((f[k] * a + D[k] * num) / (a * r)) for k in range(3)])
        if out["count"] == 2 and out["t"][0] == out["t"][1]:
            # Two roots that round to the same t name one point (decision 1).
            out = {"count": 1, **{k: v[:1] for k, v in out.items() if k != "count"}}
        return out


def plane_expected(case):
    i = case["input"]
    P, D, N, d = i["ray"]["origin"], i["ray"]["direction"], i["plane"]["normal"], i["plane"]["distance"]
    normalize = i["ray"]["normalize"]
    with mpmath.workprec(2 * precision_for(P + D + N + [d])):
        P, D, N, d = [mp(x) for x in P], [mp(x) for x in D], [mp(x) for x in N], mp(d)
        m = sum(D[k] * N[k] for k in range(3))
        n = sum(P[k] * N[k] for k in range(3)) + d            # t_raw = -n / m
        nn = sum(x * x for x in N)
        miss = {"count": 0, "t": [], "points": [], "normals": []}
        if m == 0 or -n / m < 0:
            return miss
        tn = -n * mpmath.sqrt(sum(x * x for x in D)) / m if normalize else -n / m
        if math.isinf(round64(tn)):
            return miss
        return {"count": 1, "t": [round64(tn)],
                "points": [[round64((P[k] * m - D[k] * n) / m) for k in range(3)]],
                "normals": [[round64(x * mpmath.sqrt(nn) / nn) for x in N]]}


def point_expected(case):
    i = case["input"]
    P, D, t = i["ray"]["origin"], i["ray"]["direction"], i["t"]
    with mpmath.workprec(2 * precision_for(P + D + [t])):
        P, D, t = [mp(x) for x in P], [mp(x) for x in D], mp(t)
        if not i["ray"]["normalize"]:
            return {"point": [round64(P[k] + D[k] * t) for k in range(3)]}
        a = sum(x * x for x in D)
        return {"point": [round64((P[k] * a + D[k] * t * mpmath.sqrt(a)) / a) for k in range(3)]}


def normal_expected(case):
    i = case["input"]
    obj, X = i["object"], i["point"]
    if "plane" in obj:
        N = obj["plane"]["normal"]
        with mpmath.workprec(2 * precision_for(N)):
            N = [mp(x) for x in N]
            nn = sum(x * x for x in N)
            return {"normal": [round64(x * mpmath.sqrt(nn) / nn) for x in N]}
    C = obj["sphere"]["center"]
    with mpmath.workprec(2 * precision_for(X + C)):
        w = [mp(X[k]) - mp(C[k]) for k in range(3)]
        ww = sum(x * x for x in w)
        if ww == 0:
            return {"error": "invalid-argument", "argument": "point", "exception": "ValueError"}
        return {"normal": [round64(x * mpmath.sqrt(ww) / ww) for x in w]}


def _bits(tree):
    """Floats compared by their bits (so 0.0 and -0.0 differ)."""
    if isinstance(tree, float):
        return tree.hex()
    if isinstance(tree, dict):
        return {k: _bits(v) for k, v in tree.items()}
    if isinstance(tree, list):
        return [_bits(v) for v in tree]
    return tree


@pytest.mark.parametrize("name, derive, k", [("sphere", sphere_expected, SAMPLE),
                                             ("plane", plane_expected, SAMPLE),
                                             ("point_at", point_expected, 10 ** 9),
                                             ("normal_at", normal_expected, 10 ** 9)])
def test_expected_values_agree_to_the_bit(name, derive, k):
    cases = sample(name, k)
    for case in cases:
        assert _bits(derive(case)) == _bits(case["expected"]), case["id"]


def test_hard_families_are_in_the_sample():
    """The random sample reaches the families where rounding is delicate."""
    families = {c["family"] for c in sample("sphere", SAMPLE)}
    assert {"tangent", "origin-on-surface", "grazing", "direction-scale", "far-sphere",
            "range-binary64"} <= families


# -- the rounding core itself, against the same independent rounding --------------

def test_value_rounding_on_random_surds():
    rand = random.Random("exact/surds")
    with mpmath.workprec(1200):
        for _ in range(3000):
            R = rand.getrandbits(rand.randint(1, 300))
            c1 = rand.getrandbits(rand.randint(1, 200)) * rand.choice((-1, 1))
            if rand.random() < 0.3:                      # near-total cancellation
                c1 = -rand.randint(1, 7)
                c0 = -c1 * math.isqrt(R) + rand.randint(-3, 3)
            else:
                c0 = rand.getrandbits(rand.randint(1, 200)) * rand.choice((-1, 1))
            delta = rand.getrandbits(rand.randint(1, 250)) + 1
            shift = rand.randint(-1300, 1100)
            exact = (mp(c0) + c1 * mpmath.sqrt(R)) / delta * mpmath.ldexp(1, shift)
            assert Value([(c0, 1), (c1, R)], delta, shift).to_float() == round64(exact)


def test_value_rounding_ties_go_to_even():
    # 1 + 2^-53 is halfway between 1 and its successor: even is 1.
    assert Value([((1 << 53) + 1, 1)], 1 << 53).to_float() == 1.0
    assert Value([((1 << 53) + 3, 1)], 1 << 53).to_float() == 1.0 + 2 ** -51
    # A tie reached through a square root: (2^53 + 1 + sqrt(0)) / 2^53 and
    # sqrt(R) exactly a midpoint: sqrt((2^53+1)^2) / 2^53.
    assert Value([(1, ((1 << 53) + 1) ** 2)], 1 << 53).to_float() == 1.0
    # Halfway between 0 and the smallest subnormal rounds to 0; above it, up.
    assert Value([(1, 1)], 1 << 1075).to_float() == 0.0
    assert Value([(3, 1)], 1 << 1076).to_float() == 5e-324
    # The overflow threshold: MAX + half an ulp is a tie, and goes to "2^1024" = inf.
    assert Value([((1 << 54) - 1, 1)], 1, 970).to_float() == math.inf
    assert Value([((1 << 54) - 2, 1)], 1, 970).to_float() == 1.7976931348623157e308


def test_fast_path_agrees_with_the_general_path():
    """Every committed sphere root, point and normal, rounded by exact.Value alone,
    has the same bits as by the fast brackets."""
    cases = json.loads((VECTORS / "sphere.json").read_text())["cases"]
    for case in cases:
        i = case["input"]
        args = (i["ray"]["origin"], i["ray"]["direction"], i["sphere"]["center"],
                i["sphere"]["radius"], i["ray"]["normalize"])
        slow = solve_sphere(*args, fast=False)
        fast = solve_sphere(*args)
        assert [(x.t.hex(), x.valid, _bits(list(x.point)), _bits(list(x.normal))) for x in slow.roots] \
            == [(x.t.hex(), x.valid, _bits(list(x.point)), _bits(list(x.normal))) for x in fast.roots], \
            case["id"]
        ts = [x.t for x in slow.valid]
        assert (ts[:1] if len(ts) == 2 and ts[0] == ts[1] else ts) == case["expected"]["t"], case["id"]


# -- the exact flag: one right answer where every intermediate is exact ------------

def test_the_exact_flag_follows_the_arithmetic():
    from conformance.generator.exactness import plane_exact, sphere_exact
    from conformance.precision import BINARY32, BINARY64
    both = (BINARY32, BINARY64)
    # The plane: P.N + d is exactly 0 in any arithmetic.
    assert all(plane_exact((2.0, -1.0, 3.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0), 1.0, True, p)
               for p in both)
    # A unit diagonal direction is irrational: never exact.
    assert not any(plane_exact((2.0, -1.0, 3.0), (1.0, 1.0, 1.0), (0.0, 1.0, 0.0), 1.0, True, p)
                   for p in both)
    # An axis tangent with small integers: the discriminant is exactly 0 everywhere.
    assert all(sphere_exact((-10.0, 1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 1.0, True, p)
               for p in both)
    # P.P needs 41 bits: exact at binary64, not at binary32.
    x = 1 + 2.0 ** -20
    assert sphere_exact((x, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 1.0, False, BINARY64)
    assert not sphere_exact((x, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 1.0, False, BINARY32)
    # r^2 needs 41 bits too, but object space divides by r, and 1/(1 + 2^-20) is no binary
    # number: exact for the lab's and the stable formulas, not for the whole catalogue.
    assert not sphere_exact((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), x, False, BINARY64)
    # An exact tangent of radius 3: the reference's discriminant is exactly 0, object space's
    # (P - C)/3 is not a binary number (issue 18: the Ray Tracer Challenge's missed tangents).
    assert not any(sphere_exact((-30.0, 3.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 3.0, True, p)
                   for p in both)
    # D = (3, 0, 0) normalized is exactly (1, 0, 0) by sqrt and a division, but a reciprocal
    # square root rounds 1/3 first, and 3 fl(1/3) is not 1; (4, 0, 0) is exact either way.
    assert not any(sphere_exact((0.0, 0.0, 0.0), (3.0, 0.0, 0.0), (8.0, 0.0, 0.0), 4.0, True, p)
                   for p in both)
    assert all(sphere_exact((0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (8.0, 0.0, 0.0), 4.0, True, p)
               for p in both)


def test_a_root_exactly_at_zero_always_counts():
    """Where P.N + d (or the sphere's c, in both forms) is exactly 0 in every order of its
    sums, t = 0 is computed exactly everywhere: no outcome may drop it, whatever the
    direction's rounding (spec/13, "Cases with one right answer")."""
    from conformance.generator.exactness import zero_root_certain_plane, zero_root_certain_sphere
    from conformance.precision import BINARY32, BINARY64
    both = (BINARY32, BINARY64)
    assert all(zero_root_certain_plane((2.0, -1.0, 3.0), (0.0, 1.0, 0.0), 1.0, p) for p in both)
    assert not zero_root_certain_plane((2.0, -1.0, 3.0), (0.0, 1.0, 0.0), 1.5, BINARY64)
    # (1 + 2^-30) - 1: exact at binary64, not a binary32 number
    assert not zero_root_certain_plane((1.0 + 2.0 ** -30, 0.0, 0.0), (1.0, 0.0, 0.0), -1.0, BINARY32)
    # On an axis through the center, along the axis or at 45 degrees to it: every formulation of
    # the catalogue computes the root as exactly 0, the origin shift's shift + t' included.
    for D in ((-1.0, 0.0, 0.0), (-1.0, 1.0, 0.0)):
        assert all(zero_root_certain_sphere((4.0, 0.0, 0.0), D, (0.0, 0.0, 0.0), 4.0, False, p)
                   for p in both)
    # c is exactly 0 in the lab's form and the stable one, but object space's (P - C)/r =
    # (0.6, 0.8, 0) is not a binary number: o.o - 1 need not be 0
    assert not any(zero_root_certain_sphere((3.0, 4.0, 0.0), (-3.0, -4.0, 0.0), (0.0, 0.0, 0.0), 5.0,
                                            False, p) for p in both)
    # Mitsuba's far-sphere/0001: c = 0 exactly, but the shift -f.D/D.D is not a binary number, so
    # shift + t' is a rounding error of either sign (issue 18): not certain
    assert not any(zero_root_certain_sphere((0.0, 0.0, 0.0), (-1.25, -1.25, 1.0), (0.0, 0.0, 1.0), 1.0,
                                            True, p) for p in both)
    # 0.1 is not a dyadic number near enough: c is not exactly 0
    assert not zero_root_certain_sphere((0.1, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.1, False,
                                        BINARY64)
    # The vectors: the plane along a random direction has one outcome, a hit at
    # t = 0; no origin-on-surface case off tangency keeps an outcome that drops t = 0 unless
    # some formulation of the catalogue may compute that root off 0, and no zero-root case does.
    cases = {c["id"]: c for name in ("plane", "sphere")
             for c in json.loads((VECTORS / f"{name}.json").read_text())["cases"]}
    for case in cases.values():
        if case["family"] != "origin-on-plane" or case["input"]["ray"]["origin"] != [2.0, -1.0, 3.0]:
            continue
        for outcomes in case["results"].values():
            assert len(outcomes) == 1 and outcomes[0]["count"] == 1, case["id"]
    from conformance.precision import BY_NAME
    kept = 0
    for case in cases.values():
        if case["family"] in ("origin-on-surface", "zero-root"):
            ray, sphere = case["input"]["ray"], case["input"]["sphere"]
            for precision, outcomes in case["results"].items():
                dropped = [o for o in outcomes[1:] if "root-near-zero" in o.get("flags", [])
                           and "near-tangent" not in o["flags"]]
                certain = zero_root_certain_sphere(ray["origin"], ray["direction"], sphere["center"],
                                                   sphere["radius"], ray["normalize"], BY_NAME[precision])
                assert not (dropped and certain), case["id"]
                assert certain or case["family"] != "zero-root", case["id"]
                kept += certain
    assert kept >= 2 * 90, "the zero-root family and the axis origins keep t = 0 at both precisions"


def test_exact_families_have_one_answer_at_both_precisions():
    for name in ("sphere", "plane", "scene"):
        cases = json.loads((VECTORS / f"{name}.json").read_text())["cases"]
        exact = [c for c in cases if c["family"].startswith("exact-")]
        assert exact, name
        for case in exact:
            assert set(case["results"]) == {"binary32", "binary64"}, case["id"]
            for outcomes in case["results"].values():
                assert len(outcomes) == 1 and outcomes[0]["flags"] == ["exact"], case["id"]
