"""The batch evaluators against the reference: the same bits at binary64,
binary32 throughout at binary32, and the lab's conventions."""
import math

import numpy as np
import pytest

import committed_vectors
from conformance.bulk import kernels as batch
from conformance.bulk.kernels import plane as bplane
from conformance.bulk.kernels import sphere as bsphere
from conformance.bulk.kernels import vector as bvector
from conformance.precision import BINARY32
from reference import NO_HIT, Plane, Ray, Sphere

RNG_SEED = 20261213


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.int64)


def unit(rng, n):
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


# -- Ray families: each (P, D, C, r) with enough rays to meet every branch --

def family_random(rng, n):
    P = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-3, 4, (n, 1))
    D = rng.standard_normal((n, 3))
    C = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-3, 4, (n, 1))
    r = 10.0 ** rng.uniform(-3, 3, n)
    return P, D, C, r


def family_aimed(rng, n):
    """Rays from near the origin aimed at a sphere, most of them hitting it."""
    C = unit(rng, n) * 10.0 ** rng.uniform(0, 15, (n, 1))
    r = 10.0 ** rng.uniform(-2, 2, n)
    P = rng.standard_normal((n, 3))
    target = C + unit(rng, n) * r[:, None] * rng.uniform(0, 1.5, (n, 1))
    return P, target - P, C, r


def family_grazing(rng, n):
    """Impact parameter r (1 + eps) for eps around 1e-17 ... 1e-3, both signs."""
    C = unit(rng, n) * 10.0 ** rng.uniform(0, 6, (n, 1))
    r = 10.0 ** rng.uniform(-1, 2, n)
    D = unit(rng, n)
    side = np.cross(D, unit(rng, n))
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    eps = rng.choice([-1, 1], n) * 10.0 ** rng.uniform(-17, -3, n)
    P = C + side * (r * (1 + eps))[:, None] - D * (3 * r)[:, None]
    return P, D, C, r


def family_on_surface(rng, n):
    """Origins rounded onto the surface, shadow-ray style, centers far from 0."""
    C = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(0, 8, (n, 1))
    r = 10.0 ** rng.uniform(-2, 3, n)
    u = unit(rng, n)
    P = C + u * r[:, None]
    D = u + rng.standard_normal((n, 3)) * rng.choice([0.1, 1, 10], (n, 1))
    return P, D, C, r


def family_range(rng, n):
    """Directions of huge, tiny and subnormal length (for normalize=False)."""
    P, D, C, r = family_aimed(rng, n)
    exponents = rng.choice([-1074, -1060, -1030, -900, -500, 200, 500, 900, 1000], n)
    D = np.ldexp(D / np.abs(D).max(axis=1, keepdims=True), exponents[:, None])
    return P, D, C, r


def family_grid(rng, n):
    """Small integers: exact tangents, t = 0, rays inside, behind and through."""
    P = rng.integers(-3, 4, (n, 3)).astype(float)
    D = rng.integers(-2, 3, (n, 3)).astype(float)
    D[(D == 0).all(axis=1), 0] = 1.0
    C = rng.integers(-3, 4, (n, 3)).astype(float)
    r = rng.integers(1, 4, n).astype(float)
    return P, D, C, r


def family_overflow(rng, n):
    """P - C, P.P or b*b beyond binary64: the lab's formula overflows."""
    P = rng.choice([-1, 1], (n, 3)) * 10.0 ** rng.uniform(150, 308, (n, 3))
    C = rng.choice([-1, 1], (n, 3)) * 10.0 ** rng.uniform(150, 308, (n, 3))
    D = rng.standard_normal((n, 3))
    r = 10.0 ** rng.uniform(100, 308, n)
    return P, D, C, r


def family_tiny_scene_long_direction(rng, n):
    """A tiny scene seen along a long direction (normalize=False): the roots are
    unscaled by 2**(s - e) far below the smallest power of two the format has
    (binary64 rows: scene 1e-300, |D| 2^100; binary32 rows: 1e-30 and 2^60)."""
    P, D, C, r = family_aimed(rng, n)
    wide = rng.random(n) < 0.5
    scene = np.where(wide, 1e-300, 1e-30) / np.maximum(1.0, np.abs(C).max(axis=1))
    P, C, r = P * scene[:, None], C * scene[:, None], r * scene
    D = np.ldexp(D / np.abs(D).max(axis=1, keepdims=True), np.where(wide, 100, 60)[:, None])
    return P, D, C, r


