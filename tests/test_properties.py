"""Properties of the reference that hold for every input, searched for by hypothesis.

The bounds are backward-error bounds: a backward-stable computation returns
the exact hit of inputs perturbed by a few units of roundoff, so the computed
point is within a few u of the *scale* of the inputs from the true surface
(32 u of it here: a few u per operation, about a dozen operations).
"""
import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from conformance.precision import BINARY64
from reference import NO_HIT, Plane, Ray, Scene, Sphere

u = BINARY64.u
coordinate = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
point = st.tuples(coordinate, coordinate, coordinate)
direction = point.filter(lambda d: math.hypot(*d) > 1e-3)
radius = st.floats(1e-2, 1e3)


def norm(v):
    return math.hypot(*v)


@settings(max_examples=400, deadline=None)
@given(point, direction, point, radius)
def test_sphere_hits_lie_on_the_sphere(P, D, C, r):
    ray, sphere = Ray(P, D), Sphere(C, r)
    count, t1, t2 = sphere.intersections(ray)
    for t in (t1, t2)[:count]:
        X = ray.point_at(t)
        scale = norm(P) + norm(C) + r + t
        distance_off = abs(norm([X[i] - C[i] for i in range(3)]) - r)
        assert distance_off <= 32 * u * scale


@settings(max_examples=400, deadline=None)
@given(point, direction, point, radius)
def test_sphere_conventions(P, D, C, r):
    ray, sphere = Ray(P, D), Sphere(C, r)
    count, t1, t2 = sphere.intersections(ray)
    assert count in (0, 1, 2)
    assert sphere.intersection(ray) == t1
    if count == 2:
        assert 0 <= t1 <= t2
    if count == 1:
        assert t1 >= 0 and t2 == NO_HIT
    if count == 0:
        assert t1 == t2 == NO_HIT


@settings(max_examples=400, deadline=None)
@given(point, point, radius)
def test_a_ray_aimed_at_the_centre_from_outside_always_hits(P, C, r):
    f = [P[i] - C[i] for i in range(3)]
    assume(norm(f) > r)
    ray = Ray(P, [-x for x in f])
    t = Sphere(C, r).intersection(ray)
    assert t != NO_HIT
    # ... and it hits the near side: about |f| - r along the ray.
    assert abs(t - (norm(f) - r)) <= 32 * u * (norm(P) + norm(C) + r)


@settings(max_examples=400, deadline=None)
@given(point, direction, point.filter(lambda n: norm(n) > 1e-3), coordinate)
def test_plane_hits_lie_on_the_plane(P, D, N, d):
    ray, plane = Ray(P, D), Plane(d, N)
    t = plane.intersection(ray)
    assert t == NO_HIT or t >= 0
    if t != NO_HIT:
        X = ray.point_at(t)
        residual = abs(sum(X[i] * N[i] for i in range(3)) + d)
        assert residual <= 32 * u * (norm(N) * (norm(P) + t) + abs(d))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(point, radius), min_size=1, max_size=6), point, direction)
def test_closest_hit_is_the_smallest_valid_t(spheres, P, D):
    scene, ray = Scene(), Ray(P, D)
    for C, r in spheres:
        scene.add_object(Sphere(C, r))
    ts = [obj.intersection(ray) for obj in scene.objects]
    valid = [t for t in ts if t != NO_HIT]
    hit = scene.closest_hit(ray)
    if not valid:
        assert hit is None
    else:
        assert hit.t == min(valid) and hit.index == ts.index(min(valid))


# -- the whole binary64 range: a well-conditioned case scaled by 2**k -----------
# The sphere's and the plane's equations are unchanged when every length
# (P, C, r; or P and d/|N|) is multiplied by 2**k, and t is multiplied by it
# too.  Both formulations work on power-of-two-scaled numbers (spec/04,
# 'Range'; spec/05, 'The top of the range'), so the computed t scales exactly
# while it stays a normal number, and the count never changes.
small = st.integers(-64, 64).map(lambda i: i / 8)
small_point = st.tuples(small, small, small)
exponent_k = st.integers(-1060, 1020)


def scale(v, k):
    return tuple(math.ldexp(x, k) for x in v)


def scales_exactly(t, t_k, k):
    """t_k = t * 2**k, exactly where that is a normal number, else to one ulp of 0
    (a subnormal t is rounded twice: spec/04) and no hit past the range."""
    if t == NO_HIT:
        return t_k == NO_HIT
    exact = math.ldexp(t, k) if math.ldexp(t, k - 1) < 2.0 ** 1023 else math.inf
    if exact == math.inf:
        return t_k == NO_HIT
    return abs(t_k - exact) <= (0 if exact >= 2.0 ** -1022 else 2.0 ** -1074)


@settings(max_examples=400, deadline=None)
@given(small_point, small_point.filter(any), small_point, st.integers(1, 32), exponent_k)
def test_sphere_scaled_across_the_range(P, D, C, r8, k):
    r = r8 / 8
    count, t1, t2 = Sphere(C, r).intersections(Ray(P, D))
    count_k, t1_k, t2_k = Sphere(scale(C, k), math.ldexp(r, k)).intersections(Ray(scale(P, k), D))
    assume(math.ldexp(max(t1, t2, 1.0), k) < 2.0 ** 1023)  # a root past the range drops out
    assume(min((t for t in (t1, t2) if t > 0), default=1.0) * 2.0 ** k >= 2.0 ** -1022 or count == 0)
    assert count_k == count
    assert scales_exactly(t1, t1_k, k) and scales_exactly(t2, t2_k, k)


@settings(max_examples=400, deadline=None)
@given(small_point, small_point.filter(any), small_point.filter(any), small,
       exponent_k, st.integers(-1000, 1000), st.integers(-1000, 1000))
def test_plane_scaled_across_the_range(P, D, N, d, k, j, i):
    # lengths by 2**k, (N, d) by 2**j, an unnormalized D by 2**i (t by 2**-i)
    assume(abs(i + k) <= 1010 and abs(j + k) <= 1010)
    t = Plane(d, N).intersection(Ray(P, D, normalize=False))
    plane_k = Plane(math.ldexp(d, j + k), scale(N, j))
    t_k = plane_k.intersection(Ray(scale(P, k), scale(D, i + k), normalize=False))
    assume(all(abs(x) == 0 or 2.0 ** -1022 <= abs(x) for x in scale(D, i + k) + scale(N, j)))
    assert scales_exactly(t, t_k, -i)
