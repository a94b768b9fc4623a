"""The compiled (Dr.Jit) evaluators return the numpy evaluators' bits.

Dr.Jit's worker threads flush subnormal numbers to zero (FTZ/DAZ); on the
calling thread alone (thread count 0) arithmetic is IEEE.  The kernels must
agree with batch.sphere bit for bit on every family, subnormal directions
included, either way: on the worker threads because every ray whose
computation could meet a subnormal number is recomputed by numpy
(batch.jit._flush_safe).
"""
import drjit as dr
import numpy as np
import pytest

import committed_vectors
from conformance.bulk import kernels as batch
from conformance.bulk.kernels import jit
from test_batch import FAMILIES, RNG_SEED, bits, family_opposite_ends, family_overflow, \
    family_range, family_tiny_scene_long_direction

EVALUATORS = {"naive": batch.intersections_naive, "stable": batch.intersections_stable}



def inputs(family, dtype, n=4000):
    rng = np.random.default_rng([RNG_SEED, FAMILIES.index(family), 7])
    P, D, C, r = family(rng, n)
    with np.errstate(all="ignore"):
        P, D, C, r = (x.astype(dtype) for x in (P, D, C, r))
    ok = (np.isfinite(P).all(1) & np.isfinite(C).all(1) & np.isfinite(r) & (r > 0)
          & np.isfinite(D).all(1) & (D != 0).any(1))
    return P[ok], D[ok], C[ok], r[ok]


def same(a, b):
    return (a[0] == b[0]).all() and all((bits(x) == bits(y)).all() for x, y in zip(a[1:], b[1:]))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("formula", ["naive", "stable"])
def test_jit_agrees_with_numpy_bit_for_bit(formula, dtype, ieee_threads):
    for family in FAMILIES:
        P, D, C, r = inputs(family, dtype)
        if len(P) == 0:
            continue
        want = EVALUATORS[formula](P, D, C, r, dtype)
        got = jit.intersections_numpy(formula, P, D, C, r, dtype)
        assert got[1].dtype == dtype
        assert same(want, got), family.__name__


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_jit_worker_threads_agree_on_every_family(dtype):
    """On the worker threads too, subnormal D.D, r*r, roots and scale factors
    included (the range, overflow and tiny-scene families): numpy's bits."""
    for family in FAMILIES:
        P, D, C, r = inputs(family, dtype, n=40000)
        for formula, evaluate in EVALUATORS.items():
            if formula == "naive" and family in (family_range, family_overflow,
                                                 family_tiny_scene_long_direction,
                                                 family_opposite_ends):
                continue        # the lab's formula has no guard: it flushes there
            assert same(evaluate(P, D, C, r, dtype),
                        jit.intersections_numpy(formula, P, D, C, r, dtype)), family.__name__


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_jit_worker_threads_committed_vectors_bit_for_bit(dtype):
    """The stable kernel on the worker threads, every committed sphere case:
    numpy's bits (it failed 0.4 % of the binary32 cases when subnormals were
    flushed: tiny radii, direction scales)."""
    committed_vectors.require()
    P, D, C, r = committed_inputs(dtype)
    assert same(batch.intersections_stable(P, D, C, r, dtype),
                jit.intersections_numpy("stable", P, D, C, r, dtype))


