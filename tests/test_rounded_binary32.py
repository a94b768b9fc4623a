"""The binary32 rung of spec/15 ("Binary32 answers, mostly in binary32") on fresh rays.

tests/test_rounded.py and tests/test_batch_jit_rounds_once.py hold the numpy and
the compiled evaluators to the reference on the committed vectors; here the rays
are fresh draws of every sphere family that draws binary32 cases
(conformance/generator/fresh.py, the soak's draws), and:

* the rung's answers are the exact roots rounded once (the exact rung's, which
  shares nothing with the rung's arithmetic) wherever it settles;
* numpy's and the compiled evaluators' answers and rungs are the reference's,
  bit for bit, on Dr.Jit's worker threads (which flush subnormals) and on the
  calling thread alone;
* slow (`make check-rounded`): the rung alone, numpy against compiled, on
  SCENERY_RUNG32_RAYS fresh rays (10**7 by default), both thread kinds, and the
  reference and the exact rung on a sample.
"""
import math
import os

import drjit as dr
import numpy as np
import pytest

from conformance.bulk.kernels import jit_rounds_once, rounds_once, rounds_once32
from conformance.generator import fresh
from reference import rounded
from reference.vector import Vec3

SEED = 21
FAMILIES = [f for f in fresh.drawable("binary32") if f.operation == "sphere"]


def draws(family, serials):
    """(P, D, C, r, normalize): the fresh cases' inputs rounded to binary32, as binary64 arrays;
    the draws binary32 cannot hold (a non-finite or zero D, a zero r) left out."""
    rows = [fresh.spec(family, SEED, s).inputs for s in serials]
    with np.errstate(over="ignore"):
        P, D, C = (np.array([x[k] for x in rows], np.float32).astype(np.float64) for k in "PDC")
        r = np.array([x["r"] for x in rows], np.float32).astype(np.float64)
    normalize = np.array([x["normalize"] for x in rows])
    ok = (np.isfinite(P).all(1) & np.isfinite(D).all(1) & np.isfinite(C).all(1) & (D != 0).any(1)
          & np.isfinite(r) & (r > 0))
    return P[ok], D[ok], C[ok], r[ok], normalize[ok]


@pytest.fixture(scope="module")
def rays():
    out = [draws(f, range(1, 601)) for f in FAMILIES]
    return tuple(np.concatenate([x[i] for x in out]) for i in range(5))


def vec(x):
    return Vec3(*map(float, x))


def test_the_rung_settles_the_exact_roots_rounded_once(rays):
    """Wherever reference.rounded.binary32_roots answers, it answers the exact rung's roots,
    and it answers most fresh rays that hit twice."""
    P, D, C, r, normalize = rays
    settled = wrong = 0
    for i in range(0, len(r), 3):
        args = (vec(P[i]), vec(D[i]), vec(C[i]), float(r[i]), bool(normalize[i]))
        roots = rounded.binary32_roots(*args)
        if roots is None:
            continue
        settled += 1
        exact = rounded.exact_roots(*args, "binary32")
        if [t if t >= 0 else -math.inf for t in roots] != exact:
            wrong += 1
    assert wrong == 0
    assert settled > len(r) / 3 / 3


def same(a, b):
    (c0, x0, y0), p0 = a
    (c1, x1, y1), p1 = b
    return ((c0 == c1).all() and x0.tobytes() == x1.tobytes() and y0.tobytes() == y1.tobytes()
            and (p0 == p1).all())


def check_fresh(rays):
    P, D, C, r, normalize = rays
    want = rounds_once.solve(P, D, C, r, normalize, "binary32")
    got = jit_rounds_once.solve(P, D, C, r, normalize, "binary32")
    assert same(want, got)
    (count, t1, t2), codes = want
    differ = [i for i in range(0, len(r), 7)
              if rounded.solve(P[i].tolist(), D[i].tolist(), C[i].tolist(), float(r[i]),
                               bool(normalize[i]), "binary32")
              != ((int(count[i]), float(t1[i]), float(t2[i])), rounds_once.RUNGS[codes[i]])]
    assert differ == []
    return codes


def test_fresh_rays_bit_for_bit_on_the_worker_threads(rays):
    """Every family's fresh rays, six copies (many blocks on both worker threads): numpy's
    answers and rungs, which are the reference's; the binary32 rung settles most of them."""
    copies = tuple(np.concatenate([x] * 6) for x in rays)
    codes = check_fresh(copies)
    assert (codes == rounds_once.RUNGS.index("binary32")).mean() > 0.4


def test_fresh_rays_bit_for_bit_on_the_calling_thread(rays, ieee_threads):
    check_fresh(rays)


def rung_alone(P, D, C, r, normalize):
    """(settled, near, far) of the compiled binary32 rung on the lanes it covers, and numpy's
    rung on every lane: both as numpy arrays."""
    settled, roots = rounds_once32.binary32_roots(*(tuple(v[:, i] for i in range(3)) for v in (P, D, C)),
                                                  r, normalize)
    args = jit_rounds_once.to_jit(P, D, C, r, normalize, "binary32")
    with dr.scoped_set_flag(dr.JitFlag.FastMath, False):
        (count, t1, t2), ok, covered = jit_rounds_once.kernel_binary32_rung(*args)
        dr.eval(count, t1, t2, ok, covered)
    covered = np.array(covered)
    answers = rounds_once.lab_convention(*(x.astype(np.float32) for x in roots), settled, settled)
    return covered, np.array(ok), settled, (np.array(count), np.array(t1), np.array(t2)), answers