def family_opposite_ends(rng, n):
    """P and C near the opposite ends of binary64, aimed at each other: P - C
    overflows, the near root is representable (spec/05, 'The top of the range')."""
    C = rng.choice([-1, 1], (n, 3)) * 10.0 ** rng.uniform(307, 308.25, (n, 3))
    P = -C * rng.uniform(0.5, 1, (n, 1))
    D = np.sign(C) + rng.standard_normal((n, 3)) * 0.01
    r = 10.0 ** rng.uniform(306, 308.2, n)
    return P, D, C, r


FAMILIES = [family_random, family_aimed, family_grazing, family_on_surface,
            family_range, family_grid, family_overflow, family_tiny_scene_long_direction,
            family_opposite_ends]


def reference_rays(P, D, normalize):
    return [Ray(p, d, normalize=normalize) for p, d in zip(P.tolist(), D.tolist())]


def reference_sphere(rays, C, r, method):
    out = [getattr(Sphere(c, rr), method)(ray)
           for ray, c, rr in zip(rays, C.tolist(), r.tolist())]
    count, t1, t2 = (np.array(column) for column in zip(*out))
    return count, t1, t2


@pytest.mark.parametrize("normalize", [True, False])
@pytest.mark.parametrize("family", FAMILIES, ids=lambda f: f.__name__)
def test_sphere_binary64_agrees_bit_for_bit(family, normalize):
    rng = np.random.default_rng([RNG_SEED, FAMILIES.index(family), normalize])
    P, D, C, r = family(rng, 3000)
    rays = reference_rays(P, D, normalize)
    Dr = np.array([ray.direction for ray in rays])
    if normalize:
        assert (bits(batch.normalize(D)) == bits(Dr)).all()
    for method, evaluate in [("intersections", batch.intersections_stable),
                             ("intersections_naive", batch.intersections_naive)]:
        want = reference_sphere(rays, C, r, method)
        got = evaluate(P, Dr, C, r, np.float64)
        assert (got[0] == want[0]).all(), method
        assert (bits(got[1]) == bits(want[1])).all(), method
        assert (bits(got[2]) == bits(want[2])).all(), method
        if method == "intersections":
            counts = want[0]
    # the families must reach the branches they are there for
    assert family in (family_overflow, family_range) or (counts > 0).any()


def plane_family(rng, n, exponents=(0, 0, -1070, -600, 600, 1000)):
    N = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-3, 4, (n, 1))
    d = rng.standard_normal(n) * 10.0 ** rng.integers(-3, 4, n)
    P = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-3, 8, (n, 1))
    D = rng.standard_normal((n, 3))
    # a third nearly parallel to the plane, some exactly (D.N = 0, or t = inf)
    nearly = rng.random(n) < 0.3
    D[nearly] = np.cross(N[nearly], unit(rng, int(nearly.sum())))
    D[nearly] += N[nearly] * 10.0 ** rng.uniform(-20, -5, (int(nearly.sum()), 1))
    D /= np.abs(D).max(axis=1, keepdims=True)
    D = np.ldexp(D, rng.choice(exponents, (n, 1)))
    on = rng.random(n) < 0.1       # origins on the plane, where -0.0 appears
    P[on] = 0.0
    d[on] = 0.0
    return P, D, N, d


def plane_bits_agree(P, D, N, d, normalize):
    """The reference's t for each row, after checking the batch gives its bits."""
    rays = reference_rays(P, D, normalize)
    Dr = np.array([ray.direction for ray in rays])
    want = np.array([Plane(dd, nn).intersection(ray)
                     for ray, nn, dd in zip(rays, N.tolist(), d.tolist())])
    got = batch.plane_intersection(P, Dr, N, d, np.float64)
    assert (bits(got) == bits(want)).all()
    return want


@pytest.mark.parametrize("normalize", [True, False])
def test_plane_binary64_agrees_bit_for_bit(normalize):
    rng = np.random.default_rng([RNG_SEED, 99, normalize])
    want = plane_bits_agree(*plane_family(rng, 10000), normalize)
    assert (want == NO_HIT).any() and (want == 0).any() and (want > 0).any()


