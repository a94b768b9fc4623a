"""The rounds-once reference (reference/rounded.py, spec/15) behind the answer protocol.

    python -m conformance run --precision binary32 --max-ulps 0.5 -- python -m conformance.clients.python --rounded binary32

Every number of the answer is the exact one rounded once to the precision,
written with repr (the shortest decimal that round-trips), which strtod reads
exactly: a binary32 answer is read back as that binary32 number.
"""
from reference import Plane, Sphere
from reference import rounded

from .adapter import answer_line, show


def answer(line, precision):
    """The answer line for one case line (without the newline), or None for a comment."""
    return answer_line(line, lambda operation, inputs: SOLVERS[operation](inputs, precision))


def _sphere(s, precision):
    """The reference's Sphere, its inputs also checked as binary32 numbers at binary32."""
    rounded.sphere_inputs(s["center"], s["radius"], precision)
    return Sphere(s["center"], s["radius"])


def _plane(p, precision):
    rounded.plane_inputs(p["normal"], p["distance"], precision)
    return Plane(p["distance"], p["normal"])


def _ray(inputs):
    """The ray's (P, D, normalize), as reference/rounded.py's functions take them."""
    ray = inputs["ray"]
    return ray["origin"], ray["direction"], ray["normalize"]


def _sphere_case(inputs, precision):
    P, D, normalize = _ray(inputs)
    s = inputs["sphere"]
    count, t1, t2 = rounded.solve(P, D, s["center"], s["radius"], normalize, precision)[0]
    return f"{count} {t1!r} {t2!r}"


def _plane_case(inputs, precision):
    P, D, normalize = _ray(inputs)
    p = inputs["plane"]
    return repr(rounded.plane_intersection(P, D, p["normal"], p["distance"], normalize, precision))


def _point_at_case(inputs, precision):
    P, D, normalize = _ray(inputs)
    return show(rounded.point_at(P, D, inputs["t"], normalize, precision))


def _sphere_normal(s, X, precision):
    _sphere(s, precision)
    return rounded.sphere_normal(s["center"], X, precision)


def _plane_normal(p, X, precision):
    _plane(p, precision)
    return rounded.plane_normal(p["normal"], X, precision)


OBJECTS = {"sphere": (_sphere, _sphere_normal), "plane": (_plane, _plane_normal)}
"""A scene object's kind (its tree's one key) -> (the reference's object, its rounds-once normal)."""


def _normal_at_case(inputs, precision):
    (kind, shape), = inputs["object"].items()
    return show(OBJECTS[kind][1](shape, inputs["point"], precision))


def _scene_case(inputs, precision):
    P, D, normalize = _ray(inputs)
    objects = [OBJECTS[kind][0](shape, precision)
               for obj in inputs["scene"]["objects"] for kind, shape in obj.items()]
    hit = rounded.closest_hit(P, D, objects, normalize, precision)
    if hit is None:
        return "-1 -1"
    index, t, normal = hit
    return f"{index} {t!r} {show(normal)}"


SOLVERS = {"sphere": _sphere_case, "plane": _plane_case, "point_at": _point_at_case,
           "scene": _scene_case, "normal_at": _normal_at_case}
"""The operation (conformance/operations.py) -> its rounds-once answer: (input tree, precision)
-> the answer line after the id."""
