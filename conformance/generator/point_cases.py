"""point_at cases: X_i = P_i + D_i t, and per-coordinate intervals.

dX_i/dP_i = 1, dX_i/dD_i = t, dX_i/dt = D_i: kappa_i = |P_i| + 2 |D_i t|
(the factor 2 counts t and D_i, each perturbed; a unit direction is itself
computed with error of a few u per component, which the same term covers).
"""
import math

from .points import point_at
from .precision import BINARY32, PRECISIONS, is_binary32
from .tolerance import K, widen


def point_case(family, comment, P, D, normalize, t, flags=()):
    P, D, t = tuple(map(float, P)), tuple(map(float, D)), float(t)
    X = point_at(P, D, t, normalize)
    narrow = all(is_binary32(x) for x in (*P, *D, t))
    if normalize:
        e = math.frexp(max(map(abs, D)))[1]
        w = [math.ldexp(x, -e) for x in D]
        Du = [x / math.hypot(*w) for x in w]
    else:
        Du = D
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        Ku = K * precision.u
        results[precision.name] = [{"result": "valid", "point": [
            widen(X[i], Ku * (abs(P[i]) + 2 * abs(Du[i] * t)) + precision.ulp(X[i]))
            for i in range(3)]}]
    return {
        "family": family, "flags": [family, *flags] + ([] if narrow else ["binary64-range"]),
        "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "t": t},
        "expected": {"point": list(X)},
        "results": results,
    }
