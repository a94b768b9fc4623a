"""Answers that round once (spec/15-rounding-once.md): correct rounding, measured and proved.

On the committed vectors, every sphere case's exact roots are in `expected`
(rounded once to binary64 from exact arithmetic, chapter 13), so:

* binary64 answers must be those very bits, on every case — flagged ones
  included, since the exact rung decides counts and signs exactly;
* binary32 answers must be within half a binary32 ulp of the exact root:
  measured against the binary64 expected value, whose own rounding adds at
  most 2**-29 of a binary32 ulp;
* the numpy evaluator (conformance/bulk/kernels/rounds_once.py) returns the reference's bits
  and settles every ray on the same rung.

The properties (hypothesis) aim at rounding boundaries: roots placed on a
binary32 or binary64 midpoint, or a tiny distance either side of one, where
every fast rung's test must fail and the answer still be the correct rounding
— checked against Python's correctly rounded Fraction division and numpy's
correctly rounded casts, not against the module under test.
"""
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from conformance.bulk.kernels import rounds_once as batch
from conformance import suite
from conformance.operations import hits_answer
from conformance.precision import NAMES
from reference import rounded

ROOT = Path(__file__).resolve().parent.parent
ILL_CONDITIONED = {"near-tangent", "root-near-zero"}
PRECISIONS = NAMES


@pytest.fixture(scope="module")
def vectors(rounded_spheres):
    """Per precision: the sphere cases, their inputs as arrays, and both evaluations."""
    out = {}
    for precision in PRECISIONS:
        chosen, reference = rounded_spheres[precision]
        ray = [c.input["ray"] for c in chosen]
        sphere = [c.input["sphere"] for c in chosen]
        arrays = (np.array([x["origin"] for x in ray]), np.array([x["direction"] for x in ray]),
                  np.array([x["center"] for x in sphere]), np.array([x["radius"] for x in sphere]),
                  np.array([x["normalize"] for x in ray]))
        out[precision] = chosen, arrays, reference, batch.solve(*arrays, precision)
    return out


def ulps(got, exact, precision):
    """|got - exact| in ulps of `exact` at `precision` (the subnormal ulp at 0)."""
    dtype = np.float32 if precision == "binary32" else np.float64
    ulp = float(np.spacing(dtype(abs(exact)))) if exact else float(np.finfo(dtype).smallest_subnormal)
    return abs(got - exact) / ulp


def errors(vectors, precision):
    """(closest, every): the ulp errors of the unflagged cases' roots."""
    cases, _, reference, _ = vectors[precision]
    closest, every = [], []
    for case, ((count, t1, t2), _) in zip(cases, reference):
        if ILL_CONDITIONED & set(case.flags) or not case.expected["t"]:
            continue
        for k, (got, exact) in enumerate(zip((t1, t2)[:count], case.expected["t"])):
            e = ulps(got, exact, precision)
            every.append(e)
            if k == 0:
                closest.append(e)
    return np.array(closest), np.array(every)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_every_answer_passes_the_vectors(vectors, precision):
    """Graded as the runner grades: every sphere case, flagged or not, passes (its valid outcome)."""
    cases, _, reference, _ = vectors[precision]
    failed = [c.id for c, ((count, t1, t2), _) in zip(cases, reference)
              if suite.grade(hits_answer(count, (t1, t2)), c.results[precision], c)[0] != suite.PASS]
    assert failed == []


def test_binary64_answers_are_the_expected_bits(vectors):
    """The expected t are the exact roots rounded once to binary64: the answers are those bits."""
    cases, _, reference, _ = vectors["binary64"]
    wrong = []
    for case, ((count, t1, t2), _) in zip(cases, reference):
        expected = [t for t in case.expected["t"] if t >= 0]
        if len(expected) == 2 and expected[0] == expected[1]:
            del expected[1]          # two roots that round alike are one (decision 1)
        if [t1, t2][:count] != expected:
            wrong.append((case.id, (count, t1, t2), expected))
    assert wrong == []
    closest, every = errors(vectors, "binary64")
    assert closest.max() == every.max() == 0


def test_binary32_answers_are_correctly_rounded(vectors):
    """Within half a binary32 ulp of the exact root (the binary64 expected value,
    itself within 2**-29 binary32 ulps of it) on every unflagged case."""
    closest, every = errors(vectors, "binary32")
    assert len(closest) > 3000
    assert every.max() <= 0.5 + 2.0 ** -28
    print(f"binary32, unflagged: closest root max {closest.max():.4f} p99 "
          f"{np.percentile(closest, 99):.4f} median {np.median(closest):.4f} ulp; "
          f"all roots max {every.max():.4f}")


