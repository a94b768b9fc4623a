"""The exact intersections of a ray and a sphere.

With the inputs as integers at a common exponent E (exact.common_scale),
f = P - C, and the quarter-discriminant form of the lab's quadratic,

    a t^2 + 2 b t + c = 0,   a = D.D,  b = f.D,  c = f.f - r^2,
    discrim = b^2 - a c,     t = (-b -+ sqrt(discrim)) / a,

every quantity is an integer (all three coefficients carry the same factor
2**(2E), which cancels in t).  The hit points and normals are linear in t,
so each is (alpha + beta sqrt(discrim)) / delta; the t of the normalized
direction is t |D| = (-b sqrt(a) -+ sqrt(discrim a)) / a * 2**E.  Each is
rounded once (exact.Value).
"""
from dataclasses import dataclass, field

from .exact import Value, common_scale

MAX64 = 1.7976931348623157e308


@dataclass
class Root:
    """One real root of the quadratic, exact sign and rounded values."""
    t: float                 # the root, rounded once (t of the ray as given)
    raw: object              # the exact root for the raw direction (exact.Value), for ties
    valid: bool              # t >= 0 exactly and finite in binary64
    point: tuple = ()        # P + D t, rounded once per coordinate
    normal: tuple = ()       # (X - C) / r, likewise


@dataclass
class SphereSolution:
    roots: list              # the real roots in increasing order (0, 1 or 2)
    discrim_sign: int
    # Integers kept for the tolerance model (tolerance.py):
    a: int = 0
    b: int = 0
    discrim: int = 0
    E: int = 0
    scaled: dict = field(default_factory=dict)

    @property
    def valid(self):
        return [root for root in self.roots if root.valid]


def solve_sphere(P, D, C, r, normalize, with_points=True):
    """The exact SphereSolution of the ray P + D t and the sphere (C, r)."""
    ints, E = common_scale((*P, *D, *C, r))
    p, d, cc, rr = ints[0:3], ints[3:6], ints[6:9], ints[9]
    f = [p[i] - cc[i] for i in range(3)]
    a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2]
    c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - rr * rr
    discrim = b * b - a * c
    solution = SphereSolution([], (discrim > 0) - (discrim < 0), a, b, discrim, E,
                              {"p": p, "d": d, "f": f, "r": rr})
    if discrim < 0:
        return solution
    branches = (0,) if discrim == 0 else (-1, 1)
    for s in branches:
        # t_raw = (-b + s sqrt(discrim)) / a; its sign is that of the numerator.
        raw = Value([(-b, 1), (s, discrim)], a)
        nonneg = raw.sign() >= 0
        if normalize:
            t = Value([(-b, a), (s, discrim * a)], a, E).to_float()
        else:
            t = raw.to_float()
        valid = nonneg and t < float("inf")
        root = Root(t, raw, valid)
        if with_points:
            # X = P + D t_raw = (p a - d b + s d sqrt(discrim)) / a * 2**E
            root.point = tuple(Value([(p[i] * a - d[i] * b, 1), (s * d[i], discrim)], a, E).to_float()
                               for i in range(3))
            root.normal = tuple(Value([(f[i] * a - d[i] * b, 1), (s * d[i], discrim)], a * rr).to_float()
                                for i in range(3))
        solution.roots.append(root)
    return solution
