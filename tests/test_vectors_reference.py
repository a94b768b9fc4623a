"""The reference against every binary64 case of the committed vectors.

A case passes if the reference's answer matches its valid outcome, or one
of its acceptable outcomes (which each carry flags saying why): graded
once per session by the runner's grading (conftest.py, `reference_report`).
Error cases must also raise the expected exception with the argument's
name in the message, and a scene's hit must carry its object's color.
"""
import json
from pathlib import Path

import pytest

from conformance.operations import OPERATIONS
from reference import Plane, Ray, Scene, Sphere

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
FILES = tuple(OPERATIONS)


def cases(name):
    return json.loads((VECTORS / f"{name}.json").read_text())["cases"]


def ray_of(case):
    r = case["input"]["ray"]
    return Ray(r["origin"], r["direction"], r["normalize"])


@pytest.mark.parametrize("file", FILES)
def test_the_reference_passes_every_case(reference_report, file):
    verdicts = [v for v in reference_report.verdicts if v.case.file == file]
    failures = [(v.case.id, v.answer.text if v.answer else None, v.reason)
                for v in verdicts if v.status == "fail"]
    assert verdicts and not reference_report.problems, reference_report.problems
    assert not failures, failures[:5]


def test_scene_hits_carry_their_objects_color():
    for case in cases("scene"):
        scene = Scene()
        for obj in case["input"]["scene"]["objects"]:
            if "sphere" in obj:
                scene.add_object(Sphere(obj["sphere"]["center"], obj["sphere"]["radius"], obj["color"]))
            else:
                scene.add_object(Plane(obj["plane"]["distance"], obj["plane"]["normal"], obj["color"]))
        hit = scene.closest_hit(ray_of(case))
        if hit and hit.index == case["expected"]["index"]:
            assert list(hit.object.color) == case["expected"]["color"], case["id"]


def _call(case):
    i = case["input"]
    number = lambda x: float(x)                           # "nan", "inf" are names
    if case["operation"] == "normal_at":
        obj = i["object"]
        if "sphere" in obj:
            s = obj["sphere"]
            shape = Sphere([number(x) for x in s["center"]], number(s["radius"]))
        else:
            p = obj["plane"]
            shape = Plane(number(p["distance"]), [number(x) for x in p["normal"]])
        shape.normal_at([number(x) for x in i["point"]])
        return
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
