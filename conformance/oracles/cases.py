"""Vector-file cases as plain inputs for the oracles (spec/09-conformance.md).

Every binary value is read from the hex mirror trees (``input_hex``,
``expected_hex``) when they are present, so that no decimal parser stands
between the file and the bits.
"""
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..operations import OPERATIONS


def number(value):
    """A float from a JSON number or a hex-float string ("inf", "nan" too)."""
    if isinstance(value, str):
        return float.fromhex(value) if value not in ("inf", "-inf", "nan") else float(value)
    return float(value)


def triple(values):
    return tuple(number(v) for v in values)


@dataclass(frozen=True)
class Sphere:
    center: tuple
    radius: float
    kind: str = "sphere"


@dataclass(frozen=True)
class Plane:
    normal: tuple
    distance: float
    kind: str = "plane"


@dataclass
class Case:
    """One case: a ray, the objects it is cast at, and the exact expectation."""
    id: str
    operation: str
    family: str
    flags: tuple
    origin: tuple
    direction: tuple
    normalize: bool
    objects: tuple                   # Sphere / Plane, in insertion order
    expected: dict                   # the exact result (hex tree if present)
    results: dict = field(default_factory=dict)
    t: float = None                  # point_at's argument


def _object(kind, spec):
    if kind == "sphere":
        return Sphere(triple(spec["center"]), number(spec["radius"]))
    return Plane(triple(spec["normal"]), number(spec["distance"]))


def _objects(inputs):
    """The objects of a case: its one sphere or plane, or a scene's, each {"sphere": {...}}
    or {"plane": {...}}."""
    listed = inputs["scene"]["objects"] if "scene" in inputs else [inputs]
    return tuple(_object(kind, o[kind]) for o in listed for kind in ("sphere", "plane") if kind in o)


def parse_case(raw, operation):
    """A Case from one JSON case of a vector file of `operation`."""
    inputs = raw.get("input_hex") or raw["input"]
    ray = inputs["ray"]
    t = number(inputs["t"]) if "t" in inputs else None
    expected = raw.get("expected_hex") or raw["expected"]
    # expected_hex may omit non-numeric fields; fill them from the decimal tree
    expected = {**raw.get("expected", {}), **expected}
    return Case(id=raw["id"], operation=operation, family=raw["family"],
                flags=tuple(raw.get("flags", ())),
                origin=triple(ray["origin"]), direction=triple(ray["direction"]),
                normalize=bool(ray.get("normalize", True)),
                objects=_objects(inputs), expected=expected,
                results=raw.get("results", {}), t=t)


def load_file(path):
    """(header, [Case]) from a vector file; error files give no Cases."""
    document = json.loads(Path(path).read_text())
    operation = document.get("operation", Path(path).stem)
    header = {k: v for k, v in document.items() if k != "cases"}
    if OPERATIONS[operation].errors_only or "*" in OPERATIONS[operation].unwitnessed:
        return header, document["cases"]          # raw: reported as not applicable
    return header, [parse_case(raw, operation) for raw in document["cases"]]


def expected_hits(case):
    """The expected valid t's of a sphere/plane case, as floats, increasing."""
    e = case.expected
    return [number(t) for t in e.get("t", [])][: int(number(e.get("count", len(e.get("t", [])))))]


def expected_scene(case):
    """(index, t) expected for a scene case; (-1, None) on a miss."""
    e = case.expected
    index = int(number(e["index"]))
    return (index, number(e["t"])) if index >= 0 else (-1, None)


BINARY64_RANGE = (2.0 ** -1022, 1.7976931348623157e308)
SQUARES_OUT_OF_RANGE = ("not witnessable: a square or dot product of the inputs (|P - C|^2, "
                        "r^2, P.N, N.N) leaves binary64's normal range, and the oracles' "
                        "binary64 geometry forms them unscaled")


def squares_out_of_range(case):
    """SQUARES_OUT_OF_RANGE if one of the products the oracles form in binary64 is past
    binary64's normal range (computed exactly), else None: the range families'
    cases, which only the scaled formulations of chapters 4 and 5 handle."""
    from fractions import Fraction
    P = [Fraction(x) for x in case.origin]
    lo, hi = BINARY64_RANGE
    for obj in case.objects:
        if obj.kind == "sphere":
            f = [p - Fraction(c) for p, c in zip(P, obj.center)]
            terms = [sum(x * x for x in f), Fraction(obj.radius) ** 2]
        else:
            N = [Fraction(x) for x in obj.normal]
            terms = [sum(p * n for p, n in zip(P, N)), sum(n * n for n in N)]
        if any(t and not lo <= abs(t) <= hi for t in terms):
            return SQUARES_OUT_OF_RANGE
    return None
