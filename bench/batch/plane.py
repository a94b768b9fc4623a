"""Ray/plane intersections X.N + d = 0 over arrays of rays.

`intersection` mirrors reference/plane.py (spec/04-plane.md) operation by
operation: the lab's t = -(P.N + d) / (D.N), which chapter 4 shows is
already backward stable, so the plane has one formula, not two.  At binary64
it returns the bits of `Plane.intersection`; at binary32 every operation is
binary32 (where, unlike binary64, a product of binary32 inputs can overflow
or underflow: that is what a C++ `float` implementation does too).  Returns
t, or NO_HIT (-1) for no hit: D.N = 0, t < 0, or t beyond the dtype's
largest finite value; -0.0 is returned as +0.0.
"""
import numpy as np

from . import chunks
from .sphere import NO_HIT, check_rays, rays
from .vector import components, dot, require_finite, require_nonzero_rows, resolve_dtype, \
    scalars, vectors


def planes(N, d, dtype, n):
    """(N, d) as arrays of `dtype` broadcastable to n rays (shapes checked)."""
    return vectors(N, "N", dtype, n), scalars(d, "d", dtype, n)


def check_planes(N, d, offset=0):
    """Errors naming the argument for a non-finite N or d, or a zero N."""
    require_finite(N, "N", offset)
    require_finite(d, "d", offset)
    require_nonzero_rows(N, "N", offset)


def intersection(P, D, N, d, dtype=np.float64):
    """t = -(P.N + d) / (D.N), a hit when t >= 0; NO_HIT when D.N = 0.

    P, D: (N, 3) origins and directions (normalize D first, with
    batch.normalize, for a normalize=True ray); N: (3,) or (N, 3) normals;
    d: scalar or (N,).
    """
    dtype = resolve_dtype(dtype)
    P, D, n = rays(P, D, dtype)
    N, d = planes(N, d, dtype, n)

    def work(P, D, N, d, offset):
        check_rays(P, D, offset)
        check_planes(N, d, offset)
        return (kernel(components(P), components(D), components(N), d),)
    return chunks.evaluate(work, n, (P, D, N, d), (), (dtype,))[0]


def kernel(P, D, N, d):
    """intersection on one slice, P, D, N as component triples."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        m = dot(D, N)
        t = -(dot(P, N) + d) / m
        # a NaN t (inf - inf in an overflowed P.N) fails both comparisons
        valid = (m != 0) & (t >= 0) & (t < np.inf)
    return np.where(valid, t + 0.0, t.dtype.type(NO_HIT))
