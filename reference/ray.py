# Tangled from spec/02-ray.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Rays P + D t, t >= 0."""
import math

from .constants import NO_HIT
from .vector import Vec3, normalized, real, vector


class Ray:
    """A ray from `origin` along `direction`; `normalize` makes |direction| = 1."""
    __slots__ = ("_origin", "_direction")

    def __init__(self, origin, direction, normalize=True):
        if not isinstance(normalize, bool):
            raise TypeError(f"normalize must be True or False, not {normalize!r}")
        self._origin = vector(origin, "origin")
        D = vector(direction, "direction")
        if D == (0.0, 0.0, 0.0):
            raise ValueError("direction must not be the zero vector")
        self._direction = normalized(D, "direction") if normalize else D

    @property
    def origin(self):
        return self._origin

    @property
    def direction(self):
        return self._direction

    def point_at(self, t):
        """The point P + D t; t must be finite and >= 0."""
        t = real(t, "t") + 0.0   # -0.0 is t = 0: the origin (decision 12)
        if t < 0:
            hint = " (that is NO_HIT: the ray missed)" if t == NO_HIT else ""
            raise ValueError(f"t must be >= 0, got {t!r}{hint}")
        P, D = self._origin, self._direction
        X = Vec3(P[0] + D[0] * t, P[1] + D[1] * t, P[2] + D[2] * t)
        if not all(math.isfinite(c) for c in X):
            raise ValueError(f"point_at({t!r}) overflows binary64")
        return X

    def __repr__(self):
        return f"Ray({self._origin!r}, {self._direction!r}, normalize=False)"
