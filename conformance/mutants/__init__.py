"""Deliberately wrong variants of the reference: the suite must catch every one.

Each mutant is the reference with one change, made by patching a *copy* of
one of its functions: the function's source (from the tangled reference/,
never edited) with one snippet replaced, compiled into a subclass of the
reference class.  A snippet that no longer occurs exactly once in the
reference makes building the mutant fail loudly, so a change to the spec
cannot silently turn a mutant into the reference.
tests/test_mutants.py runs them all through the runner's grading.
"""
import inspect
import textwrap
from typing import Callable, NamedTuple

import reference
from reference import plane, ray, scene, sphere

from ..clients.python.adapter import Kit


class MutantError(Exception):
    """The reference no longer contains what a mutant changes."""


def patched(function, old, new, **names):
    """A copy of `function` with `old` replaced by `new` (exactly one occurrence).

    `names` replaces globals the copy sees (to make it call another patched
    function).  A zero-argument super() is bound to the function's class.
    """
    source = textwrap.dedent(inspect.getsource(function))
    if old and source.count(old) != 1:
        raise MutantError(f"{function.__qualname__}: {old!r} occurs {source.count(old)} times, not once")
    source = source.replace(old, new)
    owner = function.__qualname__.rpartition(".")[0]
    if owner:
        source = source.replace("super()", f"super({owner}, self)")
    namespace = dict(function.__globals__, **names)
    exec(compile(source, f"<mutant of {function.__qualname__}>", "exec"), namespace)
    return namespace[function.__name__]


def rebound(function, **names):
    """A copy of `function`, unchanged, that sees `names` in place of its globals."""
    return patched(function, "", "", **names)


def subclass(base, **methods):
    return type(f"Mutant{base.__name__}", (base,), methods)


class Mutant(NamedTuple):
    name: str
    description: str
    kit: Callable[[], Kit]
    targets: tuple     # the vector files (operations) whose cases can catch it


def _tangent_twice():
    # Both halves of decision 1 undone: the double root returned twice, and kept twice.
    convention = patched(sphere.lab_convention, "if len(valid) == 2 and valid[0] == valid[1]:", "if False:")
    stable = patched(sphere.intersections_stable,
                     "roots = (-b / (2 * a),)", "roots = (-b / (2 * a), -b / (2 * a))",
                     lab_convention=convention)
    return Kit(Sphere=subclass(reference.Sphere,
                               intersections=lambda self, r: stable(r, self.center, self.radius)))


def _sphere_negative_t():
    convention = patched(sphere.lab_convention, "if 0 <= t < math.inf", "if t < math.inf")
    stable = rebound(sphere.intersections_stable, lab_convention=convention)
    return Kit(Sphere=subclass(reference.Sphere,
                               intersections=lambda self, r: stable(r, self.center, self.radius)))


def _plane_negative_t():
    return Kit(Plane=subclass(reference.Plane, intersection=patched(
        plane.Plane.intersection, "if 0 <= t < math.inf", "if t < math.inf")))


def _inward_normal():
    return Kit(Sphere=subclass(reference.Sphere, normal_at=patched(
        sphere.Sphere.normal_at, "normalized(X - self._center", "normalized(self._center - X")))


def _unnormalized():
    return Kit(Ray=subclass(reference.Ray, __init__=patched(
        ray.Ray.__init__, 'normalized(D, "direction") if normalize else D', "D")))


def _t2_for_t1():
    return Kit(Sphere=subclass(reference.Sphere, intersection=patched(
        sphere.Sphere.intersection, "self.intersections(ray)[1]", "self.intersections(ray)[2]")))


def _parallel_hit():
    # What C gives without the D.N = 0 test: -n/0 is +inf when -n > 0 (kept by t >= 0),
    # -inf or NaN otherwise (dropped).
    return Kit(Plane=subclass(reference.Plane, intersection=patched(
        plane.Plane.intersection, "return NO_HIT\n",
        "return math.inf if -(P.dot(N) + d) > 0 else NO_HIT\n")))


def _no_hit_as_t():
    return Kit(Scene=subclass(reference.Scene, closest_hit=patched(
        scene.Scene.closest_hit, "if t >= 0 and (best is None or t < best.t):",
        "if best is None or t < best.t:")))


def _tie_last_wins():
    return Kit(Scene=subclass(reference.Scene, closest_hit=patched(
        scene.Scene.closest_hit, "t < best.t", "t <= best.t")))


def _zero_radius():
    return Kit(Sphere=subclass(reference.Sphere, __init__=patched(
        sphere.Sphere.__init__, "if self._radius <= 0:", "if self._radius < 0:")))


def _point_at_negative_t():
    return Kit(Ray=subclass(reference.Ray, point_at=patched(
        ray.Ray.point_at, "if t < 0:", "if False:")))


SPHERE, PLANE, SCENE, ERRORS = ("sphere",), ("plane",), ("scene",), ("errors",)
MUTANTS = {m.name: m for m in [
    Mutant("tangent-twice", "a tangent ray (or two equal roots) counted as (2, t, t)",
           _tangent_twice, SPHERE),
    Mutant("sphere-negative-t", "sphere roots with t < 0 accepted", _sphere_negative_t, SPHERE),
    Mutant("plane-negative-t", "plane hits with t < 0 accepted", _plane_negative_t, PLANE),
    Mutant("inward-normal", "sphere normal C - X instead of X - C", _inward_normal, SCENE),
    Mutant("unnormalized", "the direction not normalized when normalize is true", _unnormalized,
           ("sphere", "plane", "point_at", "scene")),
    Mutant("t2-for-t1", "Sphere.intersection returns t2 instead of t1", _t2_for_t1, SCENE),
    Mutant("parallel-hit", "no D.N = 0 test: -n/0 = +inf reported as a hit", _parallel_hit, PLANE),
    Mutant("no-hit-as-t", "closest hit takes the min over t with NO_HIT (-1) included",
           _no_hit_as_t, SCENE),
    Mutant("tie-last-wins", "closest-hit ties go to the object added last (<= for <)",
           _tie_last_wins, SCENE),
    Mutant("zero-radius", "a sphere of radius 0 accepted", _zero_radius, ERRORS),
    Mutant("point-at-negative-t", "point_at accepts t < 0", _point_at_negative_t, ERRORS),
]}
