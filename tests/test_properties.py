"""Properties of the reference that hold for every input, searched for by hypothesis.

The bounds are backward-error bounds: a backward-stable computation returns
the exact hit of inputs perturbed by a few units of roundoff, so the computed
point is within a few u of the *scale* of the inputs from the true surface
(32 u of it here: a few u per operation, about a dozen operations).
"""
import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference import NO_HIT, Plane, Ray, Scene, Sphere

u = 2.0 ** -53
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
