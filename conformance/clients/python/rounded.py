"""The rounds-once reference (reference/rounded.py, spec/15) behind the answer protocol.

    python -m conformance run --precision binary32 --max-ulps 0.5 -- python -m conformance.clients.python --rounded binary32

Every number of the answer is the exact one rounded once to the precision,
written with repr (the shortest decimal that round-trips), which strtod reads
exactly: a binary32 answer is read back as that binary32 number.
"""
from reference import Plane, Sphere
from reference import rounded

from .adapter import answer_line, floats


def answer(line, precision):
    """The answer line for one case line (without the newline), or None for a comment."""
    def solve(operation, words):
        if operation == "normal_at":          # no ray on its line (spec/09, "The flat form")
            kind, v = words[0], floats(words[1:8])
            if kind == "sphere":
                _sphere(v[0:3], v[3], precision)
                return _show(rounded.sphere_normal(v[0:3], v[4:7], precision))
            _plane(v[0:3], v[3], precision)
            return _show(rounded.plane_normal(v[0:3], v[4:7], precision))
        normalize, v = words[0] == "1", floats(words[1:7])
        return SOLVERS[operation](v[0:3], v[3:6], normalize, words[7:], precision)
    return answer_line(line, solve)


def _show(values):
    return " ".join(repr(x) for x in values)


def _sphere(C, r, precision):
    """The reference's Sphere, its inputs also checked as binary32 numbers at binary32."""
    rounded.sphere_inputs(C, r, precision)
    return Sphere(C, r)


def _plane(N, d, precision):
    rounded.plane_inputs(N, d, precision)
    return Plane(d, N)


def _sphere_case(P, D, normalize, rest, precision):
    v = floats(rest)
    count, t1, t2 = rounded.solve(P, D, v[0:3], v[3], normalize, precision)[0]
    return f"{count} {t1!r} {t2!r}"


def _plane_case(P, D, normalize, rest, precision):
    v = floats(rest)
    return repr(rounded.plane_intersection(P, D, v[0:3], v[3], normalize, precision))


def _point_at_case(P, D, normalize, rest, precision):
    return _show(rounded.point_at(P, D, float.fromhex(rest[0]), normalize, precision))


def _scene_case(P, D, normalize, rest, precision):
    objects, words = [], rest[1:]
    for _ in range(int(rest[0])):
        kind, v, words = words[0], floats(words[1:5]), words[5:]
        objects.append(_sphere(v[0:3], v[3], precision) if kind == "sphere" else _plane(v[0:3], v[3], precision))
    hit = rounded.closest_hit(P, D, objects, normalize, precision)
    if hit is None:
        return "-1 -1"
    index, t, normal = hit
    return f"{index} {t!r} {_show(normal)}"


SOLVERS = {"sphere": _sphere_case, "plane": _plane_case, "point_at": _point_at_case, "scene": _scene_case}
