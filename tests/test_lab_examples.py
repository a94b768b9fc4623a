"""The checks the lab itself asks for, and the lab's conventions for intersections()."""
from reference import NO_HIT, Plane, Ray, Sphere


def test_lab_ray_hits_sphere_at_1_0_0():
    ray = Ray((0, 0, 0), (1, 0, 0))
    sphere = Sphere((2, 0, 0), 1)
    assert ray.point_at(sphere.intersection(ray)) == (1.0, 0.0, 0.0)


def test_lab_helper_returns_both_points():
    ray = Ray((0, 0, 0), (1, 0, 0))
    count, t1, t2 = Sphere((2, 0, 0), 1).intersections(ray)
    assert count == 2
    assert ray.point_at(t1) == (1.0, 0.0, 0.0)
    assert ray.point_at(t2) == (3.0, 0.0, 0.0)


def test_lab_formulas_agree_on_the_lab_example():
    ray = Ray((0, 0, 0), (1, 0, 0))
    assert Sphere((2, 0, 0), 1).intersections_naive(ray) == (2, 1.0, 3.0)


def test_two_hits_are_ordered():
    # Ray along -x from (5,0,0): the sphere at the origin is entered at x = 3, left at x = -3.
    count, t1, t2 = Sphere((0, 0, 0), 3).intersections(Ray((5, 0, 0), (-1, 0, 0)))
    assert (count, t1, t2) == (2, 2.0, 8.0)


def test_one_hit_is_in_t1():
    # From the centre, only the exit point (t = r) is ahead of the ray.
    assert Sphere((0, 0, 0), 2).intersections(Ray((0, 0, 0), (0, 1, 0))) == (1, 2.0, NO_HIT)


def test_no_hit_sets_both_to_no_hit():
    assert Sphere((0, 0, 0), 1).intersections(Ray((0, 5, 0), (1, 0, 0))) == (0, NO_HIT, NO_HIT)


def test_sphere_behind_the_ray_is_no_hit():
    assert Sphere((-4, 0, 0), 1).intersections(Ray((0, 0, 0), (1, 0, 0))) == (0, NO_HIT, NO_HIT)


def test_intersection_is_t1():
    sphere, ray = Sphere((0, 0, 10), 2), Ray((0, 0, 0), (0, 0, 1))
    assert sphere.intersection(ray) == sphere.intersections(ray)[1] == 8.0


def test_plane_formula():
    # z = 3 is X.(0,0,1) - 3 = 0; from the origin straight up, t = 3.
    assert Plane(-3, (0, 0, 1)).intersection(Ray((0, 0, 0), (0, 0, 1))) == 3.0
    # Going down, the plane is behind: no hit.
    assert Plane(-3, (0, 0, 1)).intersection(Ray((0, 0, 0), (0, 0, -1))) == NO_HIT


def test_normalize_false_measures_t_in_units_of_the_direction():
    sphere = Sphere((10, 0, 0), 1)
    assert sphere.intersection(Ray((0, 0, 0), (4, 0, 0))) == 9.0
    assert sphere.intersection(Ray((0, 0, 0), (4, 0, 0), normalize=False)) == 2.25


def test_normalized_direction_is_unit():
    ray = Ray((1, 2, 3), (3, 4, 12))
    assert ray.direction == (3 / 13, 4 / 13, 12 / 13)
    assert Ray((1, 2, 3), (3, 4, 12), normalize=False).direction == (3.0, 4.0, 12.0)


def test_normals():
    assert Sphere((1, 1, 1), 2).normal_at((1, 3, 1)) == (0.0, 1.0, 0.0)
    assert Plane(0, (0, 0, 5)).normal_at((7, 8, 0)) == (0.0, 0.0, 1.0)


def test_default_color_is_gray_and_can_be_set():
    s = Sphere((0, 0, 0), 1)
    assert s.color == (0.5, 0.5, 0.5)
    s.color = (1, 0, 0)
    assert s.color == (1.0, 0.0, 0.0) and s.color_at((1, 0, 0)) == (1.0, 0.0, 0.0)
    assert Plane(0, (0, 1, 0), color=(0, 0, 1)).color_at((3, 0, 3)) == (0.0, 0.0, 1.0)


def test_lab_formula_with_an_underflowing_direction_reports_a_miss_not_a_traceback():
    # D.D = 2**-1400 underflows to 0: the lab's roots are -b/0, which IEEE
    # arithmetic makes infinite, so the lab's formula finds no valid root.
    ray = Ray((0, 0, 0), (2.0 ** -700, 0, 0), normalize=False)
    assert Sphere((2, 0, 0), 1).intersections_naive(ray) == (0, NO_HIT, NO_HIT)
    # The stable formulation scales D first and finds the hits at 2**700 and 3 * 2**700.
    assert Sphere((2, 0, 0), 1).intersections(ray) == (2, 2.0 ** 700, 3 * 2.0 ** 700)
