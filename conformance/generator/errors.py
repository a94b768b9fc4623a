"""Bad inputs: each case expects an error that names the argument (decision 9) — families, cases."""
import math

from ..precision import is_binary32
from .family import Spec, f32, registrar

FAMILIES = {}
family = registrar(FAMILIES, "errors")


# ---- the families ----------------------------------------------------------

NAN, INF = float("nan"), float("inf")
P0, D0, C0 = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)


def _spec(comment, operation, P, D, normalize, rest, argument, exception="ValueError"):
    """A bad input of `operation`: its input tree (the ray, then `rest`) and the error expected."""
    ray = {"origin": list(P), "direction": list(D), "normalize": normalize}
    return Spec(comment, {"operation": operation, "input": {"ray": ray, **rest},
                          "argument": argument, "exception": exception})


def sphere(comment, argument, P=P0, D=D0, C=C0, r=1.0, normalize=True, exception="ValueError"):
    return _spec(comment, "sphere", P, D, normalize, {"sphere": {"center": list(C), "radius": r}},
                 argument, exception)


def plane(comment, argument, P=(0.0, 2.0, 0.0), D=(0.0, -1.0, 0.0), N=(0.0, 1.0, 0.0), d=0.0,
          normalize=True):
    return _spec(comment, "plane", P, D, normalize, {"plane": {"normal": list(N), "distance": d}},
                 argument)


def point(comment, argument, t, P=P0, D=D0, normalize=True):
    return _spec(comment, "point_at", P, D, normalize, {"t": t}, argument)


@family("non-finite", "NaN or an infinity in any number: an error naming the "
        "argument, never a NaN or a silent NO_HIT")
def non_finite():
    for bad, label in ((NAN, "NaN"), (INF, "+inf"), (-INF, "-inf")):
        yield sphere(f"origin x is {label}", "origin", P=(bad, 0.0, 0.0))
        yield sphere(f"direction z is {label}", "direction", D=(1.0, 0.0, bad))
        yield sphere(f"direction y is {label}, normalize=False", "direction", D=(1.0, bad, 0.0),
                     normalize=False)
        yield sphere(f"center y is {label}", "center", C=(2.0, bad, 0.0))
        yield sphere(f"radius is {label}", "radius", r=bad)
        yield plane(f"plane normal x is {label}", "normal", N=(bad, 1.0, 0.0))
        yield plane(f"plane distance is {label}", "distance", d=bad)
        yield plane(f"origin z is {label} (plane)", "origin", P=(0.0, 2.0, bad))
        yield point(f"t is {label}", "t", bad)
        yield point(f"origin y is {label} (point_at)", "origin", 1.0, P=(0.0, bad, 0.0))


@family("zero-direction", "a zero direction, with or without normalization: a "
        "ray that does not move is an error")
def zero_direction():
    for normalize in (True, False):
        yield sphere("zero direction (sphere)", "direction", D=(0.0, 0.0, 0.0), normalize=normalize)
        yield sphere("negative-zero direction (sphere)", "direction", D=(-0.0, 0.0, -0.0),
                     normalize=normalize)
        yield plane("zero direction (plane)", "direction", D=(0.0, 0.0, 0.0), normalize=normalize)
        yield point("zero direction (point_at)", "direction", 1.0, D=(0.0, 0.0, 0.0),
                    normalize=normalize)


@family("bad-radius", "a radius <= 0 (decision 5)")
def bad_radius():
    for r in (0.0, -0.0, -1.0, f32(-1e-30), float.fromhex("-0x1p-149")):
        yield sphere(f"radius {r!r}", "radius", r=r)


@family("zero-normal", "a plane normal of zero length")
def zero_normal():
    yield plane("zero normal", "normal", N=(0.0, 0.0, 0.0))
    yield plane("negative-zero normal", "normal", N=(-0.0, 0.0, 0.0), d=1.0)


@family("negative-t", "point_at with t < 0, NO_HIT (-1) included: the lab's assertion")
def negative_t():
    for t in (-1.0, -0.5, f32(-1e-30), f32(-1e30), float.fromhex("-0x1p-149")):
        yield point(f"point_at({t!r})", "t", t)
        yield point(f"point_at({t!r}), normalize=False", "t", t, normalize=False)


