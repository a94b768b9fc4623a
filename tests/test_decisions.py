"""Every decision of spec/08-decisions.md, in its order."""
import math

import pytest

from reference import NO_HIT, Plane, PointLight, Ray, Scene, Sphere


def test_1_tangent_ray_is_one_intersection():
    # The line y = 1 touches the unit sphere at (0, 1, 0), four units along.
    ray = Ray((-4, 1, 0), (1, 0, 0))
    assert Sphere((0, 0, 0), 1).intersections(ray) == (1, 4.0, NO_HIT)
    assert Sphere((0, 0, 0), 1).intersections_naive(ray) == (1, 4.0, NO_HIT)


def test_2_t_zero_is_a_hit():
    sphere = Sphere((0, 0, 0), 5)
    # (3, 4, 0) is on the sphere; pointing inward, the other hit is at the antipode
    # of the chord: the ray along -x re-exits at (-3, 4, 0), six units on.
    assert sphere.intersections(Ray((3, 4, 0), (-1, 0, 0))) == (2, 0.0, 6.0)
    # Pointing outward, the surface point itself is the only hit.
    assert sphere.intersections(Ray((3, 4, 0), (1, 0, 0))) == (1, 0.0, NO_HIT)
    assert Plane(-2, (1, 0, 0)).intersection(Ray((2, 5, 5), (1, 1, 0))) == 0.0


def test_2_negative_zero_is_returned_as_positive_zero():
    count, t1, _ = Sphere((0, 0, 0), 5).intersections(Ray((3, 4, 0), (1, 0, 0)))
    assert str(t1) == "0.0"


def test_3_sphere_normal_points_outward():
    assert Sphere((0, 0, 0), 2).normal_at((0, 0, -2)) == (0.0, 0.0, -1.0)


def test_4_plane_normal_is_kept_as_given_and_normal_at_is_unit():
    plane = Plane(-6, (0, 0, 2))      # 2z - 6 = 0: the plane z = 3, not z = 6
    assert plane.normal == (0.0, 0.0, 2.0) and plane.distance == -6.0
    assert plane.normal_at((0, 0, 3)) == (0.0, 0.0, 1.0)
    assert plane.intersection(Ray((0, 0, 0), (0, 0, 1))) == 3.0
    # The same plane scaled by -1 is the same plane; the normal flips.
    flipped = Plane(6, (0, 0, -2))
    assert flipped.intersection(Ray((0, 0, 0), (0, 0, 1))) == 3.0
    assert flipped.normal_at((0, 0, 3)) == (0.0, 0.0, -1.0)


@pytest.mark.parametrize("radius", [0, -1, -0.0])
def test_5_radius_must_be_positive(radius):
    with pytest.raises(ValueError, match="radius"):
        Sphere((0, 0, 0), radius)


def test_6_ties_go_to_the_first_added():
    scene = Scene()
    scene.add_object(Sphere((0, 0, 5), 1, color=(1, 0, 0)))
    scene.add_object(Sphere((0, 0, 5), 1, color=(0, 1, 0)))  # coincident
    hit = scene.closest_hit(Ray((0, 0, 0), (0, 0, 1)))
    assert (hit.index, hit.t) == (0, 4.0)
    # A sphere resting on the plane z = 0, hit at the contact point from below.
    scene = Scene()
    scene.add_object(Plane(0, (0, 0, 1)))
    scene.add_object(Sphere((0, 0, 1), 1))
    hit = scene.closest_hit(Ray((0, 0, -2), (0, 0, 1)))
    assert (hit.index, hit.t) == (0, 2.0)


def test_6_closest_hit_picks_the_smallest_t_not_the_first():
    scene = Scene()
    scene.add_object(Sphere((0, 0, 10), 1))
    scene.add_object(Sphere((0, 0, 5), 1))
    scene.add_object(Sphere((0, 10, 0), 1))   # missed: NO_HIT must not win
    hit = scene.closest_hit(Ray((0, 0, 0), (0, 0, 1)))
    assert (hit.index, hit.t) == (1, 4.0) and hit.object is scene.objects[1]


def test_6_empty_scene_and_all_misses_give_none():
    scene = Scene()
    assert scene.closest_hit(Ray((0, 0, 0), (1, 0, 0))) is None
    scene.add_object(Sphere((0, 0, -5), 1))
    assert scene.closest_hit(Ray((0, 0, 0), (1, 0, 0))) is None


def test_7_normal_at_off_the_surface():
    assert Sphere((0, 0, 0), 1).normal_at((0, 3, 0)) == (0.0, 1.0, 0.0)
    assert Plane(0, (0, 3, 4)).normal_at((9, 9, 9)) == (0.0, 0.6, 0.8)
    with pytest.raises(ValueError, match="center"):
        Sphere((1, 2, 3), 1).normal_at((1, 2, 3))