def test_jit_worker_threads_scale_a_top_of_range_sphere():
    """P - C past binary32's range: f ~ 2**127 is scaled by 2**-128, a subnormal factor
    that the worker threads would read as 0; it is applied as two normal halves, so
    on 30,000 rows (worker threads) the answers are numpy's, bit for bit."""
    top = np.float32(2.0 ** 127)
    n = 30000
    P = np.tile(np.array([[-top, 0, 0]], np.float32), (n, 1))
    D = np.tile(np.array([[1, 0, 0]], np.float32), (n, 1))
    C = np.tile(np.array([[top, 0, 0]], np.float32), (n, 1))
    r = np.full(n, top, np.float32)
    got = jit.intersections_numpy("stable", P, D, C, r, np.float32)
    assert same(batch.intersections_stable(P, D, C, r, np.float32), got)
    assert (got[0] == 1).all() and (got[1] == top).all()


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_jit_common_path_is_the_exact_path(dtype, ieee_threads):
    """On every ray the kernel keeps (not marked rare), its cheap frexp and
    ldexp give the bits of the exact path that the rare rays take."""
    T = jit.types(dtype)
    kept = 0
    for family in FAMILIES:
        P, D, C, r = inputs(family, dtype)
        if len(P) == 0:
            continue
        args = jit.to_jit(P, D, C, r, dtype)
        with dr.scoped_set_flag(dr.JitFlag.FastMath, False):
            (count, t1, t2), rare = jit.kernel_stable(T, *args)
            want = jit.kernel_stable_rare(T, *args)
            dr.eval(count, t1, t2, rare, *want)
        keep = ~np.array(rare, dtype=bool)
        kept += keep.sum()
        got = (np.array(count)[keep], np.array(t1, dtype=dtype)[keep], np.array(t2, dtype=dtype)[keep])
        exact = (np.array(want[0])[keep], np.array(want[1], dtype=dtype)[keep],
                 np.array(want[2], dtype=dtype)[keep])
        assert same(exact, got), family.__name__
    assert kept > 10000


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_jit_committed_vectors_bit_for_bit(dtype, ieee_threads):
    from bench import vectors
    committed_vectors.require()
    precision = "binary32" if dtype == np.float32 else "binary64"
    cases = vectors.load(precision)
    D = vectors.directions(cases, precision).astype(dtype)
    P, C, r = cases.P.astype(dtype), cases.C.astype(dtype), cases.r.astype(dtype)
    for formula in ("naive", "stable"):
        want = EVALUATORS[formula](P, D, C, r, dtype)
        assert same(want, jit.intersections_numpy(formula, P, D, C, r, dtype)), formula


def flush_differences(dtype):
    """The families and committed vectors on which the stable kernel, on the worker
    threads, differs from numpy."""
    differ = []
    for family in FAMILIES:
        P, D, C, r = inputs(family, dtype, n=40000)
        if len(P) and not same(batch.intersections_stable(P, D, C, r, dtype),
                               jit.intersections_numpy("stable", P, D, C, r, dtype)):
            differ.append(family.__name__)
    P, D, C, r = committed_inputs(dtype)
    if not same(batch.intersections_stable(P, D, C, r, dtype),
                jit.intersections_numpy("stable", P, D, C, r, dtype)):
        differ.append("committed vectors")
    return differ


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_without_the_flush_guard_the_worker_threads_differ(dtype, monkeypatch):
    """The mutant: _flush_safe passing every lane, the least scale exponent the common
    path's own.  The worker threads then give other bits than numpy somewhere (a
    flushed subnormal), so the tests above can fail, and the guard is what makes them
    pass."""
    committed_vectors.require()
    T = jit.types(dtype)
    monkeypatch.setattr(jit, "_flush_safe", lambda *args: [])
    monkeypatch.setattr(T, "least_exponent", 2 - T.bias)
    assert flush_differences(dtype) != []


def shared_centers(dtype):
    """Centers shared by every ray: the origin, a signed zero beside other numbers, the
    least nonzero |C_i| the guard takes (2**-100, 2**-960) and one below it (then no
    ray is covered)."""
    least = jit.types(dtype).flush_guard[1]
    return [np.zeros(3), np.array([0.0, -0.0, 1.5]), np.array([least, -3.0, 0.0]),
            np.array([-0.0, -0.0, -0.0]), np.array([least / 2, 0.0, 0.0])]


def subnormal_origins(dtype, n=2000):
    """(P, D, r): rays tangent at their origins to a sphere of radius r at the origin,
    r at the least scale the guard takes (2**-96 at binary32), their direction along an
    axis on which the origin's coordinate is subnormal, and as short as the guard's least
    unscaling allows.  The root is then -2 P_j (scaled: -h, with h = b/2a): on the
    calling thread a tiny number, negative (no hit) or positive; on a thread that reads
    P_j as 0, the root 0 (one hit)."""
    T = jit.types(dtype)
    rng = np.random.default_rng([RNG_SEED, 11])
    r = 0.75 * 2.0 ** T.least_exponent
    rows = np.arange(n)
    along = rng.integers(3, size=n)
    beside = (along + rng.integers(1, 3, size=n)) % 3
    P = np.zeros((n, 3))
    P[rows, along] = rng.choice([-1, 1], n) * rng.integers(1, 2 ** 20, n) \
        * float(np.finfo(dtype).smallest_subnormal)
    P[rows, beside] = rng.choice([-1, 1], n) * r
    D = np.zeros((n, 3))
    D[rows, along] = rng.choice([-1, 1], n) * 2.0 ** (T.least_exponent - T.least_unscaling - 1)
    return P.astype(dtype), D.astype(dtype), dtype(r)