def plane_range_family(rng, n):
    """plane_family with P (and d) and N scaled by powers of two across binary64's
    range, so that P.N and D.N overflow or underflow in the plain formula."""
    P, D, N, d = plane_family(rng, n, exponents=(0, -500, 500))
    k = rng.choice([-1000, -700, -400, 0, 400, 700, 1000], (n, 1))
    j = rng.choice([-1000, -600, 0, 600, 1000], (n, 1))
    return np.ldexp(P, k), D, np.ldexp(N, j), np.ldexp(d, (k + j)[:, 0])


@pytest.mark.parametrize("normalize", [True, False])
def test_plane_binary64_agrees_bit_for_bit_across_the_range(normalize):
    rng = np.random.default_rng([RNG_SEED, 98, normalize])
    with np.errstate(all="ignore"):
        P, D, N, d = plane_range_family(rng, 5000)
    ok = np.isfinite(P).all(1) & np.isfinite(d) & (N != 0).any(1)
    want = plane_bits_agree(P[ok], D[ok], N[ok], d[ok], normalize)
    assert (want > 1e200).any() and ((want > 0) & (want < 1e-200)).any()


def test_plane_binary32_keeps_dn_in_range():
    """D.N past binary32's largest, or an inexact subnormal: the binary32 answer
    is the binary64 one rounded, to a few ulps (spec/04, 'Range')."""
    f32 = np.float32
    P = np.array([[0, 0, -2.0 ** -130], [0, 0, -1], [0, 0, -2.0 ** -120], [3, 0, -2]], f32)
    D = np.array([[0, 0, 2.0 ** -140 * 1.7], [0, 0, 2.0 ** 100], [0, 0, 2.0 ** -149 * 3],
                  [1, 0, 2.0 ** 120 * 1.3]], f32)
    N = np.array([[0, 0, 1], [0, 0, 2.0 ** 100], [0, 0, 1.3 * 2.0 ** 20], [0, 0, 2.0 ** 30]], f32)
    d = np.array([0, 0, 0, 0], f32)
    got = batch.plane_intersection(P, D, N, d, f32)
    want = np.array([Plane(float(dd), nn.tolist()).intersection(
        Ray(p.tolist(), dv.tolist(), normalize=False)) for p, dv, nn, dd in zip(P, D, N, d)])
    assert np.isfinite(want).all() and (want > 0).all()
    assert (np.abs(got - want) <= 4 * 2.0 ** -24 * want).all()


def test_hypot3_is_cpython_hypot():
    rng = np.random.default_rng(RNG_SEED)
    X = rng.standard_normal((3, 20000)) * 2.0 ** rng.integers(-20, 20, (3, 20000))
    for scale in (1.0, 2.0 ** -1060, 2.0 ** -1000, 2.0 ** 1000):
        Y = X * scale
        want = [math.hypot(*v) for v in Y.T.tolist()]
        assert (bits(batch.hypot3(*Y)) == bits(want)).all()
    special = np.array([[0, 0, 0], [np.inf, 1, np.nan], [np.nan, 1, 2], [-0.0, 3, -4]]).T
    want = [math.hypot(*v) for v in special.T.tolist()]
    np.testing.assert_array_equal(batch.hypot3(*special), want)


# -- binary32: every operation a binary32 operation --

class Tracked(np.ndarray):
    """An array that records the dtype of every operand and result of every numpy call."""
    log = []

    @staticmethod
    def _plain(x):
        if isinstance(x, Tracked):
            return x.view(np.ndarray)
        if isinstance(x, (list, tuple)):
            return type(x)(Tracked._plain(y) for y in x)
        return x

    @staticmethod
    def _wrap(x):
        if isinstance(x, np.ndarray) and not isinstance(x, Tracked):
            return x.view(Tracked)
        if isinstance(x, tuple):
            return tuple(Tracked._wrap(y) for y in x)
        return x

    @classmethod
    def _record(cls, name, operands, result):
        for x in list(operands) + list(result if isinstance(result, tuple) else (result,)):
            if isinstance(x, (np.ndarray, np.generic)):
                cls.log.append((name, np.dtype(x.dtype)))

    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        inputs = self._plain(inputs)
        if "out" in kwargs:
            kwargs["out"] = self._plain(kwargs["out"])
        result = getattr(ufunc, method)(*inputs, **kwargs)
        self._record(ufunc.__name__, inputs, result)
        return self._wrap(result)

    def __array_function__(self, func, types, args, kwargs):
        args, kwargs = self._plain(args), {k: self._plain(v) for k, v in kwargs.items()}
        result = func(*args, **kwargs)
        self._record(func.__name__, list(args) + list(kwargs.values()), result)
        return self._wrap(result)