def test_8_ray_in_the_plane_is_no_hit():
    assert Plane(0, (0, 0, 1)).intersection(Ray((1, 2, 0), (1, 1, 0))) == NO_HIT
    assert Plane(0, (0, 0, 1)).intersection(Ray((1, 2, 7), (1, 1, 0))) == NO_HIT


def test_10_t_beyond_binary64_is_no_hit():
    # D.N = 2**-1074 (the smallest subnormal) and a numerator of 1: t = 2**1074.
    ray = Ray((0, 0, -1), (0.5, 0, 5e-324), normalize=False)
    assert Plane(0, (0, 0, 1)).intersection(ray) == NO_HIT


def test_11_no_hit_is_minus_one():
    assert NO_HIT == -1.0 and isinstance(NO_HIT, float)


def test_lights_hold_position_and_color():
    light = PointLight((1, 2, 3), (2, 2, 2))
    assert light.position == (1.0, 2.0, 3.0) and light.color == (2.0, 2.0, 2.0)
    scene = Scene()
    scene.add_light(light)
    assert scene.lights == (light,)


def test_plane_keeps_a_tiny_direction_component_that_meets_a_large_normal():
    # D.N = 2**-100 exactly, although D's largest component is 2**1000.
    ray = Ray((0, 0, -1), (2.0**1000, 0, 2.0**-100), normalize=False)
    assert Plane(0, (0, 0, 1)).intersection(ray) == 2.0**100


def test_1_two_roots_that_round_to_the_same_t_are_one_intersection():
    # A sphere of radius 2**-30 seen from 2**20 away, aimed 2**-60 inside its
    # rim: the exact roots are 2**20 -+ about 2**-44.5, distinct, and both
    # round to 2**20 (the doubles near 2**20 are 2**-33 apart).
    r = 2.0 ** -30
    ray = Ray((-(2.0 ** 20), r * (1 - 2.0 ** -30), 0), (1, 0, 0))
    count, t1, t2 = Sphere((0, 0, 0), r).intersections(ray)
    assert (count, t1, t2) == (1, 2.0 ** 20, NO_HIT)


def test_10_a_far_root_past_binary64_leaves_one_intersection():
    # P - C = -2e308 overflows; the near root 1e308 is representable, the far
    # root 3e308 is not (the example of spec/05, 'The top of the range').
    ray = Ray((-1e308, 0, 0), (1, 0, 0))
    assert Sphere((1e308, 0, 0), 1e308).intersections(ray) == (1, 1e308, NO_HIT)


def test_12_point_at_negative_zero_is_the_origin():
    X = Ray((1, -2, 3), (0, -1, 0)).point_at(-0.0)
    assert X == (1.0, -2.0, 3.0) and all(math.copysign(1, c) == math.copysign(1, o)
                                          for c, o in zip(X, (1, -2, 3)))


def test_13_a_point_past_binary64_is_an_error():
    with pytest.raises(ValueError, match="overflows"):
        Ray((-1e308, 0, 0), (-1, 0, 0)).point_at(1e308)


def test_14_a_bad_object_is_refused_before_it_reaches_a_scene():
    scene = Scene()
    scene.add_object(Sphere((0, 0, 5), 1))
    with pytest.raises(ValueError, match="radius"):
        scene.add_object(Sphere((0, 0, 9), 0))
    with pytest.raises(ValueError, match="normal"):
        scene.add_object(Plane(1, (0, 0, 0)))
    assert len(scene.objects) == 1


def test_1_merged_roots_have_the_smaller_roots_point_and_normal():
    # As above: both roots round to 2**20, and the point and normal are those at t1.
    r = 2.0 ** -30
    ray = Ray((-(2.0 ** 20), r * (1 - 2.0 ** -30), 0), (1, 0, 0))
    sphere = Sphere((0, 0, 0), r)
    count, t1, _ = sphere.intersections(ray)
    X = ray.point_at(t1)
    assert count == 1 and X == (0.0, ray.origin.y, 0.0)
    assert sphere.normal_at(X) == (0.0, 1.0, 0.0)


def test_plane_far_from_the_origin_gives_the_same_t_as_its_unit_twin():
    # P.N = 1e400 overflows in the plain formula (spec/04, 'Range').
    ray = Ray((1e200, 0, 0), (-1, 0, 0))
    assert Plane(0, (1e200, 0, 0)).intersection(ray) == 1e200
    assert Plane(0, (1, 0, 0)).intersection(ray) == 1e200
    # ... and at the bottom: P.N = 1e-400 underflows in the plain formula.
    ray = Ray((1e-200, 0, 0), (-1, 0, 0))
    assert Plane(0, (1e-200, 0, 0)).intersection(ray) == 1e-200


def test_sphere_normal_between_the_ends_of_the_range():
    assert Sphere((1e308, 0, 0), 1e308).normal_at((-1e308, 0, 0)) == (-1.0, 0.0, 0.0)
    assert Sphere((0, 0, 0), 5e-324).normal_at((0, -5e-324, 0)) == (0.0, -1.0, 0.0)