def committed_inputs(dtype):
    """The committed sphere cases' (P, D, C, r) at the precision, six copies (many blocks)."""
    from bench import vectors
    precision = "binary32" if dtype == np.float32 else "binary64"
    cases = vectors.load(precision)
    D = vectors.directions(cases, precision).astype(dtype)
    P, C, r = cases.P.astype(dtype), cases.C.astype(dtype), cases.r.astype(dtype)
    return tuple(np.tile(x, (6,) + (1,) * (x.ndim - 1)) for x in (P, D, C, r))


def shared_sphere_differences(dtype, centers):
    """The inputs on which the stable kernel with one sphere for every ray differs
    from numpy: each family's rays and the committed cases moved to each center
    (P - C + center, C and r shared, then r per ray), and the subnormal origins."""
    committed_vectors.require()
    differ = []
    for center in centers:
        center = center.astype(dtype)
        cases = []
        for name, (P, D, C, r) in [(f.__name__, inputs(f, dtype, n=20000)) for f in FAMILIES] \
                + [("committed vectors", committed_inputs(dtype))]:
            with np.errstate(all="ignore"):
                moved = (P - C) + center
            ok = np.isfinite(moved).all(1)
            cases.append((name, moved[ok], D[ok], r[ok]))
        P, D, r = subnormal_origins(dtype)
        cases.append(("subnormal origins", P, D, np.full(len(P), r)))
        for name, P, D, r in [c for c in cases if len(c[1])]:
            for radius in (r[0], r):
                if not same(batch.intersections_stable(P, D, center, radius, dtype),
                                       jit.intersections_numpy("stable", P, D, center,
                                                               radius, dtype)):
                    differ.append((name, tuple(center), np.ndim(radius)))
    return differ


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_jit_worker_threads_shared_sphere(dtype):
    """One sphere for every ray (its center checked once, a +0 coordinate subtracting
    nothing), on the worker threads: numpy's bits, with the sphere's radius shared too
    or one per ray."""
    assert shared_sphere_differences(dtype, shared_centers(dtype)) == []


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_without_the_flush_guard_a_shared_sphere_differs(dtype, monkeypatch):
    """The mutant on the shared sphere's path: _flush_safe passing every lane, the least
    scale exponent the common path's own; the worker threads give other bits somewhere."""
    T = jit.types(dtype)
    monkeypatch.setattr(jit, "_flush_safe", lambda *args: [])
    monkeypatch.setattr(T, "least_exponent", 2 - T.bias)
    assert shared_sphere_differences(dtype, shared_centers(dtype)[:2]) != []


def test_a_zero_center_coordinate_asks_the_spread_of_the_origin(monkeypatch):
    """The mutant: _flush_safe taking a shared center's 0 coordinate as any other, so
    that it asks the spread of f_i = P_i - C_i, which a flushing thread computes as 0
    for a subnormal P_i.  With the center (-0, -0, -0) (subtracted, unlike +0) the
    subnormal origins then get other bits on the worker threads."""
    flush_safe = jit._flush_safe

    def mutant(T, P, C, c, *rest):
        return flush_safe(T, P, C, np.where(c == 0, 1.0, c), *rest)
    monkeypatch.setattr(jit, "_flush_safe", mutant)
    assert ("subnormal origins", (-0.0, -0.0, -0.0), 0) in \
        shared_sphere_differences(np.float32, [np.array([-0.0, -0.0, -0.0])])


def operation_count(dtype):
    """Dr.Jit's count of IR operations in the stable kernel on the benchmark's rays (one
    sphere, at the origin), as intersections compiles it."""
    from bench import cases
    [group] = cases.family("well-conditioned", 1000)
    args = jit.to_jit(group.P, group.D, group.center, group.radius, dtype)
    with dr.scoped_set_flag(dr.JitFlag.KernelHistory, True):
        dr.kernel_history_clear()
        with dr.scoped_set_flag(dr.JitFlag.FastMath, False):
            result, _ = jit.kernel_stable(jit.types(dtype), *args)
            dr.eval(*result)
        [count] = [k["operation_count"] for k in dr.kernel_history() if "operation_count" in k]
    return count


def test_spec12_quotes_the_kernels_operation_counts(monkeypatch):
    from test_spec_numbers import SPEC, quotes
    total = operation_count(np.float32)
    monkeypatch.setattr(jit, "_flush_safe", lambda *args: [])
    guard = total - operation_count(np.float32)
    assert guard > 0
    assert quotes((SPEC / "12-numerics.md").read_text(),
                  f"the stable kernel is {total} operations of Dr.Jit's IR, {guard} of them the "
                  "flush guard's")
