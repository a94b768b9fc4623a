"""The exact intersection of a ray and a plane X.N + d = 0.

With the inputs as integers at a common exponent E <= 0, P.N + d and D.N
carry the factor 2**(2E) once d is scaled up by 2**-E, so

    t_raw = -(p.n + d 2**-E) / (dv.n),     t = t_raw |D| for a unit direction,

a rational, or a rational times sqrt(D.D).  D.N = 0 is no hit (decisions 8
and the lab), even when the ray lies in the plane.
"""
from dataclasses import dataclass

from .exact import Value, common_scale


@dataclass
class PlaneSolution:
    t: float = None          # the rounded root (None when D.N = 0)
    raw: object = None       # exact t for the raw direction (exact.Value)
    valid: bool = False
    point: tuple = ()
    normal: tuple = ()
    num: int = 0             # p.n + d 2**-E  (scale 2**(2E))
    m: int = 0               # dv.n           (scale 2**(2E))
    a: int = 0               # dv.dv
    E: int = 0


def unit_normal(N):
    """N/|N|, each component rounded once."""
    ints, _ = common_scale(N)
    NN = sum(x * x for x in ints)
    return tuple(Value([(x, NN)], NN).to_float() for x in ints)


def solve_plane(P, D, N, d, normalize):
    ints, E = common_scale((*P, *D, *N, d))
    p, dv, nn, d0 = ints[0:3], ints[3:6], ints[6:9], ints[9]
    num = sum(p[i] * nn[i] for i in range(3)) + (d0 << -E)
    m = sum(dv[i] * nn[i] for i in range(3))
    a = sum(x * x for x in dv)
    sol = PlaneSolution(num=num, m=m, a=a, E=E, normal=unit_normal(N))
    if m == 0:
        return sol
    sol.raw = Value([(-num, 1)], m)
    if normalize:
        sol.t = Value([(-num, a)], m, E).to_float()
    else:
        sol.t = sol.raw.to_float()
    sol.valid = sol.raw.sign() >= 0 and sol.t < float("inf")
    # X = P + D t_raw = (p m - dv num) / m * 2**E
    sol.point = tuple(Value([(p[i] * m - dv[i] * num, 1)], m, E).to_float() for i in range(3))
    return sol
