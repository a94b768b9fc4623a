"""Building the suite: every family of every operation, in a fixed order, with stable ids."""
from .families import REGISTRY
from .families import sphere as _sphere  # noqa: F401  (registers the families)
from .sphere_cases import sphere_case

OPERATIONS = ("sphere",)
FILES = {"sphere": "sphere.json"}


def build_case(operation, family, spec):
    if operation == "sphere":
        i = spec.inputs
        return sphere_case(family, spec.comment, i["P"], i["D"], i["normalize"], i["C"], i["r"],
                           spec.flags)
    raise ValueError(operation)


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
