"""One case line in, one answer line out, computed by a kit of the reference's classes.

A kit is the four classes a case needs — Ray, Sphere, Plane, Scene — so that
a variant (conformance/variants) can swap one of them for a wrong variant and
run through exactly the same code.  The line is read by the table of
operations (`read_flat`: hex floats read exactly); numbers are written with
repr, the shortest decimal that round-trips, which strtod reads exactly.
"""
from typing import NamedTuple

import reference
# Absolute, not relative: conformance/variants compiles this file into a package of its own.
from conformance.operations import read_flat


class Kit(NamedTuple):
    Ray: type = reference.Ray
    Sphere: type = reference.Sphere
    Plane: type = reference.Plane
    Scene: type = reference.Scene


REFERENCE = Kit()


def answer_line(line, solve):
    """The answer line for one case line (without the newline), or None for a comment:
    the id, then solve(operation, input tree) on the line read by the table
    (conformance/operations.py, `read_flat`); an input that solve refuses
    (ValueError, TypeError) is answered `error`.  A line not in the flat form is no
    input to refuse: its FlatLineError goes up, and the case gets no answer.  The
    rounds-once client (rounded.py) answers through it too."""
    words = line.split()
    if not words or words[0].startswith("#"):
        return None
    case = read_flat(line)
    try:
        return f"{case.id} {solve(case.operation.name, case.input)}"
    except (ValueError, TypeError):
        return f"{case.id} error"


def answer(line, kit=REFERENCE):
    """The answer line for one case line, computed by the kit's classes."""
    return answer_line(line, lambda operation, inputs: SOLVERS[operation](kit, inputs))


def show(values):
    """Numbers as the answer line writes them: repr, the shortest decimal that round-trips."""
    return " ".join(repr(x) for x in values)


def _ray(kit, ray):
    return kit.Ray(ray["origin"], ray["direction"], normalize=ray["normalize"])


def _sphere_of(kit, s):
    return kit.Sphere(s["center"], s["radius"])


def _plane_of(kit, p):
    return kit.Plane(p["distance"], p["normal"])


OBJECTS = {"sphere": _sphere_of, "plane": _plane_of}
"""A scene object's kind (its tree's one key) -> the kit's object built from it."""


def _object(kit, tree):
    """The kit's Sphere or Plane of an object tree, {"sphere": ...} or {"plane": ...}."""
    (kind, shape), = tree.items()
    return OBJECTS[kind](kit, shape)


def _sphere(kit, inputs):
    ray = _ray(kit, inputs["ray"])
    count, t1, t2 = _sphere_of(kit, inputs["sphere"]).intersections(ray)
    return f"{count} {t1!r} {t2!r}"


def _plane(kit, inputs):
    ray = _ray(kit, inputs["ray"])
    return repr(_plane_of(kit, inputs["plane"]).intersection(ray))


def _point_at(kit, inputs):
    ray = _ray(kit, inputs["ray"])
    return show(ray.point_at(inputs["t"]))


def _normal_at(kit, inputs):
    return show(_object(kit, inputs["object"]).normal_at(inputs["point"]))


def _scene(kit, inputs):
    ray = _ray(kit, inputs["ray"])
    scene = kit.Scene()
    for obj in inputs["scene"]["objects"]:
        scene.add_object(_object(kit, obj))
    hit = scene.closest_hit(ray)
    if hit is None:
        return "-1 -1"
    try:
        normal = hit.object.normal_at(ray.point_at(hit.t))
    except ValueError:      # a hit too far for its point, or exactly at a center
        return f"{hit.index} {hit.t!r}"
    return f"{hit.index} {hit.t!r} " + show(normal)


SOLVERS = {"sphere": _sphere, "plane": _plane, "point_at": _point_at, "scene": _scene,
           "normal_at": _normal_at}
"""The operation (conformance/operations.py) -> its answer by the kit's classes: (kit, input tree)
-> the answer line after the id."""
