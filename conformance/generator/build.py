"""Building the suite: every family of every operation, in the table's order, with stable ids."""
from ..operations import OPERATIONS


def families(operation):
    """{name: Family} of one operation (conformance/operations.py names its module)."""
    return OPERATIONS[operation].generator_module().FAMILIES


def specs(operation):
    """(family, spec) in generation order; the serial within a family makes the id."""
    for name, fam in families(operation).items():
        for spec in fam.build():
            yield name, spec


def build(operation, progress=None):
    """The cases of one operation, with ids operation/family/serial."""
    make = OPERATIONS[operation].generator_module().build
    cases, serial = [], {}
    for name, spec in specs(operation):
        case = make(name, spec)
        serial[name] = serial.get(name, 0) + 1
        cases.append({"id": f"{operation}/{name}/{serial[name]:04d}", **case})
        if progress is not None:
            progress.update(1)
    return cases
