"""Plane cases: inputs -> exact expected result and per-precision outcomes.

g(t) = (P + D t).N + d, so dg/dt = D.N, dg/dP_i = N_i, dg/dD_i = t N_i,
dg/dN_i = X_i and dg/dd = 1:

    kappa = (sum_i |N_i| (|P_i| + |t D_i|) + sum_i |X_i N_i| + |d|) / |D.N|.

When |D.N| is within its own perturbation K u sum_i |D_i N_i| (both factors
move) the ray may be judged parallel or not, and a hit anywhere beyond
(|n| - dn)/(|m| + dm) is acceptable (n = P.N + d, m = D.N).
"""
import math

from .exact import Value
from .outcomes import root_outcomes
from .precision import BINARY32, PRECISIONS, is_binary32
from .planes import solve_plane
from .tolerance import K, widen


def plane_case(family, comment, P, D, normalize, N, d, flags=()):
    P, D, N, d = tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, N)), float(d)
    sol = solve_plane(P, D, N, d, normalize)
    narrow = all(is_binary32(x) for x in (*P, *D, *N, d))
    Du = _direction_used(D, normalize)
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        results[precision.name] = _outcomes(sol, P, Du, N, d, normalize, precision)
    case_flags = [family, *flags] + ([] if narrow else ["binary64-range"])
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    hit = sol.valid
    return {
        "family": family, "flags": case_flags, "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "plane": {"normal": list(N), "distance": d}},
        "expected": {"count": 1 if hit else 0, "t": [sol.t] if hit else [],
                     "points": [list(sol.point)] if hit else [],
                     "normals": [list(sol.normal)] if hit else []},
        "results": results,
    }


def _direction_used(D, normalize):
    if not normalize:
        return D
    e = math.frexp(max(map(abs, D)))[1]
    w = [math.ldexp(x, -e) for x in D]
    n = math.hypot(*w)
    return tuple(x / n for x in w)


def _outcomes(sol, P, D, N, d, normalize, precision):
    Ku = K * precision.u
    DN = sum(abs(D[i] * N[i]) for i in range(3))
    PN = sum(abs(P[i] * N[i]) for i in range(3))
    if sol.m == 0:
        m = 0.0
    elif normalize:
        m = Value([(sol.m, sol.a)], sol.a, sol.E).to_float()      # D.N for the unit D
    else:
        m = Value([(sol.m, 1)], 1, 2 * sol.E).to_float()
    n = Value([(sol.num, 1)], 1, 2 * sol.E).to_float()            # P.N + d
    dm, dn = Ku * 2 * DN, Ku * (2 * PN + abs(d))
    near_parallel = abs(m) <= dm and dm > 0
    if sol.t is None and not near_parallel:
        # D_i N_i = 0 for every i: parallel under any componentwise perturbation.
        return root_outcomes([], [], precision)
    if near_parallel:
        t_min = max(0.0, (abs(n) - dn) / (abs(m) + dm)) if abs(n) > dn else 0.0
        far = [t_min * (1 - Ku) - precision.ulp(t_min), math.inf]
        exact = [(sol.valid and sol.t <= precision.max, far)] if sol.t is not None else []
        configs = [(("parallel-undecided",), []), (("parallel-undecided",), [far])]
        return root_outcomes(exact, configs, precision)
    t, X = sol.t, sol.point
    if math.isfinite(t):
        kappa = (sum(abs(N[i]) * (abs(P[i]) + abs(t * D[i])) for i in range(3))
                 + sum(abs(X[i] * N[i]) for i in range(3)) + abs(d)) / abs(m)
        iv = widen(t, Ku * kappa + precision.ulp(t))
    else:
        iv = [t, t]
    exact = [(sol.valid and t <= precision.max, iv)]
    return root_outcomes(exact, [((), [iv])], precision)
