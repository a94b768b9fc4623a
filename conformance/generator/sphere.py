"""The sphere: Sphere(C, r).intersections(Ray(P, D, normalize)) — the case of each input.

The operations table's generator module for the sphere (conformance/
operations.py): FAMILIES (sphere_families.py) and `build`, the case of one
input.  The case is defined part by part: the exact roots, points and
normals (sphere_exact.py), each root's tolerance and the outcomes at each
precision (sphere_tolerance.py), the `exact` and zero-root checks
(exactness.py).  sphere_fast.whole_case computes the same case in one pass
where it can, bit for bit (tests/test_sphere_fast.py).
"""
from ..precision import BINARY32, PRECISIONS, is_binary32
from .exactness import sphere_exact, zero_root_certain_sphere
from .family import ray_tree
from .sphere_exact import solve_sphere
from .sphere_families import FAMILIES
from .sphere_fast import whole_case
from .sphere_tolerance import SphereConditioning, sphere_outcomes

__all__ = ["FAMILIES", "build", "input_tree", "sphere_case"]


def sphere_case(family, comment, P, D, normalize, C, r, flags=(), fast=True):
    """The case dict (without its id) for Sphere(C, r).intersections(Ray(P, D, normalize)).

    sphere_fast.whole_case computes it in one pass where it can, bit for bit the case
    that the parts below define; fast=False builds it from those parts alone (the
    tests compare the two)."""
    P = (float(P[0]), float(P[1]), float(P[2]))
    D = (float(D[0]), float(D[1]), float(D[2]))
    C = (float(C[0]), float(C[1]), float(C[2]))
    r = float(r)
    parts = whole_case(P, D, C, r, normalize) if fast else None
    expected, results, narrow, found = parts or _general_case(P, D, C, r, normalize)
    case_flags = [family, *flags]
    if not narrow:
        case_flags.append("binary64-range")
    if found:
        case_flags += sorted(found - set(case_flags))
    return {
        "family": family,
        "flags": case_flags,
        "comment": comment,
        "input": input_tree({"P": P, "D": D, "normalize": normalize, "C": C, "r": r}),
        "expected": expected,
        "results": results,
    }


def _general_case(P, D, C, r, normalize):
    """(expected, results, narrow, flags): the case from its definitions, part by part."""
    sol = solve_sphere(P, D, C, r, normalize)
    cond = SphereConditioning(P, D, C, r, normalize, sol)
    narrow = all(is_binary32(x) for x in (*P, *D, *C, r))
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        exact = sphere_exact(P, D, C, r, normalize, precision)
        zero = zero_root_certain_sphere(P, D, C, r, normalize, precision)
        results[precision.name] = sphere_outcomes(sol, cond, precision, exact, zero)
    valid = sol.valid
    if len(valid) == 2 and valid[0].t == valid[1].t:
        valid = valid[:1]              # one point: one intersection (decision 1)
    expected = {"count": len(valid), "t": [x.t for x in valid],
                "points": [list(x.point) for x in valid],
                "normals": [list(x.normal) for x in valid]}
    found = {f for outs in results.values() for o in outs for f in o.get("flags", ())}
    return expected, results, narrow, found


def input_tree(inputs):
    """The case's input tree of a Spec's inputs (numbers; or arrays, a bulk draw's)."""
    return {"ray": ray_tree(inputs), "sphere": {"center": [*inputs["C"]], "radius": inputs["r"]}}


def build(family, spec):
    """The case of one Spec of a sphere family."""
    i = spec.inputs
    return sphere_case(family, spec.comment, i["P"], i["D"], i["normalize"], i["C"], i["r"], spec.flags)
