# Tangled from spec/04-plane.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Infinite planes X.N + d = 0."""
import math

from .constants import NO_HIT
from .scene_object import SceneObject, require_ray
from .vector import normalized, real, unscale, vector


def scaled_dot(u, v, extra=0.0):
    """(s, E) with u.v + extra = s * 2**E, summed left to right as Vec3.dot;
    each product is formed from frexp mantissas, so none overflows or
    underflows (chapter 4, 'Range')."""
    terms = []
    for x, y in zip(u, v):
        (mx, ex), (my, ey) = math.frexp(x), math.frexp(y)
        terms.append((mx * my, ex + ey))
    terms.append(math.frexp(extra))
    # a zero term has mantissa 0 and no exponent worth scaling to
    E = max((e for m, e in terms if m != 0), default=0)
    total = 0.0
    for m, e in terms:
        total += math.ldexp(m, e - E)
    return total, E


class Plane(SceneObject):
    """The plane X.N + d = 0, with N as given (not necessarily unit)."""

    def __init__(self, distance, normal, color=None):
        super().__init__(color)
        self._distance = real(distance, "distance")
        self._normal = vector(normal, "normal")
        self._unit_normal = normalized(self._normal, "normal")

    @property
    def distance(self):
        return self._distance

    @property
    def normal(self):
        return self._normal

    def intersection(self, ray):
        """t = -(P.N + d) / (D.N), a hit when t >= 0; NO_HIT when D.N = 0."""
        P, N, d = require_ray(ray).origin, self._normal, self._distance
        m, e_m = scaled_dot(ray.direction, N)
        if m == 0:
            return NO_HIT
        n, e_n = scaled_dot(P, N, d)
        (n, h), (m, g) = math.frexp(n), math.frexp(m)
        t = unscale(-n / m, e_m + g - e_n - h)
        # t is never NaN (m != 0, finite numerator).  A t past the largest
        # binary64 has no name, so it is no hit (decision 10); + 0.0 turns
        # -0.0 into 0.0.
        return t + 0.0 if 0 <= t < math.inf else NO_HIT

    def normal_at(self, point):
        """The unit normal N/|N|, the same at every point (on the plane or not)."""
        vector(point, "point")
        return self._unit_normal

    def __repr__(self):
        return f"Plane({self._distance!r}, {self._normal!r}, color={self.color!r})"