def test_the_rung_numbers_chapter_12_quotes(vectors):
    """The vectors' errors and rung counts are deterministic: each one quoted in
    spec/12's "How often each rung answers, and what it costs" is recomputed here."""
    text = " ".join((ROOT / "spec" / "12-numerics.md").read_text().split())
    closest, every = errors(vectors, "binary32")
    quoted = [f"{closest.max():.4f} ulp", f"p99 {np.percentile(closest, 99):.4f}",
              f"median {np.median(closest):.4f}", f"every root within {every.max():.4f}"]
    rungs, rungs_unflagged = {}, {}
    for precision in PRECISIONS:
        cases, _, reference, _ = vectors[precision]
        unflagged = [rung for c, (_, rung) in zip(cases, reference) if not ILL_CONDITIONED & set(c.flags)]
        rungs_unflagged[precision] = unflagged
        every_rung = [rung for _, rung in reference]
        rungs[precision] = (len(unflagged), unflagged.count("exact"), len(every_rung),
                            [every_rung.count(name) for name in batch.RUNGS])
    n, exact, total, counts = rungs["binary32"]
    first = rungs_unflagged["binary32"].count("binary32")
    quoted += [f"{100 * (n - exact) / n:.1f} % of the unflagged cases ({n - exact:,} of {n:,})",
               f"tried first, {100 * first / n:.1f} % of them",
               f"the other {100 * exact / n:.1f} %", f"over all {total:,} cases, "
               + " / ".join(f"{k:,}" for k in counts)]
    n, exact, total, counts = rungs["binary64"]
    quoted += [f"settles {100 * (n - exact) / n:.1f} % of the unflagged cases ({n - exact:,} of {n:,})",
               f"the exact rung {100 * exact / n:.1f} %", f"over all {total:,}, "
               + " / ".join(f"{k:,}" for k in counts if k)]
    missing = [q for q in quoted if q not in text]
    assert missing == []


@pytest.mark.parametrize("precision", PRECISIONS)
def test_numpy_evaluator_is_the_reference_bit_for_bit(vectors, precision):
    """conformance/bulk/kernels/rounds_once.py gives the reference's (count, t1, t2) and settles each ray on its rung."""
    cases, _, reference, ((count, t1, t2), codes) = vectors[precision]
    differ = [c.id for i, (c, (answer, rung)) in enumerate(zip(cases, reference))
              if (int(count[i]), float(t1[i]), float(t2[i])) != answer
              or batch.RUNGS[codes[i]] != rung]
    assert differ == []
    if precision == "binary32":
        assert t1.dtype == t2.dtype == np.float32


@pytest.mark.parametrize("precision", PRECISIONS)
def test_numpy_evaluator_over_many_slices(precision):
    """More rays than one slice (conformance.bulk.kernels.chunks: threads), normalize mixed per
    ray, grazing and origin-on-surface rays among random ones: the reference's bits."""
    rng = np.random.default_rng(15)
    n = 40000
    P = rng.uniform(-4, 4, (n, 3)).astype(np.float32).astype(np.float64)
    C = rng.uniform(-4, 4, (n, 3)).astype(np.float32).astype(np.float64)
    r = rng.uniform(0.1, 3, n).astype(np.float32).astype(np.float64)
    D = (C - P) + rng.normal(0, 1, (n, 3)) * r[:, None] * rng.choice([0.1, 0.7, 1.0], (n, 1))
    D[::7] = rng.normal(0, 1, (len(D[::7]), 3))           # most of these miss
    P[::11] = C[::11] + np.array([r[::11], 0 * r[::11], 0 * r[::11]]).T    # on the surface
    P, D = (v.astype(np.float32).astype(np.float64) for v in (P, D))
    normalize = rng.random(n) < 0.5
    (count, t1, t2), codes = batch.solve(P, D, C, r, normalize, precision)
    sample = range(0, n, 4)
    differ = [i for i in sample
              if rounded.solve(P[i].tolist(), D[i].tolist(), C[i].tolist(), float(r[i]),
                               bool(normalize[i]), precision)
              != ((int(count[i]), float(t1[i]), float(t2[i])), batch.RUNGS[codes[i]])]
    assert differ == []
    assert set(codes[list(sample)]) >= ({0, 2, 3} if precision == "binary32" else {1, 2})


