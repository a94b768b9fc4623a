# Tangled from spec/05-sphere.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Spheres |X - C| = r: the lab's quadratic, and a formulation that keeps its accuracy."""
import math

from .constants import NO_HIT
from .scene_object import SceneObject, require_ray
from .vector import exponent, normalized, real, scaled, split_exponent, unscale, vector


def lab_convention(roots):
    """(count, t1, t2) from the real roots in increasing order, keeping t >= 0.

    A root past the largest binary64 (inf, after unscaling) has no name and
    does not count; + 0.0 turns a root of -0.0 into 0.0; two roots that
    round to the same t are one intersection.
    """
    valid = [t + 0.0 for t in roots if 0 <= t < math.inf]
    if len(valid) == 2 and valid[0] == valid[1]:
        del valid[1]  # two equal t are one point: one intersection (decision 1)
    return (len(valid),
            valid[0] if valid else NO_HIT,
            valid[1] if len(valid) > 1 else NO_HIT)


def intersections_naive(P, D, C, r):
    """The lab's a, b, c and (-b -+ sqrt(b^2 - 4ac)) / 2a, exactly as given."""
    a = D.dot(D)
    b = 2 * (P.dot(D) - D.dot(C))
    c = P.dot(P) + C.dot(C) - 2 * (P.dot(C)) - r * r
    disc = b * b - 4 * a * c
    if disc < 0 or a == 0:
        # a = 0 when D.D underflows: IEEE division by it gives inf or NaN
        # roots, which lab_convention would drop; Python would raise instead.
        return lab_convention(())
    if disc == 0:
        return lab_convention((-b / (2 * a),))
    # With an overflowed b*b, disc may be inf or NaN; so are the roots then,
    # and lab_convention drops them: the lab's formula reports a miss.
    root = math.sqrt(disc)
    return lab_convention(((-b - root) / (2 * a), (-b + root) / (2 * a)))


# <<Compute P - C in range>>
def difference(P, C):
    """(f, p) with f = (P - C) * 2**-p, p = 0 unless P - C overflows, then 1."""
    f = P - C
    if all(math.isfinite(x) for x in f):
        return f, 0
    # |P_i/2 - C_i/2| <= the largest float: halved, the difference fits
    return scaled(P, -1) - scaled(C, -1), 1


def intersections_stable(ray, C, r):
    """(count, t1, t2) for the sphere (C, r), accurate to a few ulps of the
    problem's conditioning (chapter 13 measures it)."""
    P = ray.origin
    # <<Scale the direction by a power of two>>
    D, e = split_exponent(ray.direction)
    # <<Scale the sphere relative to its center by a power of two>>
    f, p = difference(P, C)
    s = exponent(f[0], f[1], f[2], math.ldexp(r, -p))
    f, r = scaled(f, -s), math.ldexp(r, -p - s)
    # <<Compute the quadratic's coefficients about the center>>
    a = D.dot(D)
    b = 2 * f.dot(D)
    c = f.dot(f) - r * r
    # <<Compute the discriminant without cancellation>>
    l = f - D * (b / (2 * a))
    l_len = math.sqrt(l.dot(l))
    discrim = 4 * a * (r + l_len) * (r - l_len)
    if discrim < 0:
        return lab_convention(())
    # <<Compute the roots without cancellation>>
    if discrim == 0:
        roots = (-b / (2 * a),)
    else:
        q = -0.5 * (b + math.copysign(math.sqrt(discrim), b))
        roots = tuple(sorted((q / a, c / q)))
    return lab_convention(tuple(unscale(t, e - s - p) for t in roots))


class Sphere(SceneObject):
    """The sphere of center `center` and radius `radius` > 0."""

    def __init__(self, center, radius, color=None):
        super().__init__(color)
        self._center = vector(center, "center")
        self._radius = real(radius, "radius")
        if self._radius <= 0:
            raise ValueError(f"radius must be > 0, got {self._radius!r}")

    @property
    def center(self):
        return self._center

    @property
    def radius(self):
        return self._radius

    def intersections(self, ray):
        """(count, t1, t2) with the lab's conventions, by the stable formulation."""
        return intersections_stable(require_ray(ray), self._center, self._radius)

    def intersections_naive(self, ray):
        """(count, t1, t2) with the lab's conventions, by the lab's own formulas."""
        ray = require_ray(ray)
        return intersections_naive(ray.origin, ray.direction, self._center, self._radius)

    def intersection(self, ray):
        """The closest t >= 0, or NO_HIT: t1 of `intersections`."""
        return self.intersections(ray)[1]

    def normal_at(self, point):
        """(X - C)/|X - C|, the outward unit normal; an error at the center."""
        X = vector(point, "point")
        if X == self._center:
            raise ValueError("point is the sphere's center, where no normal is defined")
        return normalized(difference(X, self._center)[0], "point - center")

    def __repr__(self):
        return f"Sphere({self._center!r}, {self._radius!r}, color={self.color!r})"