def floats_seen():
    return {dtype for _, dtype in Tracked.log if dtype.kind == "f"}


@pytest.mark.parametrize("kernel", [bsphere.kernel_stable, bsphere.kernel_naive])
def test_sphere_binary32_never_widens(kernel):
    rng = np.random.default_rng(RNG_SEED)
    P, D, C, r = (np.asarray(x, dtype=np.float32) for x in family_aimed(rng, 500))
    D[:50] = np.ldexp(D[:50], -140)  # subnormal directions take hypot's tiny path
    Tracked.log = []
    args = [bvector.components(x.view(Tracked)) for x in (P, D, C)] + [r.view(Tracked)]
    result = kernel(*args)
    assert Tracked.log, "the tracking array saw no operation"
    assert floats_seen() == {np.dtype(np.float32)}, sorted(set(Tracked.log))
    assert [x.dtype for x in result[1:]] == [np.float32, np.float32]


def test_plane_binary32_never_widens():
    rng = np.random.default_rng(RNG_SEED)
    P, D, N, d = (np.asarray(x, dtype=np.float32)
                  for x in plane_family(rng, 500, exponents=(0, -140, 100)))
    Tracked.log = []
    result = bplane.kernel(*[bvector.components(x.view(Tracked)) for x in (P, D, N)],
                    d.view(Tracked))
    assert floats_seen() == {np.dtype(np.float32)}
    assert result.dtype == np.float32


def test_normalize_binary32_never_widens():
    rng = np.random.default_rng(RNG_SEED)
    D = rng.standard_normal((500, 3)).astype(np.float32)
    D[:20] = np.ldexp(D[:20], -145)
    Tracked.log = []
    unit_rows = bvector.normalized(bvector.components(D.view(Tracked)))
    assert floats_seen() == {np.dtype(np.float32)}
    length = np.sqrt(sum(c.astype(np.float64) ** 2 for c in unit_rows))
    assert np.abs(length - 1).max() < 2 * BINARY32.u


def test_binary32_is_computed_in_binary32():
    """Not binary64 rounded at the end: the lab's binary32 quadratic loses a far
    sphere that its binary64 quadratic still sees (Ray Tracing Gems ch. 7)."""
    n = 1000
    rng = np.random.default_rng(RNG_SEED)
    D = unit(rng, n).astype(np.float32)
    P = np.zeros((n, 3), np.float32)
    C = (D.astype(np.float64) * 1e5).astype(np.float32)
    r = np.float32(1.0)
    for evaluate in (batch.intersections_naive, batch.intersections_stable):
        count32, t32, _ = evaluate(P, D, C, r, np.float32)
        count64, t64, _ = evaluate(P, D, C, r, np.float64)
        assert t32.dtype == np.float32 and t64.dtype == np.float64
        assert (count64 == 2).all()
    # the lab's formula at binary32 misses many (b^2 - 4ac has no digit left)
    assert (batch.intersections_naive(P, D, C, r, np.float32)[0] != 2).mean() > 0.1
    assert (batch.intersections_stable(P, D, C, r, np.float32)[0] == 2).all()


# -- the lab's conventions --

