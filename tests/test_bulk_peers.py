"""The peers' bulk kernels (bench/peer_kernels.py) are the peers' own code: Mitsuba's sphere
step on arrays is tied to the wheel's compiled solve_quadratic and to its scene path, bit
for bit, and what the bulk checker finds in it is shown to be Mitsuba's (spec/09, "A
driver for a renderer"; spec/14)."""
import math

import numpy as np
import pytest

from conformance.bulk import api, grade
from conformance.oracles.mitsuba_oracle import llvm_available

LLVM, LLVM_WHY = llvm_available()
pytestmark = pytest.mark.skipif(not LLVM, reason=LLVM_WHY)


@pytest.fixture(scope="module")
def peers():
    from bench import peer_kernels
    mi, dr = peer_kernels.mitsuba_variant()
    return peer_kernels, mi, dr


def _same(x, y):
    """Equal as binary32 numbers, NaN equal to NaN."""
    x, y = np.float32(x), np.float32(y)
    return (math.isnan(x) and math.isnan(y)) or x.view(np.uint32) == y.view(np.uint32)


def test_solve_quadratic_is_the_wheels(peers):
    """The transcription of math::solve_quadratic against the wheel's own compiled one (the
    scalar_rgb variant's, in binary32) on random and edge coefficients: the linear case, a
    zero b, B = C = 0 (its 0/0, spec/10), negative discriminants, huge and tiny values."""
    peer_kernels, mi, dr = peers
    rng = np.random.default_rng(9)
    coefficients = rng.standard_normal((3, 1500)).astype(np.float32)
    coefficients[:, :500] *= np.float32(2.0) ** rng.integers(-60, 60, (3, 500))
    edges = np.array([[1, 0, 0], [0, 2, -4], [0, 0, 1], [0, 0, 0], [1, 0, -1], [1, 2, 1],
                      [1, 1, 1], [-1, 0, 1], [2, -4, 2], [1e-30, 1, 1], [1e30, 1e30, 1e30]],
                     dtype=np.float32).T
    a, b, c = np.concatenate([coefficients, edges], axis=1)
    found, x0, x1 = (np.asarray(v.numpy()) for v in
                     peer_kernels.solve_quadratic(mi.Float(a), mi.Float(b), mi.Float(c)))
    wheel = mi.scalar_rgb.math.solve_quadratic
    kinds = set()
    for k in range(len(a)):
        want = wheel(float(a[k]), float(b[k]), float(c[k]))
        assert bool(found[k]) == want[0], (k, a[k], b[k], c[k], want, found[k])
        # the roots of an equation without a solution are no answer (a scalar call leaves
        # them -c/b, an array lane the quadratic's NaNs): the sphere drops them unread
        if want[0]:
            assert _same(x0[k], want[1]) and _same(x1[k], want[2]), \
                (k, a[k], b[k], c[k], want, x0[k], x1[k])
        kinds.add((want[0], want[0] and math.isnan(want[1])))
    assert kinds == {(True, False), (False, False), (True, True)}, kinds


def _cases():
    """Binary32 bulk cases of three sphere families: random, and the two near tangency."""
    return [api.draw(family, n, seed=11, precision="binary32")
            for family, n in (("sphere/random", 1000), ("sphere/grazing", 300),
                              ("sphere/just-missing", 300))]


def test_the_kernel_is_mitsubas_scene_path(peers):
    """On each case a one-sphere scene (mi.load_dict) traced by scene.ray_intersect — Embree
    calling the sphere's own code on the binary32 ray — gives si.t equal bit for bit to the
    kernel's first accepted root, and a miss where it accepts none: the near root from
    outside, the far root from inside, and misses all met."""
    peer_kernels, mi, dr = peers
    seen = {"near": 0, "far": 0, "miss": 0}
    for columns in _cases():
        inputs = columns.inputs
        answers = peer_kernels.mitsuba_sphere(inputs)
        o, d = (np.asarray(v.numpy()) for v in peer_kernels.rays(inputs))
        inside = (sum((inputs[f"origin{i}"] - inputs[f"center{i}"]) ** 2 for i in range(3))
                  < inputs["radius"] ** 2)
        for k in range(len(columns)):
            scene = mi.load_dict({"type": "scene", "sphere": {
                "type": "sphere", "radius": float(inputs["radius"][k]),
                "center": [float(inputs[f"center{i}"][k]) for i in range(3)]}})
            # rays from arrays, not literals: one compiled trace serves every scene
            ray = mi.Ray3f(mi.Point3f(o[:, k:k + 1].copy()), mi.Vector3f(d[:, k:k + 1].copy()))
            t = float(scene.ray_intersect(ray).t.numpy()[0])
            if answers["count"][k] == 0:
                assert math.isinf(t), (columns.family, int(columns.serials[k]), t)
                seen["miss"] += 1
            else:
                assert _same(t, answers["value0"][k]), (columns.family, k, t, answers["value0"][k])
                seen["far" if inside[k] else "near"] += 1
    assert min(seen.values()) >= 20, seen


@pytest.mark.parametrize("family, least", [("sphere/random", 300), ("sphere/far-sphere", 50)])
def test_mitsubas_failures_are_its_foot_point_off_for_a_non_unit_direction(peers, family, least):
    """The bulk checker fails Mitsuba's sphere on sphere/random and far-sphere only where the
    direction is not unit (normalize 0), and every failure is one step of Mitsuba's: plane_t =
    dot(-l, d) / norm(d) is the foot's distance, not its parameter, so for |d| != 1
    ray(plane_t) is not the foot of the perpendicular its comment intends and the quadratic
    about it cancels.  With plane_t over squared_norm(d) instead, no case fails."""
    peer_kernels, mi, dr = peers
    columns = api.draw(family, 4000, seed=11, precision="binary32")
    status, _ = grade.graded(columns, grade.answer_arrays(
        columns, peer_kernels.mitsuba_sphere(columns.inputs)))
    failed = status == grade.FAILED
    assert failed.sum() >= least, failed.sum()
    assert (columns.inputs["normalize"][failed] == 0).all()

    def at_the_foot(o, d, center, r):
        radius = dr.sqrt(r * r)
        dot = lambda u, w: peer_kernels.dot(dr, u, w)
        plane_t = dot(center - o, d) / dot(d, d)
        shifted = mi.Ray3f(o, d)(plane_t) - center
        found, near_t, far_t = peer_kernels.solve_quadratic(
            dot(d, d), 2.0 * dot(shifted, d), dot(shifted, shifted) - radius * radius)
        return found, near_t + plane_t, far_t + plane_t

    original = peer_kernels.sphere_roots
    try:
        peer_kernels.sphere_roots = at_the_foot
        answers = peer_kernels.mitsuba_sphere(columns.inputs)
    finally:
        peer_kernels.sphere_roots = original
    status, _ = grade.graded(columns, grade.answer_arrays(columns, answers))
    assert not (status == grade.FAILED).any()


@pytest.mark.slow    # a benchmark run: make check-slow
def test_the_peer_rates_print_each_run(capsys):
    pytest.importorskip("embreex")
    from bench import peer_rates
    assert peer_rates.main(["--count", "500"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(",")[0] for line in lines] == [f"{family} {kernel}" for family, kernel, _
                                                      in peer_rates.RUNS]
    assert all("core-hours" in line for line in lines)
