"""The compiled rounds-once kernels (conformance/bulk/kernels/jit_rounds_once.py) return the numpy
evaluator's bits, which tests/test_rounded.py proves are the reference's.

Every answer is the exact root rounded once, so any two correct evaluators
agree bit for bit; the kernels must also settle each ray on the rung the
reference settles it on (a lane the kernel leaves to numpy is settled there
by the same rung).  Both on Dr.Jit's worker threads, which flush subnormal
numbers (the kernels keep such lanes for numpy), and on the calling thread
alone, which does not.
"""
import numpy as np
import pytest

from conformance.bulk.kernels import jit_rounds_once, rounds_once
from conformance import suite
from reference import rounded as reference

PRECISIONS = ("binary32", "binary64")


@pytest.fixture(scope="module")
def vectors():
    """Per precision, the sphere cases' inputs as arrays (direction as given, normalize flags)."""
    cases = [c for c in suite.load().cases.values() if c.file == "sphere"]
    out = {}
    for precision in PRECISIONS:
        chosen = [c for c in cases if precision in c.results]
        ray = [c.input["ray"] for c in chosen]
        sphere = [c.input["sphere"] for c in chosen]
        out[precision] = (np.array([x["origin"] for x in ray]),
                          np.array([x["direction"] for x in ray]),
                          np.array([x["center"] for x in sphere]),
                          np.array([x["radius"] for x in sphere]),
                          np.array([x["normalize"] for x in ray]))
    return out



def same(a, b):
    (c0, x0, y0), p0 = a
    (c1, x1, y1), p1 = b
    return ((c0 == c1).all() and (x0.tobytes() == x1.tobytes()) and (y0.tobytes() == y1.tobytes())
            and (p0 == p1).all())


def check_vectors(vectors, precision, copies=1):
    arrays = tuple(np.concatenate([x] * copies) for x in vectors[precision])
    want = rounds_once.solve(*arrays, precision)
    got = jit_rounds_once.solve(*arrays, precision)
    assert got[0][1].dtype == (np.float32 if precision == "binary32" else np.float64)
    assert same(want, got)
    return got[1]


@pytest.mark.parametrize("precision", PRECISIONS)
def test_committed_vectors_bit_for_bit_on_the_worker_threads(vectors, precision):
    """Every committed case, six copies (many blocks, both worker threads): numpy's
    answers and rungs; the kernel settles all the cases its rung settles there."""
    codes = check_vectors(vectors, precision, copies=6)
    code = jit_rounds_once.CODE[precision]
    if precision == "binary32":
        # the binary32 rung settles about 60 % (spec/12), the binary64 rung most of the rest
        assert (codes == code).mean() > 0.55
        code = [code, jit_rounds_once.BINARY64_RUNG]
    assert np.isin(codes, code).mean() > 0.8


@pytest.mark.parametrize("precision", PRECISIONS)
def test_committed_vectors_bit_for_bit_on_the_calling_thread(vectors, precision, ieee_threads):
    check_vectors(vectors, precision)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_random_rays_normalize_mixed(precision):
    """Random, grazing and origin-on-surface rays, normalize mixed per ray and
    uniform (one kernel for all rays): numpy's bits and rungs."""
    rng = np.random.default_rng(12)
    n = 60000
    P = rng.uniform(-4, 4, (n, 3))
    C = rng.uniform(-4, 4, (n, 3))
    r = rng.uniform(0.1, 3, n)
    D = (C - P) + rng.normal(0, 1, (n, 3)) * r[:, None] * rng.choice([0.1, 0.7, 1.0], (n, 1))
    D[::7] = rng.normal(0, 1, (len(D[::7]), 3))
    P[::11] = C[::11] + np.array([r[::11], 0 * r[::11], 0 * r[::11]]).T
    P, D, C, r = (v.astype(np.float32).astype(np.float64) for v in (P, D, C, r))
    for normalize in (rng.random(n) < 0.5, True, False):
        args = (P, D, C, r, normalize)
        assert same(rounds_once.solve(*args, precision), jit_rounds_once.solve(*args, precision))


@pytest.mark.parametrize("precision", PRECISIONS)
def test_lanes_a_flush_could_touch_go_to_numpy(precision):
    """Subnormal inputs, a tiny scene (P - C's error term subnormal before it is
    scaled: it was lost on the worker threads), a root below 2**-900 and the
    largest binary32 numbers, each on 20,000 rows: the reference's answers."""
    tiny = 2.0 ** -149 if precision == "binary32" else 2.0 ** -1074
    rows = [
        ((0.0, tiny, 0.0), (1.0, 0.0, 0.0), (3.0, 0.0, 0.0), 1.0),          # subnormal P_i
        ((0.0, 0.0, 0.0), (1.0, tiny, 0.0), (3.0, 0.0, 0.0), 1.0),          # subnormal D_i
        ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (3.0, 0.0, 0.0), 2.0 ** -126),    # tiny radius
    ]
    if precision == "binary64":
        rows += [
            ((4.020354379774631e-300, -3.897909544652403e-301, 2.8601971355461743e-301),
             (-3.484715391540329e-300, 6.952370425380888e-301, -1.4499802378138309e-300),
             (5.717378017471953e-302, -1.7135207463114474e-301, 5.700615450330122e-303),
             1.461359732635584e-300),                                        # range-binary64/0074
            ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0 ** -950, 0.0, 0.0), 2.0 ** -952),
        ]
    else:
        top = float(np.finfo(np.float32).max)
        rows += [((-top, 0.0, 0.0), (1.0, 0.0, 0.0), (top, 0.0, 0.0), top),
                 ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0 ** -120, 0.0, 0.0), 2.0 ** -122)]
    for P, D, C, r in rows:
        n = 20000
        args = (np.tile(P, (n, 1)), np.tile(D, (n, 1)), np.tile(C, (n, 1)), np.full(n, r), False)
        (count, t1, t2), codes = jit_rounds_once.solve(*args, precision)
        want, rung = reference.solve(P, D, C, r, False, precision)
        assert (count == want[0]).all() and (t1 == want[1]).all() and (t2 == want[2]).all(), (P, D, C, r)
        assert (rounds_once.RUNGS[codes[0]] == rung) and (codes == codes[0]).all()


def test_a_tie_rounds_to_even_and_merges():
    """Roots 3 -+ 2**-23, both binary32 midpoints next to 3: one intersection at 3.0."""
    r = 2.0 ** -23
    (count, t1, t2), codes = jit_rounds_once.solve([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], r, True,
                                              "binary32")
    assert (count[0], t1[0], t2[0], rounds_once.RUNGS[codes[0]]) == (1, 3.0, -1.0, "exact")
    (count, t1, t2), _ = jit_rounds_once.solve([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], r, True,
                                           "binary64")
    assert (count[0], t1[0], t2[0]) == (2, 3 - r, 3 + r)


def test_bad_input():
    with pytest.raises(ValueError, match="precision"):
        jit_rounds_once.solve([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], 1.0, True, "binary16")
    with pytest.raises(ValueError):
        jit_rounds_once.solve([[0, 0, 0]], [[0, 0, 0]], [3, 0, 0], 1.0, True, "binary64")
    with pytest.raises(TypeError, match="normalize"):
        jit_rounds_once.solve([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], 1.0, 1, "binary64")
    (count, t1, t2), codes = jit_rounds_once.solve(np.zeros((0, 3)), np.zeros((0, 3)), [3, 0, 0], 1.0,
                                              True, "binary32")
    assert len(count) == len(t1) == len(codes) == 0
