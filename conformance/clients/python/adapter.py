"""One case line in, one answer line out, computed by a kit of the reference's classes.

A kit is the four classes a case needs — Ray, Sphere, Plane, Scene — so that
a variant (conformance/variants) can swap one of them for a wrong variant and
run through exactly the same code.  Numbers are read with float.fromhex
(the flat form writes hex floats) and written with repr, the shortest
decimal that round-trips, which strtod reads exactly.
"""
from typing import NamedTuple

import reference


class Kit(NamedTuple):
    Ray: type = reference.Ray
    Sphere: type = reference.Sphere
    Plane: type = reference.Plane
    Scene: type = reference.Scene


REFERENCE = Kit()


def answer_line(line, solve):
    """The answer line for one case line (without the newline), or None for a comment:
    the id, then solve(operation, words after the id); an input that solve refuses
    (ValueError, TypeError) is answered `error`.  The rounds-once client (rounded.py)
    answers through it too."""
    words = line.split()
    if not words or words[0].startswith("#"):
        return None
    case_id = words[1]
    try:
        return f"{case_id} {solve(words[0], words[2:])}"
    except (ValueError, TypeError):
        return f"{case_id} error"


def answer(line, kit=REFERENCE):
    """The answer line for one case line, computed by the kit's classes."""
    def solve(operation, words):
        if operation == "normal_at":          # no ray on its line (spec/09, "The flat form")
            return _normal_at(kit, words)
        return SOLVERS[operation](kit, words[0] == "1", words[1:])
    return answer_line(line, solve)


def floats(words):
    """The numbers of the flat form's hex-float words."""
    return [float.fromhex(w) for w in words]


def _ray(kit, normalize, words):
    v = floats(words[:6])
    return kit.Ray(v[0:3], v[3:6], normalize=normalize)


def _sphere(kit, normalize, words):
    ray = _ray(kit, normalize, words)
    c = floats(words[6:10])
    count, t1, t2 = kit.Sphere(c[0:3], c[3]).intersections(ray)
    return f"{count} {t1!r} {t2!r}"


def _plane(kit, normalize, words):
    ray = _ray(kit, normalize, words)
    n = floats(words[6:10])
    return repr(kit.Plane(n[3], n[0:3]).intersection(ray))


def _point_at(kit, normalize, words):
    ray = _ray(kit, normalize, words)
    x, y, z = ray.point_at(float.fromhex(words[6]))
    return f"{x!r} {y!r} {z!r}"


def _normal_at(kit, words):
    kind, values = words[0], floats(words[1:8])
    obj = kit.Sphere(values[0:3], values[3]) if kind == "sphere" else kit.Plane(values[3], values[0:3])
    x, y, z = obj.normal_at(values[4:7])
    return f"{x!r} {y!r} {z!r}"


def _scene(kit, normalize, words):
    ray = _ray(kit, normalize, words)
    scene = kit.Scene()
    rest = words[7:]
    for _ in range(int(words[6])):
        kind, values, rest = rest[0], floats(rest[1:5]), rest[5:]
        if kind == "sphere":
            scene.add_object(kit.Sphere(values[0:3], values[3]))
        else:
            scene.add_object(kit.Plane(values[3], values[0:3]))
    hit = scene.closest_hit(ray)
    if hit is None:
        return "-1 -1"
    try:
        normal = hit.object.normal_at(ray.point_at(hit.t))
    except ValueError:      # a hit too far for its point, or exactly at a center
        return f"{hit.index} {hit.t!r}"
    return f"{hit.index} {hit.t!r} " + " ".join(repr(n) for n in normal)


SOLVERS = {"sphere": _sphere, "plane": _plane, "point_at": _point_at, "scene": _scene}