def test_a_tie_rounds_to_even_and_merges():
    """Roots 3 -+ 2**-23, both binary32 midpoints next to 3: both round to 3.0
    (even), so they are one intersection (decision 1); at binary64 they are two."""
    r = 2.0 ** -23
    assert rounded.intersections_binary32((0, 0, 0), (1, 0, 0), (3, 0, 0), r) == (1, 3.0, -1.0)
    assert rounded.intersections_binary64((0, 0, 0), (1, 0, 0), (3, 0, 0), r) == (2, 3 - r, 3 + r)
    (count, t1, t2), codes = batch.solve([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], r, True, "binary32")
    assert (count[0], t1[0], t2[0], batch.RUNGS[codes[0]]) == (1, 3.0, -1.0, "exact")


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match=r"origin\[1\].*binary32"):
        rounded.intersections_binary32((0, 0.1, 0), (1, 0, 0), (3, 0, 0), 1)
    with pytest.raises(ValueError, match="radius"):
        rounded.intersections_binary64((0, 0, 0), (1, 0, 0), (3, 0, 0), 0)
    with pytest.raises(ValueError, match="direction"):
        rounded.intersections_binary64((0, 0, 0), (0, 0, 0), (3, 0, 0), 1)
    with pytest.raises(TypeError, match="normalize"):
        rounded.intersections_binary64((0, 0, 0), (1, 0, 0), (3, 0, 0), 1, normalize=1)
    with pytest.raises(ValueError, match="precision"):
        rounded.solve((0, 0, 0), (1, 0, 0), (3, 0, 0), 1, True, "binary16")


def near_midpoint(precision):
    """(m, e, d, sigma): a sphere of center c = m 2**e and radius 2**(e-1) (half
    an ulp of c) on an axis, and a ray along the axis from sigma 2**(e-d)
    behind the origin: roots c -+ 2**(e-1) + sigma 2**(e-d), exact midpoints
    (sigma = 0) or 2**(1-d) ulps beside one.  For d past the precision the
    offset is lost when P - C is rounded, and for 2**(e-d) near the bottom of
    the subnormals even in a double-word's low part (its scaling underflows):
    only a rung whose test notices can be right."""
    p = 24 if precision == "binary32" else 53
    @st.composite
    def build(draw):
        e = draw(st.integers(-30, 30))
        deep = 1074 + e if precision == "binary64" else 149 + e   # 2**(e-d) >= the least subnormal
        d = draw(st.one_of(st.integers(2, 2 * p + 20), st.integers(deep - 40, deep)))
        return (draw(st.integers(2 ** (p - 1) + 1, 2 ** p - 1)), e, d,
                draw(st.sampled_from([-1, 0, 1])))
    return build()


