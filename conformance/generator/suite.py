"""Building the suite: every family of every operation, in a fixed order, with stable ids."""
from .error_cases import error_case
from .families import REGISTRY
from .families import errors, plane, point_at, scene, sphere  # noqa: F401  (they register)
from .plane_cases import plane_case
from .point_cases import point_case
from .scene_cases import scene_case
from .sphere_cases import sphere_case

OPERATIONS = ("sphere", "plane", "point_at", "scene", "errors")
FILES = {op: f"{op}.json" for op in OPERATIONS}


def build_case(operation, family, spec):
    i, c, f = spec.inputs, spec.comment, spec.flags
    if operation == "sphere":
        return sphere_case(family, c, i["P"], i["D"], i["normalize"], i["C"], i["r"], f)
    if operation == "plane":
        return plane_case(family, c, i["P"], i["D"], i["normalize"], i["N"], i["d"], f)
    if operation == "point_at":
        return point_case(family, c, i["P"], i["D"], i["normalize"], i["t"], f)
    if operation == "scene":
        return scene_case(family, c, i["P"], i["D"], i["normalize"], i["objects"], i["lights"], f)
    return error_case(family, c, i, f)


def specs(operation):
    """(family, spec) in generation order; the serial within a family makes the id."""
    for name, fam in REGISTRY[operation].items():
        for spec in fam.build():
            yield name, spec


def build(operation, progress=None):
    """The cases of one operation, with ids operation/family/serial."""
    cases, serial = [], {}
    for name, spec in specs(operation):
        case = build_case(operation, name, spec)
        serial[name] = serial.get(name, 0) + 1
        cases.append({"id": f"{operation}/{name}/{serial[name]:04d}", **case})
        if progress is not None:
            progress.update(1)
    return cases