@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("evaluate", [batch.intersections_naive, batch.intersections_stable])
def test_sphere_conventions(evaluate, dtype):
    P = [[0, 0, 0], [0, 1, 0], [1, 0, 0], [5, 0, 0], [0, 0, 0], [3, 0, 0]]
    D = [[1, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [-1, 0, 0], [-1, 0, 0]]
    count, t1, t2 = evaluate(P, D, [2, 0, 0], 1, dtype)
    assert t1.dtype == dtype and t2.dtype == dtype
    np.testing.assert_array_equal(count, [2, 1, 2, 0, 0, 2])
    np.testing.assert_array_equal(t1, [1, 2, 0, NO_HIT, NO_HIT, 0])   # tangent at t = 2
    np.testing.assert_array_equal(t2, [3, NO_HIT, 2, NO_HIT, NO_HIT, 2])
    assert not np.signbit(t1[2]) and not np.signbit(t1[5])            # +0.0


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_sphere_root_beyond_range_is_no_hit(dtype):
    tiny = np.finfo(dtype).tiny
    count, t1, _ = batch.intersections_stable([[0, 0, 0]], [[tiny, 0, 0]], [1e3, 0, 0], 1, dtype)
    assert count[0] == 0 and t1[0] == NO_HIT
    count, t1, _ = batch.intersections_stable([[0, 0, 0]], [[1, 0, 0]], [1e3, 0, 0], 1, dtype)
    assert count[0] == 2


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_plane_conventions(dtype):
    evaluate = batch.plane_intersection
    P = [[0, 0, 0], [0, 0, 0], [0, 0, 5], [0, 0, 1], [0, 0, -3]]
    D = [[0, 0, 1], [1, 0, 0], [0, 0, 1], [0, 0, -1], [0, 0, 1]]
    t = evaluate(P, D, [0, 0, 1], 0, dtype)
    assert t.dtype == dtype
    np.testing.assert_array_equal(t, [0, NO_HIT, NO_HIT, 1, 3])
    assert not np.signbit(t[0])                        # -(0)/1 = -0.0 returned as +0.0
    far = evaluate([[0, 0, 1]], [[1, 0, -np.finfo(dtype).smallest_subnormal]],
                   [0, 0, 1], 0, dtype)
    assert far[0] == NO_HIT                            # t beyond the largest finite


@pytest.mark.parametrize("bad, message", [
    (dict(P=[[0, 0, np.nan]]), "P must be finite"),
    (dict(D=[[0, 0, 0]]), "D must not be the zero vector"),
    (dict(D=[[1, 0]]), "D must have shape"),
    (dict(r=0.0), "r must be > 0"),
    (dict(r=np.inf), "r must be finite"),
    (dict(C=[[1e39, 0, 0]]), "C must be finite"),   # not a binary32 number
])
def test_bad_input_names_the_argument(bad, message):
    args = dict(P=[[0, 0, 0]], D=[[1, 0, 0]], C=[3, 0, 0], r=1.0) | bad
    with pytest.raises(ValueError, match=message):
        batch.intersections_stable(**args, dtype=np.float32)


def test_bad_dtype():
    with pytest.raises(TypeError, match="dtype"):
        batch.intersections_stable([[0, 0, 0]], [[1, 0, 0]], [3, 0, 0], 1.0, np.float16)


def test_slices_and_threads_change_nothing():
    """Over more rays than one slice (batch.chunks), on all threads, the result is
    the whole-array kernel's, and a bad row deep in is reported by its own index."""
    from conformance.bulk.kernels import chunks
    n = 3 * chunks.CHUNK + 123
    rng = np.random.default_rng(RNG_SEED)
    P, D, C, r = family_aimed(rng, n)
    got = batch.intersections_stable(P, D, C, r)
    want = bsphere.kernel_stable(*(bvector.components(x) for x in (P, D, C)), r)
    assert all((bits(g) == bits(w)).all() for g, w in zip(got, want))
    D[n - 5] = 0.0
    with pytest.raises(ValueError, match=f"row {n - 5}"):
        batch.intersections_stable(P, D, C, r)
    P[2 * chunks.CHUNK + 7, 1] = np.nan
    with pytest.raises(ValueError, match=rf"P\[{2 * chunks.CHUNK + 7}, 1\]"):
        batch.intersections_naive(P, D, C, r)


# -- The binary64 slices that skip the scalings (batch.sphere.SAFE_EXPONENT) --

def family_safe_edge(rng, n):
    """Inputs spread over the whole safe range [2**-60, 2**60], with zero
    components, grazing rays and origins on the surface: the cancellations
    that make the smallest intermediates (l_i, r - |l|, c)."""
    k = bsphere.SAFE_EXPONENT[np.float64]
    scale = np.ldexp(1.0, rng.integers(-k + 2, k - 2, n))
    P, D, C, r = family_grazing(rng, n)
    P2, D2, C2, r2 = family_on_surface(rng, n)
    half = rng.random(n) < 0.5
    P, D, C, r = (np.where(half[:, None] if x.ndim == 2 else half, x, y)
                  for x, y in ((P, P2), (D, D2), (C, C2), (r, r2)))
    D = D * np.ldexp(1.0, rng.integers(-k + 2, k - 2, (n, 1)))
    D[rng.random((n, 3)) < 0.2] = 0.0
    D[(D == 0).all(axis=1), 1] = 1.0
    P, C, r = P * scale[:, None], C * scale[:, None], r * scale
    a = np.abs(np.concatenate([D, P - C, r[:, None]], axis=1))
    inside = ((a <= 2.0 ** k) & ((a >= 2.0 ** -k) | (a == 0))).all(axis=1)
    return P[inside], D[inside], C[inside], r[inside]


def family_tiny_scene(rng, n):
    """A scene 2**-530 across: f.f and r*r are subnormal unless scaled."""
    P, D, C, r = family_aimed(rng, n)
    s = np.ldexp(1.0, -530) / np.abs(C).max(axis=1)
    return P * s[:, None], D, C * s[:, None], r * s


def stable_matches_reference(P, D, C, r):
    want = reference_sphere(reference_rays(P, D, False), C, r, "intersections")
    got = batch.intersections_stable(P, D, C, r, np.float64)
    return ((got[0] == want[0]).all() and (bits(got[1]) == bits(want[1])).all()
            and (bits(got[2]) == bits(want[2])).all())


def test_safe_range_skips_the_scalings_with_the_same_bits():
    rng = np.random.default_rng([RNG_SEED, 60])
    P, D, C, r = family_safe_edge(rng, 3000)
    k = bsphere.SAFE_EXPONENT[np.float64]
    assert bsphere.in_safe_range(k, *D.T, *(P - C).T, r)     # the skip is taken
    assert stable_matches_reference(P, D, C, r)


def test_skipping_outside_the_safe_range_would_change_bits(monkeypatch):
    """The range check is what keeps the bits: skip on a scene 2**-530 across
    and they differ; with the check, that slice is scaled and they agree."""
    rng = np.random.default_rng([RNG_SEED, 530])
    P, D, C, r = family_tiny_scene(rng, 2000)
    assert not bsphere.in_safe_range(bsphere.SAFE_EXPONENT[np.float64], *D.T, *(P - C).T, r)
    assert stable_matches_reference(P, D, C, r)
    monkeypatch.setitem(bsphere.SAFE_EXPONENT, np.float64, 600)
    assert not stable_matches_reference(P, D, C, r)


def test_sphere_committed_vectors_bit_for_bit():
    """Every committed sphere case (the range families included: directions
    of length 1e-44 ... 1e38, huge and tiny radii) gives the reference's bits,
    whether its slice skips the scalings or not."""
    from bench import vectors
    committed_vectors.require()
    cases = vectors.load("binary64")
    D = vectors.directions(cases, "binary64")
    rays = [Ray(p, d, normalize=bool(n))
            for p, d, n in zip(cases.P.tolist(), cases.D.tolist(), cases.normalize)]
    assert all(np.array_equal(ray.direction, d) for ray, d in zip(rays, D.tolist()))
    want = reference_sphere(rays, cases.C, cases.r, "intersections")
    k = bsphere.SAFE_EXPONENT[np.float64]
    skipped = set()
    for family in sorted(set(cases.family)):   # a slice per family: some skip the scalings
        m = cases.family == family
        P, C, r = cases.P[m], cases.C[m], cases.r[m]
        got = batch.intersections_stable(P, D[m], C, r, np.float64)
        assert (got[0] == want[0][m]).all(), family
        assert (bits(got[1]) == bits(want[1][m])).all(), family
        assert (bits(got[2]) == bits(want[2][m])).all(), family
        with np.errstate(over="ignore"):    # P - C overflows in the range families: not safe
            safe = bsphere.in_safe_range(k, *D[m].T, *(P - C).T, r)
        if safe:
            skipped.add(family)
    assert "random" in skipped and "direction-scale" not in skipped