def beside(m, e, sigma, side):
    """The correct rounding of m 2**e + side 2**(e-1) + sigma tiny: the neighbour on
    sigma's side of the midpoint, or at a tie the one with the even significand."""
    low = m if side > 0 else m - 1            # the midpoint lies between low and low + 1
    if sigma == 0:
        return math.ldexp(low + (low & 1), e)
    return math.ldexp(low + (sigma > 0), e)


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=400, deadline=None)
@given(data=st.data())
def test_roots_at_and_beside_midpoints_round_correctly(precision, data):
    m, e, d, sigma = data.draw(near_midpoint(precision))
    axis, sign = data.draw(st.integers(0, 2)), data.draw(st.sampled_from([1.0, -1.0]))
    scale, normalize = data.draw(st.integers(-3, 3)), data.draw(st.booleans())
    P, D, C = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    P[axis] = -sign * sigma * math.ldexp(1, e - d)
    C[axis], D[axis] = sign * math.ldexp(m, e), sign * 2.0 ** scale
    r = math.ldexp(1, e - 1)
    want = [beside(m, e, sigma, -1), beside(m, e, sigma, +1)]
    if not normalize:
        want = [math.ldexp(t, -scale) for t in want]
    if want[0] == want[1]:
        want = want[:1]
    got = rounded.solve(P, D, C, r, normalize, precision)[0]
    assert got == (len(want), *(want + [-1.0, -1.0])[:2])
    (count, t1, t2), _ = batch.solve([P], [D], C, r, normalize, precision)
    assert (int(count[0]), float(t1[0]), float(t2[0])) == got


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=300, deadline=None)
@given(data=st.data())
def test_offsets_beyond_a_double_words_reach_round_correctly(precision, data):
    """A unit sphere whose near root is a midpoint, c - r = 2 + (j - 1/2) 2**-(p-2),
    plus sigma 2**-d from the origin, d up to the least subnormal: the binary64
    rung and then the double-word rung lose the offset once it is below their
    last bit and see the midpoint itself, so their tests must fail and the
    exact rung decide; without the tests the tie-to-even neighbour would be
    returned."""
    p = 24 if precision == "binary32" else 53
    j = data.draw(st.integers(1, 2 ** (p - 2) - 1))
    d = data.draw(st.integers(p + 2, 149 if precision == "binary32" else 1074))
    sigma = data.draw(st.sampled_from([-1, 1]))
    axis, sign = data.draw(st.integers(0, 2)), data.draw(st.sampled_from([1.0, -1.0]))
    c, r = 3 + math.ldexp(j, 2 - p), 1 + math.ldexp(1, 1 - p)
    P, D, C = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    P[axis], C[axis], D[axis] = -sign * sigma * math.ldexp(1, -d), sign * c, sign
    far = Fraction(c) + Fraction(r) + sigma * Fraction(1, 2 ** d)
    want = (2, beside(2 ** (p - 1) + j, 2 - p, sigma, -1),
            float(far) if precision == "binary64" else float(np.float32(c + r)))
    assert rounded.solve(P, D, C, r, True, precision)[0] == want
    (count, t1, t2), _ = batch.solve([P], [D], C, r, True, precision)
    assert (int(count[0]), float(t1[0]), float(t2[0])) == want


@pytest.mark.parametrize("precision", PRECISIONS)
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_general_rays_round_correctly(precision, data):
    """Random rays at a unit sphere, grazing ones included: the answer is within
    half an ulp of a 300-digit evaluation of the root (mpmath, independent)."""
    import mpmath
    width = 32 if precision == "binary32" else 64
    dtype = np.float32 if precision == "binary32" else np.float64
    x, y, z = (data.draw(st.floats(-4, 4, width=width)) for _ in range(3))
    impact = data.draw(st.one_of(st.floats(0, 1 - 2.0 ** -20, width=width),
                                 st.floats(1 - 2.0 ** -20, 1, width=width)))
    normalize = data.draw(st.booleans())
    C = (5.0, impact, 0.0)
    P, D, r = (x, y, z), tuple(float(dtype(v)) for v in (5 - x, -y, -z)), 1.0
    if D == (0.0, 0.0, 0.0):
        return
    count, t1, t2 = rounded.solve(P, D, C, r, normalize, precision)[0]
    # The coefficients exactly (a 300-digit b^2 - ac of binary64 inputs can cancel to
    # nothing: P_x = 2e-291 on a tangent ray), the roots in 300 digits from them.
    Pf, Df, Cf = ([Fraction(v) for v in u] for u in (P, D, C))
    f = [p - c for p, c in zip(Pf, Cf)]
    a, b = sum(v * v for v in Df), sum(u * v for u, v in zip(f, Df))
    delta = b * b - a * (sum(v * v for v in f) - 1)
    if delta <= 0:
        assert count == (1 if delta == 0 else 0)
        return
    with mpmath.workdps(300):
        a, b, delta = (mpmath.mpf(q.numerator) / q.denominator for q in (a, b, delta))
        roots = [(-b - mpmath.sqrt(delta)) / a, (-b + mpmath.sqrt(delta)) / a]
        if normalize:
            roots = [t * mpmath.sqrt(a) for t in roots]
        roots = [t for t in roots if t >= 0]
        rounded_roots = [float(dtype(float(t))) for t in roots]
        if len(rounded_roots) == 2 and rounded_roots[0] == rounded_roots[1]:
            roots = roots[:1]
        assert count == len(roots)
        for got, exact in zip((t1, t2), roots):
            ulp = float(np.spacing(dtype(float(exact))))
            # The 300-digit root is itself off by ~1e-300 of it: at an exact tie (a
            # rational root on a midpoint, e.g. 6 - x for an x with a set last bit)
            # a correctly rounded answer lies ulp/2 away, which the oracle may see as
            # ulp/2 and a hair; that hair, and no more, is allowed.
            assert abs(mpmath.mpf(got) - exact) <= mpmath.mpf(ulp) / 2 * (1 + mpmath.mpf(10) ** -280)
