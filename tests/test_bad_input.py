"""Bad input is refused where it enters, with an error that names the argument."""
import math
from fractions import Fraction

import pytest

from reference import NO_HIT, Plane, PointLight, Ray, Scene, Sphere

BAD_NUMBERS = [math.nan, math.inf, -math.inf]


@pytest.mark.parametrize("bad", BAD_NUMBERS)
@pytest.mark.parametrize("where", range(3))
def test_non_finite_origin_and_direction(bad, where):
    v = [0.0, 0.0, 1.0]
    v[where] = bad
    with pytest.raises(ValueError, match=rf"origin\[{where}\]"):
        Ray(v, (1, 0, 0))
    with pytest.raises(ValueError, match=rf"direction\[{where}\]"):
        Ray((0, 0, 0), v)


@pytest.mark.parametrize("normalize", [True, False])
def test_zero_direction(normalize):
    with pytest.raises(ValueError, match="direction"):
        Ray((0, 0, 0), (0, 0, 0), normalize=normalize)
    with pytest.raises(ValueError, match="direction"):
        Ray((0, 0, 0), (0.0, -0.0, 0.0), normalize=normalize)


@pytest.mark.parametrize("bad", BAD_NUMBERS)
def test_sphere_arguments(bad):
    with pytest.raises(ValueError, match=r"center\[1\]"):
        Sphere((0, bad, 0), 1)
    with pytest.raises(ValueError, match="radius"):
        Sphere((0, 0, 0), bad)


@pytest.mark.parametrize("bad", BAD_NUMBERS)
def test_plane_arguments(bad):
    with pytest.raises(ValueError, match="distance"):
        Plane(bad, (0, 0, 1))
    with pytest.raises(ValueError, match=r"normal\[2\]"):
        Plane(0, (0, 0, bad))


def test_zero_plane_normal():
    with pytest.raises(ValueError, match="normal"):
        Plane(1, (0, 0, 0))


@pytest.mark.parametrize("t", [-1e-300, -1.0, NO_HIT, math.nan, math.inf, -math.inf])
def test_point_at_refuses_negative_or_non_finite_t(t):
    with pytest.raises(ValueError, match="t"):
        Ray((0, 0, 0), (1, 0, 0)).point_at(t)


def test_point_at_says_when_it_was_given_no_hit():
    with pytest.raises(ValueError, match="NO_HIT"):
        Ray((0, 0, 0), (1, 0, 0)).point_at(NO_HIT)


def test_point_at_overflow_is_an_error_not_infinity():
    with pytest.raises(ValueError, match="overflows"):
        Ray((1e308, 0, 0), (1, 0, 0)).point_at(1e308)


def test_scene_refuses_none_and_wrong_kinds():
    scene = Scene()
    with pytest.raises(TypeError, match="obj"):
        scene.add_object(None)
    with pytest.raises(TypeError, match="light"):
        scene.add_light(None)
    with pytest.raises(TypeError, match="obj"):
        scene.add_object(PointLight((0, 0, 0), (1, 1, 1)))
    with pytest.raises(TypeError, match="light"):
        scene.add_light(Sphere((0, 0, 0), 1))


def test_intersection_refuses_what_is_not_a_ray():
    with pytest.raises(TypeError, match="ray"):
        Sphere((0, 0, 0), 1).intersection(((0, 0, 0), (1, 0, 0)))
    with pytest.raises(TypeError, match="ray"):
        Scene().closest_hit(None)


@pytest.mark.parametrize("value, error", [
    ("abc", TypeError), ((1, 2), ValueError), ((1, 2, 3, 4), ValueError),
    (5, TypeError), ((1, "2", 3), TypeError), ((True, 0, 0), TypeError),
    ((10**400, 0, 0), ValueError), ({1, 2, 3}, TypeError), (frozenset((1, 2, 3)), TypeError),
    ({0: 1, 1: 2, 2: 3}, TypeError), ((x for x in (1, 2, 3)), TypeError),
])
def test_vectors_must_be_three_real_numbers(value, error):
    with pytest.raises(error, match="center"):
        Sphere(value, 1)


def test_colors_must_be_non_negative_and_finite():
    with pytest.raises(ValueError, match=r"color\[1\]"):
        Sphere((0, 0, 0), 1, color=(0, -0.1, 0))
    with pytest.raises(ValueError, match=r"color\[0\]"):
        PointLight((0, 0, 0), (math.nan, 0, 0))
    s = Sphere((0, 0, 0), 1)
    with pytest.raises(ValueError, match="color"):
        s.color = (1, 1)
    assert s.color == (0.5, 0.5, 0.5)   # a refused value leaves the old one


def test_normalize_must_be_a_bool():
    with pytest.raises(TypeError, match="normalize"):
        Ray((0, 0, 0), (1, 0, 0), normalize="no")


def test_any_real_number_type_is_accepted_and_rounded_once():
    import numpy as np
    s = Sphere((Fraction(1, 3), np.float32(2.5), 7), np.int64(2))
    assert s.center == (float(Fraction(1, 3)), 2.5, 7.0) and s.radius == 2.0
    assert Ray(np.array([0.0, 0, 0]), [1, 0, 0]).origin == (0.0, 0.0, 0.0)


def test_accessors_have_no_setters():
    s, p, light = Sphere((0, 0, 0), 1), Plane(0, (0, 0, 1)), PointLight((0, 0, 0), (1, 1, 1))
    for obj, name in [(s, "center"), (s, "radius"), (p, "normal"), (p, "distance"),
                      (light, "position"), (light, "color")]:
        with pytest.raises(AttributeError):
            setattr(obj, name, getattr(obj, name))
    r = Ray((0, 0, 0), (1, 0, 0))
    with pytest.raises(AttributeError):
        r.origin = (1, 1, 1)


def test_unordered_collections_are_refused_as_unordered():
    with pytest.raises(TypeError, match=r"direction must be an ordered .* not an unordered set"):
        Ray((0, 0, 0), {1, 2, 3})


def test_ordered_sequences_are_accepted():
    import numpy as np
    from reference import Vec3
    for v in [(1, 2, 3), [1, 2, 3], Vec3(1, 2, 3), range(1, 4), np.array([1, 2, 3])]:
        assert Sphere(v, 1).center == (1.0, 2.0, 3.0)