@family("point-overflow", "point_at whose exact point is beyond the largest "
        "binary64: an error, not an infinity")
def point_overflow():
    yield point("P + D t past 1.8e308", "t", 1e308, P=(1.5e308, 0.0, 0.0))
    yield point("D t past 1.8e308 (normalize=False)", "t", 1e300, D=(0.0, -1e10, 0.0),
                normalize=False)


@family("normal-at", "normal_at with a point that is not a finite vector, or a "
        "sphere's or plane's own bad input: an error naming the argument")
def normal_at_errors():
    sphere_obj = {"sphere": {"center": [1.0, 0.0, 0.0], "radius": 1.0}}
    plane_obj = {"plane": {"normal": [0.0, 1.0, 0.0], "distance": 0.0}}
    for bad, label in ((NAN, "NaN"), (INF, "+inf"), (-INF, "-inf")):
        for name, obj in (("sphere", sphere_obj), ("plane", plane_obj)):
            yield Spec(f"{name} normal at a point with y = {label}",
                       {"operation": "normal_at", "input": {"object": obj, "point": [2.0, bad, 0.0]},
                        "argument": "point", "exception": "ValueError"})
    yield Spec("normal of a sphere of radius 0", {"operation": "normal_at", "input": {
        "object": {"sphere": {"center": [0.0, 0.0, 0.0], "radius": 0.0}}, "point": [1.0, 0.0, 0.0]},
        "argument": "radius", "exception": "ValueError"})
    yield Spec("normal of a plane with a zero normal", {"operation": "normal_at", "input": {
        "object": {"plane": {"normal": [0.0, 0.0, 0.0], "distance": 1.0}}, "point": [1.0, 0.0, 0.0]},
        "argument": "normal", "exception": "ValueError"})


@family("bad-scene-object", "a scene with one bad object among good ones (a radius "
        "0, a zero normal, a NaN center): the whole scene is refused, never the closest "
        "hit among the others (spec/09)")
def bad_scene_object():
    good = [{"sphere": {"center": [0.0, 0.0, -5.0], "radius": 1.0}, "color": [1.0, 0.0, 0.0]},
            {"plane": {"normal": [0.0, 1.0, 0.0], "distance": 1.0}, "color": [0.0, 1.0, 0.0]}]
    light = [{"position": [0.0, 5.0, 0.0], "color": [1.0, 1.0, 1.0]}]
    for bad, argument in (({"sphere": {"center": [2.0, 0.0, -5.0], "radius": 0.0}}, "radius"),
                          ({"plane": {"normal": [0.0, 0.0, 0.0], "distance": 3.0}}, "normal"),
                          ({"sphere": {"center": [NAN, 0.0, -5.0], "radius": 1.0}}, "center")):
        objects = [good[0], {**bad, "color": [0.0, 0.0, 1.0]}, good[1]]
        yield _spec(f"scene whose second object has a bad {argument}", "scene", P0,
                    (0.0, 0.0, -1.0), True, {"scene": {"objects": objects, "lights": light}},
                    argument)


# ---- the case --------------------------------------------------------------

def error_case(family, comment, inputs, flags=()):
    op, inp = inputs["operation"], inputs["input"]
    numbers = [x for x in _numbers(inp) if math.isfinite(x)]
    narrow = all(is_binary32(x) for x in numbers)
    outcome = [{"result": "valid", "error": True}]
    results = {"binary32": outcome, "binary64": outcome} if narrow else {"binary64": outcome}
    return {
        "family": family, "flags": [family, *flags] + ([] if narrow else ["binary64-range"]),
        "comment": comment, "operation": op, "input": inp,
        "expected": {"error": "invalid-argument", "argument": inputs["argument"],
                     "exception": inputs["exception"]},
        "results": results,
    }


def _numbers(tree):
    if isinstance(tree, float):
        yield tree
    elif isinstance(tree, dict):
        for v in tree.values():
            yield from _numbers(v)
    elif isinstance(tree, list):
        for v in tree:
            yield from _numbers(v)


def build(family, spec):
    """The case of one Spec of an error family."""
    return error_case(family, spec.comment, spec.inputs, spec.flags)
