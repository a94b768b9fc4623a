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
    from bench import vectors
    committed_vectors.require()
    precision = "binary32" if dtype == np.float32 else "binary64"
    cases = vectors.load(precision)
    D = vectors.directions(cases, precision).astype(dtype)
    P, C, r = cases.P.astype(dtype), cases.C.astype(dtype), cases.r.astype(dtype)
    P, D, C, r = (np.tile(x, (6,) + (1,) * (x.ndim - 1)) for x in (P, D, C, r))  # many blocks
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
    from bench import vectors
    differ = []
    for family in FAMILIES:
        P, D, C, r = inputs(family, dtype, n=40000)
        if len(P) and not same(batch.intersections_stable(P, D, C, r, dtype),
                               jit.intersections_numpy("stable", P, D, C, r, dtype)):
            differ.append(family.__name__)
    precision = "binary32" if dtype == np.float32 else "binary64"
    cases = vectors.load(precision)
    D = vectors.directions(cases, precision).astype(dtype)
    P, C, r = cases.P.astype(dtype), cases.C.astype(dtype), cases.r.astype(dtype)
    P, D, C, r = (np.tile(x, (6,) + (1,) * (x.ndim - 1)) for x in (P, D, C, r))
    if not same(batch.intersections_stable(P, D, C, r, dtype),
                jit.intersections_numpy("stable", P, D, C, r, dtype)):
        differ.append("committed vectors")
    return differ


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_without_the_flush_guard_the_worker_threads_differ(dtype, monkeypatch):
    """The mutant: _flush_safe passing every lane.  The worker threads then give other
    bits than numpy somewhere (a flushed subnormal), so the tests above can fail, and
    the guard is what makes them pass."""
    committed_vectors.require()
    T = jit.types(dtype)
    monkeypatch.setattr(jit, "_flush_safe", lambda *args: T.Bool(True))
    assert flush_differences(dtype) != []
