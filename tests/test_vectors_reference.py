"""The reference against every binary64 case of the committed vectors.

A case passes if the reference's answer matches its valid outcome, or one
of its acceptable outcomes (which each carry flags saying why).  Error cases
must raise the expected exception with the argument's name in the message.
"""
import json
from pathlib import Path

import pytest

from reference import Plane, Ray, Scene, Sphere

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"


def cases(name):
    return json.loads((VECTORS / f"{name}.json").read_text())["cases"]


def inside(x, interval):
    lo, hi = interval
    return (lo is None or lo <= x) and (hi is None or x <= hi)


def hits_match(outcome, count, ts):
    return outcome["count"] == count and all(inside(t, iv) for t, iv in zip(ts, outcome["t"]))


def ray_of(case):
    r = case["input"]["ray"]
    return Ray(r["origin"], r["direction"], r["normalize"])


def graded(outcomes, matches):
    if matches(outcomes[0]):
        return "pass"
    return "acceptable" if any(matches(o) for o in outcomes[1:]) else "fail"


def test_sphere():
    failures = []
    for case in cases("sphere"):
        s = case["input"]["sphere"]
        count, t1, t2 = Sphere(s["center"], s["radius"]).intersections(ray_of(case))
        ts = [t1, t2][:count]
        if graded(case["results"]["binary64"], lambda o: hits_match(o, count, ts)) == "fail":
            failures.append((case["id"], count, ts))
    assert not failures, failures[:5]


def test_plane():
    failures = []
    for case in cases("plane"):
        p = case["input"]["plane"]
        t = Plane(p["distance"], p["normal"]).intersection(ray_of(case))
        count, ts = (0, []) if t < 0 else (1, [t])
        if graded(case["results"]["binary64"], lambda o: hits_match(o, count, ts)) == "fail":
            failures.append((case["id"], t))
    assert not failures, failures[:5]


def test_point_at():
    failures = []
    for case in cases("point_at"):
        X = ray_of(case).point_at(case["input"]["t"])
        outcome = case["results"]["binary64"][0]
        if not all(inside(x, iv) for x, iv in zip(X, outcome["point"])):
            failures.append((case["id"], X))
    assert not failures, failures[:5]


def test_scene():
    failures = []
    for case in cases("scene"):
        scene = Scene()
        for obj in case["input"]["scene"]["objects"]:
            if "sphere" in obj:
                scene.add_object(Sphere(obj["sphere"]["center"], obj["sphere"]["radius"], obj["color"]))
            else:
                scene.add_object(Plane(obj["plane"]["distance"], obj["plane"]["normal"], obj["color"]))
        hit = scene.closest_hit(ray_of(case))
        index, t = (hit.index, hit.t) if hit else (-1, None)

        def matches(o):
            return o["index"] == index and (index == -1 or inside(t, o["t"]))
        if graded(case["results"]["binary64"], matches) == "fail":
            failures.append((case["id"], index, t))
        elif hit and index == case["expected"]["index"]:
            assert list(hit.object.color) == case["expected"]["color"]
    assert not failures, failures[:5]


def _call(case):
    i = case["input"]
    number = lambda x: float(x)                           # "nan", "inf" are names
    r = i["ray"]
    ray = Ray([number(x) for x in r["origin"]], [number(x) for x in r["direction"]], r["normalize"])
    if case["operation"] == "sphere":
        s = i["sphere"]
        Sphere([number(x) for x in s["center"]], number(s["radius"])).intersections(ray)
    elif case["operation"] == "plane":
        p = i["plane"]
        Plane(number(p["distance"]), [number(x) for x in p["normal"]]).intersection(ray)
    else:
        ray.point_at(number(i["t"]))


@pytest.mark.parametrize("case", cases("errors"), ids=lambda c: c["id"])
def test_errors_name_the_argument(case):
    expected = case["expected"]
    with pytest.raises((ValueError, TypeError)) as info:
        _call(case)
    assert type(info.value).__name__ == expected["exception"]
    assert expected["argument"] in str(info.value)