def compare_rung(P, D, C, r, normalize):
    """The compiled rung settles exactly the covered lanes numpy's settles, with its bits."""
    covered, ok, settled, got, want = rung_alone(P, D, C, r, normalize)
    assert (ok == (settled & covered)).all()
    for x, y in zip(got, want):
        assert x[ok].tobytes() == y[ok].astype(x.dtype).tobytes()
    return covered.mean(), settled.mean()


@pytest.mark.parametrize("threads", ["worker", "calling"])
def test_the_compiled_rung_alone_is_numpys(rays, threads, request):
    if threads == "calling":
        request.getfixturevalue("ieee_threads")
    covered, settled = compare_rung(*(np.concatenate([x] * 4) for x in rays))
    assert covered > 0.7      # (far spheres and tiny radii spread past _flush_safe's 2**29)


def shared_sphere_subnormal_origins(n=200_000):
    """Rays at one tiny sphere (center and radius about 2**-90, shared by every ray) from
    origins whose x is subnormal: binary32's P_x - C_x loses P_x, the rung's binary64 f does
    not, and a flushing thread reads P_x as 0."""
    rng = np.random.default_rng(5)
    s = np.float32(2.0 ** -90)
    C = np.array([[1.0, 1.3, -0.7]], np.float32) * s
    P = (C + rng.uniform(-3, 3, (n, 3)).astype(np.float32) * s).astype(np.float32)
    P[:, 0] = rng.uniform(-1, 1, n).astype(np.float32) * np.float32(2.0 ** -127)
    aim = (C + rng.uniform(-2.5, 2.5, (n, 3)).astype(np.float32) * s).astype(np.float32)
    D = ((aim - P) * np.float32(2.0 ** 30)).astype(np.float32)
    return P, D, C, np.array([2.5 * s], np.float32), np.zeros(n, dtype=bool)


@pytest.mark.parametrize("threads", ["worker", "calling"])
def test_a_shared_sphere_with_subnormal_origins(threads, request):
    """The rung forms f = P - C again in binary64, where a subnormal P_i is kept: on a
    shared sphere, whose guard does not ask P, the rung itself leaves such lanes uncovered."""
    if threads == "calling":
        request.getfixturevalue("ieee_threads")
    compare_rung(*shared_sphere_subnormal_origins())


@pytest.mark.slow
def test_ten_million_fresh_rays():
    """SCENERY_RUNG32_RAYS fresh rays (10**7 by default) spread over the families, in blocks:
    the compiled rung is numpy's on both thread kinds, and on a sample the reference's, and
    the exact roots rounded once."""
    total = int(os.environ.get("SCENERY_RUNG32_RAYS", 10 ** 7))
    per = -(-total // len(FAMILIES))
    block = 200_000
    count = dr.thread_count()
    seen = 0
    for family in FAMILIES:
        for start in range(1, per + 1, block):
            P, D, C, r, normalize = draws(family, range(start, min(start + block, per + 1)))
            compare_rung(P, D, C, r, normalize)
            dr.set_thread_count(0)
            try:
                compare_rung(P, D, C, r, normalize)
            finally:
                dr.set_thread_count(count)
            _, roots = rounds_once32.binary32_roots(
                *(tuple(v[:, i] for i in range(3)) for v in (P, D, C)), r, normalize)
            for i in range(0, len(r), 997):
                args = (vec(P[i]), vec(D[i]), vec(C[i]), float(r[i]), bool(normalize[i]))
                want = rounded.binary32_roots(*args)
                got = [float(t[i]) for t in roots]
                assert (want is None and all(map(math.isnan, got))) or want == got
                if want is not None:
                    assert [t if t >= 0 else -math.inf for t in want] == rounded.exact_roots(*args, "binary32")
            seen += len(r)
    assert seen >= 0.99 * total


def vector_rays():
    """The committed binary32 sphere cases' inputs, six copies (many blocks)."""
    from conformance import suite
    cases = [c for c in suite.load().cases.values() if c.file == "sphere" and "binary32" in c.results]
    ray, sphere = [c.input["ray"] for c in cases], [c.input["sphere"] for c in cases]
    arrays = (np.array([x["origin"] for x in ray]), np.array([x["direction"] for x in ray]),
              np.array([x["center"] for x in sphere]), np.array([x["radius"] for x in sphere]),
              np.array([x["normalize"] for x in ray]))
    return tuple(np.concatenate([x] * 6) for x in arrays)


def test_without_its_flush_guard_the_compiled_rung_differs(rays, monkeypatch):
    """The mutant: every lane covered (jit._flush_safe passing all, the least scale
    exponent the common path's own).  On the worker threads the compiled rung then
    settles some lane numpy's does not, or with other bits: the guard is what makes
    the tests above pass."""
    from conformance.bulk.kernels import jit
    T = jit.types(np.float32)
    monkeypatch.setattr(jit, "_flush_safe", lambda *args: [])
    monkeypatch.setattr(T, "least_exponent", 2 - T.bias)
    failed = []
    for name, arrays in (("fresh", tuple(np.concatenate([x] * 4) for x in rays)),
                         ("vectors", vector_rays())):
        try:
            compare_rung(*arrays)
        except AssertionError:
            failed.append(name)
    assert failed != []
