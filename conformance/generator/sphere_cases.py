"""Sphere cases: inputs -> exact expected result and per-precision outcomes."""
from .outcomes import root_outcomes
from .precision import PRECISIONS, BINARY32, is_binary32, to_binary32
from .spheres import solve_sphere
from .tolerance import K, SphereConditioning, widen


def sphere_case(family, comment, P, D, normalize, C, r, flags=()):
    """The case dict (without its id) for Sphere(C, r).intersections(Ray(P, D, normalize))."""
    P, D, C, r = tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, C)), float(r)
    sol = solve_sphere(P, D, C, r, normalize)
    cond = SphereConditioning(P, D, C, r, normalize, sol)
    narrow = all(is_binary32(x) for x in (*P, *D, *C, r))
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        results[precision.name] = _outcomes(sol, cond, precision)
    case_flags = [family, *flags]
    if not narrow:
        case_flags.append("binary64-range")
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    valid = sol.valid
    if len(valid) == 2 and valid[0].t == valid[1].t:
        valid = valid[:1]              # one point: one intersection (decision 1)
    return {
        "family": family,
        "flags": case_flags,
        "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "sphere": {"center": list(C), "radius": r}},
        "expected": {"count": len(valid), "t": [x.t for x in valid],
                     "points": [list(x.point) for x in valid],
                     "normals": [list(x.normal) for x in valid]},
        "results": results,
    }


def _outcomes(sol, cond, precision):
    Ku = K * precision.u
    near, delta = cond.tangency_slack(Ku)
    if near:
        lo, hi = cond.widened_roots(Ku, delta)
        W = [lo - precision.ulp(lo), hi + precision.ulp(hi)]
        intervals = [W for _ in sol.roots]
    else:
        intervals = [widen(root.t, Ku * cond.kappa(root) + precision.ulp(root.t))
                     for root in sol.roots]
    exact = [(root.valid and root.t <= precision.max, iv) for root, iv in zip(sol.roots, intervals)]
    configurations = [((), intervals)]
    if near:
        configurations += [(("near-tangent",), roots) for roots in ([], [W], [W, W])]
    valid = [root.t for root, (ok, _) in zip(sol.roots, exact) if ok]
    merged = len(valid) == 2 and _rounded(valid[0], precision) == _rounded(valid[1], precision)
    return root_outcomes(exact, configurations, precision, merged)


def _rounded(t, precision):
    """t at the precision graded (binary32 via binary64: a double rounding that can
    only matter within an ulp, where `close-roots` accepts both counts anyway)."""
    return to_binary32(t) if precision is BINARY32 else t
